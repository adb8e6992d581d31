qiwarp_add_doctest(NAME meshfix_vol_tests
  SOURCES cgal_tetgen_smoke_test.cpp mesh_io_test.cpp check_input_test.cpp self_intersections_test.cpp
  LIBS meshfix_vol
  LABELS meshfix_vol)

# The pipeline suite (forward + reverse flow + TetGen on generated and packaged shapes).
qiwarp_add_doctest(NAME meshfix_vol_pipeline_tests
  SOURCES pipeline_test.cpp
  LIBS meshfix_vol
  LABELS meshfix_vol)

# The tool's contract: no silent output without the volumetric map stage, never overwrite input.
set(_mf_data ${CMAKE_CURRENT_BINARY_DIR}/cli)
file(MAKE_DIRECTORY ${_mf_data})
add_test(NAME meshfix_vol_cli_requires_stop_after
  COMMAND meshfix-vol ${CMAKE_CURRENT_SOURCE_DIR}/../data/meshes/coil_small.obj -o ${_mf_data}/out.mesh)
set_tests_properties(meshfix_vol_cli_requires_stop_after PROPERTIES LABELS meshfix_vol
  PASS_REGULAR_EXPRESSION "volumetric map stage .* is not implemented yet")
add_test(NAME meshfix_vol_cli_refuses_overwrite
  COMMAND meshfix-vol ${CMAKE_CURRENT_SOURCE_DIR}/../data/meshes/coil_small.obj
          -o ${CMAKE_CURRENT_SOURCE_DIR}/../data/meshes/coil_small.obj --stop-after surface)
set_tests_properties(meshfix_vol_cli_refuses_overwrite PROPERTIES LABELS meshfix_vol
  PASS_REGULAR_EXPRESSION "is the input file; refusing to overwrite")
add_test(NAME meshfix_vol_cli_tets
  COMMAND meshfix-vol ${CMAKE_CURRENT_SOURCE_DIR}/../data/meshes/coil_small.obj -o ${_mf_data}/coil.vtk
          --stop-after tets --report ${_mf_data}/coil.json -q)
set_tests_properties(meshfix_vol_cli_tets PROPERTIES LABELS meshfix_vol
  PASS_REGULAR_EXPRESSION "tets, [0-9]+ vertices, 0 flipped")
