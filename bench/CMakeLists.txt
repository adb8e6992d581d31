# Benchmarks (never tests). Google Benchmark and OpenCV are allowed here and in test-only
# references, nowhere else.
add_subdirectory(speed)    # rt-bench: rt_resample against OpenCV remap (real-time engine issue)
if(TARGET rt_platform)
  add_subdirectory(quality)  # the thesis's resampling-quality experiments (core issue)
endif()
