add_executable(rt-warp rt_warp_main.cpp)
target_link_libraries(rt-warp PRIVATE rt_resample)
qiwarp_target_warnings(rt-warp)
