# The quality bench (core issue): the thesis's experiments on natural images, double reference path.
add_library(qiwarp_quality STATIC quality_experiments.cpp)
target_include_directories(qiwarp_quality PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(qiwarp_quality PUBLIC rt_resample)
qiwarp_target_warnings(qiwarp_quality)

add_executable(rt-quality rt_quality_main.cpp)
target_link_libraries(rt-quality PRIVATE qiwarp_quality rt_platform)
qiwarp_target_warnings(rt-quality)
