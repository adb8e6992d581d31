# Suites of the double reference path, warps, camera maps, calibration, rt-warp.
# rt_resample_reference_tests depends on rt_resample alone (also runs on aarch64 under qemu).
qiwarp_add_doctest(NAME rt_resample_reference_tests
  SOURCES reference_core_test.cpp
  LIBS rt_resample
  LABELS rt_resample)
