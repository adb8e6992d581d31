add_executable(rt-camera rt_camera_main.cpp)
target_link_libraries(rt-camera PRIVATE rt_platform)
qiwarp_target_warnings(rt-camera)
qiwarp_install_programs(rt-camera)
