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

# Element limits (issue #17): meshfix-check --max-elements (default 50M, as meshfix-vol's) bounds
# every count OUT or IN has or declares. A header declaring 60M nodes (default limit) or an OFF
# declaring 10^12 vertices fails at once with the limit named, within 300 MB of address space;
# the one-tet mesh (4 vertices, 4 triangles, 1 tet) passes at --max-elements=4 and is refused at 3,
# also through meshfix-vol --check; 0 is a usage error.
set(_lim ${CMAKE_CURRENT_SOURCE_DIR}/limits)
set(_bounded ${CMAKE_CURRENT_SOURCE_DIR}/../meshfix_vol/expect_bounded.cmake)
set(_limit_cases
  "default_mesh|meshfix-check|${_lim}/huge_nodes.msh,--against,${_lim}/one_tet.off|2|60000000 nodes declared, more than the limit of 50000000 (--max-elements)"
  "default_input|meshfix-check|${_lim}/one_tet.mesh,--against,${CMAKE_CURRENT_SOURCE_DIR}/../meshfix_vol/malformed/huge_count.off|2|1000000000000 vertices declared, more than the limit of 50000000 (--max-elements)"
  "option_passes|meshfix-check|${_lim}/one_tet.mesh,--against,${_lim}/one_tet.off,--max-elements=4|0|VALID: 1 tets, 4 vertices"
  "option_mesh|meshfix-check|${_lim}/one_tet.mesh,--against,${_lim}/one_tet.off,--max-elements=3|2|one_tet.mesh: 4 vertices declared, more than the limit of 3 (--max-elements)"
  "option_via_meshfix_vol|meshfix-vol|--check,${_lim}/one_tet.mesh,--against,${_lim}/one_tet.off,--max-elements=3|2|4 vertices declared, more than the limit of 3 (--max-elements)"
  "option_zero|meshfix-check|${_lim}/one_tet.mesh,--against,${_lim}/one_tet.off,--max-elements=0|2|--max-elements: wants an integer in 1..2000000000, got '0'")
foreach(_case ${_limit_cases})
  string(REPLACE "|" ";" _f "${_case}")
  list(GET _f 0 _name)
  list(GET _f 1 _tool)
  list(GET _f 2 _args)
  list(GET _f 3 _rc)
  list(GET _f 4 _msg)
  string(REPLACE "," ";" _args "${_args}")  # the arguments are ","-separated in the table
  add_test(NAME meshfix_check_cli_max_elements_${_name}
           COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:${_tool}> "-DARGS=${_args}" -DEXPECT=${_rc}
                   "-DEXPECT_MESSAGE=${_msg}" -P ${_bounded})
  set_tests_properties(meshfix_check_cli_max_elements_${_name} PROPERTIES LABELS meshfix_vol)
endforeach()
