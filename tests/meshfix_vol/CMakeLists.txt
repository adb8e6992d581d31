qiwarp_add_doctest(NAME meshfix_vol_tests
  SOURCES cgal_tetgen_smoke_test.cpp
  LIBS meshfix_vol
  LABELS meshfix_vol)
