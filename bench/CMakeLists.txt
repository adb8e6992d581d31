# Benchmarks (never tests): rt-bench measures rt_resample against OpenCV remap in one process.
# Google Benchmark and OpenCV are allowed here and in test-only references, nowhere else.
find_package(benchmark QUIET)
find_package(OpenCV QUIET COMPONENTS core imgproc)

add_executable(rt-bench rt_bench_main.cpp)
target_link_libraries(rt-bench PRIVATE rt_resample)
if(OpenCV_FOUND)
  target_compile_definitions(rt-bench PRIVATE QIWARP_HAVE_OPENCV=1)
  target_link_libraries(rt-bench PRIVATE ${OpenCV_LIBS})
endif()
qiwarp_target_warnings(rt-bench)
