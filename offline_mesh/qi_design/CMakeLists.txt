# qi_design: the quasi-interpolator optimizer (thesis ch. III) and the qi-design tool.
add_library(qi_design INTERFACE)
target_include_directories(qi_design INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(qi_design INTERFACE Eigen3::Eigen)

add_executable(qi-design qi_design_main.cpp)
target_link_libraries(qi-design PRIVATE qi_design)
qiwarp_target_warnings(qi-design)
