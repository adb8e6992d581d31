# Suites of meshfix-vol II (volumetric map, validator, applications).
qiwarp_add_doctest(NAME meshfix_vol_map_tests
  SOURCES bar_fixture.cpp map_to_input_test.cpp improve_dihedral_angles_test.cpp check_volume_mesh_test.cpp applications_test.cpp
  LIBS meshfix_vol_map meshfix_vol  # meshfix_vol: its shapes (the flying saucer) as test input
  LABELS meshfix_vol)

# The tools end to end: the demo writes an Ω mesh and its input, the validator accepts it (0),
# answers 2 for a missing file, and both tools refuse bad usage (2).
set(demo_dir ${CMAKE_CURRENT_BINARY_DIR}/apps_demo)
add_test(NAME meshfix_vol_apps_demo COMMAND meshfix-vol-apps --demo ${demo_dir} --overwrite)  # reruns into demo_dir
set_tests_properties(meshfix_vol_apps_demo PROPERTIES FIXTURES_SETUP meshfix_vol_apps_demo
                     LABELS meshfix_vol PASS_REGULAR_EXPRESSION "\"omega_valid\": true")
add_test(NAME meshfix_check_cli_valid COMMAND meshfix-check ${demo_dir}/omega.mesh --against ${demo_dir}/bar.off)
set_tests_properties(meshfix_check_cli_valid PROPERTIES FIXTURES_REQUIRED meshfix_vol_apps_demo
                     LABELS meshfix_vol PASS_REGULAR_EXPRESSION "\"valid\": true")
add_test(NAME meshfix_check_cli_unreadable
         COMMAND ${CMAKE_COMMAND} -DCMD=$<TARGET_FILE:meshfix-check> -DEXPECT=2
                 "-DARGS=${demo_dir}/missing.mesh;--against;${demo_dir}/bar.off"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
add_test(NAME meshfix_vol_apps_usage
         COMMAND ${CMAKE_COMMAND} -DCMD=$<TARGET_FILE:meshfix-vol-apps> -DEXPECT=2 "-DARGS=--handle;x"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
set_tests_properties(meshfix_check_cli_unreadable meshfix_vol_apps_usage PROPERTIES
                     FIXTURES_REQUIRED meshfix_vol_apps_demo LABELS meshfix_vol)

# Existing outputs are kept unless --overwrite (issue #17): a second demo or -o into an existing
# file exits 2 and says why.
add_test(NAME meshfix_vol_apps_keeps_outputs
         COMMAND ${CMAKE_COMMAND} -DCMD=$<TARGET_FILE:meshfix-vol-apps> -DEXPECT=2 "-DARGS=--demo;${demo_dir}"
                 "-DEXPECT_MESSAGE=omega.vtk exists; pass --overwrite to replace it"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
add_test(NAME meshfix_vol_apps_keeps_output_o
         COMMAND ${CMAKE_COMMAND} -DCMD=$<TARGET_FILE:meshfix-vol-apps> -DEXPECT=2
                 "-DARGS=${demo_dir}/omega.mesh;-o;${demo_dir}/omega.vtk;--geodesic-from=0"
                 "-DEXPECT_MESSAGE=omega.vtk exists; pass --overwrite to replace it"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
set_tests_properties(meshfix_vol_apps_keeps_outputs meshfix_vol_apps_keeps_output_o PROPERTIES
                     FIXTURES_REQUIRED meshfix_vol_apps_demo LABELS meshfix_vol)
