qiwarp_add_doctest(NAME rt_resample_simd_tests SIMD
  SOURCES convert_test.cpp simd_targets_test.cpp
  LIBS rt_resample
  LABELS rt_resample)
