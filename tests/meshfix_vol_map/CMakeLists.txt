# Suites of meshfix-vol II (volumetric map, validator, applications).
qiwarp_add_doctest(NAME meshfix_vol_map_tests
  SOURCES bar_fixture.cpp map_to_input_test.cpp check_volume_mesh_test.cpp applications_test.cpp
  LIBS meshfix_vol_map
  LABELS meshfix_vol)
