qiwarp_add_doctest(NAME platform_tests
  SOURCES libcamera_smoke_test.cpp
  LIBS rt_platform
  LABELS platform)
