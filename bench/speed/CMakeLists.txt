# rt-bench: rt_resample's engine against OpenCV remap. Depends on rt_resample; OpenCV (the peers)
# and rt_platform (PNG input for --quality) are optional, so it also builds where they are absent
# (e.g. an aarch64 cross build).
find_package(OpenCV QUIET COMPONENTS core imgproc)

add_executable(rt-bench rt_bench_main.cpp)
target_link_libraries(rt-bench PRIVATE rt_resample)
target_include_directories(rt-bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)  # bench_frames.h
if(OpenCV_FOUND)
  target_compile_definitions(rt-bench PRIVATE QIWARP_HAVE_OPENCV=1)
  target_link_libraries(rt-bench PRIVATE ${OpenCV_LIBS})
endif()
if(TARGET rt_platform)
  target_compile_definitions(rt-bench PRIVATE QIWARP_HAVE_PLATFORM=1)
  target_link_libraries(rt-bench PRIVATE rt_platform)
endif()
qiwarp_target_warnings(rt-bench)
qiwarp_install_programs(rt-bench)
