qiwarp_add_doctest(NAME qi_design_tests
  SOURCES eigen_smoke_test.cpp
  LIBS qi_design
  LABELS qi_design)
