# rt-warp: file in, file out (the double reference path); links rt_platform for image files.
add_executable(rt-warp rt_warp_main.cpp)
target_link_libraries(rt-warp PRIVATE rt_resample rt_platform)
qiwarp_target_warnings(rt-warp)
qiwarp_install_programs(rt-warp)
