# Suites of the SIMD / fixed-point engine (each a SIMD suite compared with the reference).
qiwarp_add_doctest(NAME rt_resample_engine_tests SIMD
  SOURCES engine_test.cpp
  LIBS rt_resample
  LABELS rt_resample)
