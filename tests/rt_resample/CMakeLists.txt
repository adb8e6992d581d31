# SIMD suites (marked SIMD) also run on aarch64 under qemu: they may depend on rt_resample only.
qiwarp_add_doctest(NAME rt_resample_simd_tests SIMD
  SOURCES convert_test.cpp simd_targets_test.cpp
  LIBS rt_resample
  LABELS rt_resample)

add_subdirectory(reference)  # the core issue's suites
add_subdirectory(engine)     # the real-time engine issue's suites
