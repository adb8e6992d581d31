# meshfix_vol_map: the locally injective volumetric map onto the input, the independent validator
# and the applications (meshfix-vol II). Owned by that issue.
# CGAL is in two translation units only: exact_orientation.cpp (the map) and
# check_volume_mesh.cpp (the validator's own copy, which keeps it independent of the map).
qiwarp_add_library(meshfix_vol_map
  src/text_tokens.cpp
  src/tet_mesh_io.cpp
  src/read_surface_mesh.cpp
  src/check_volume_mesh.cpp
  src/run_check.cpp
  src/exact_orientation.cpp
  src/tet_splitter.cpp
  src/split_boundary_only_elements.cpp
  src/boundary_path.cpp
  src/improve_dihedral_angles.cpp
  src/map_to_input.cpp
  src/omega_budget_hint.cpp
  src/tetrahedralize_surface.cpp
  src/bent_bar.cpp
  src/tet_fem.cpp
  src/heat_geodesic.cpp
  src/biharmonic_weights.cpp
  src/positive_winding_number_mesh.cpp)
target_include_directories(meshfix_vol_map PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
qiwarp_install_headers(${CMAKE_CURRENT_SOURCE_DIR}/include)
# meshfix_vol only for its TetGen input helper (tetrahedralize_surface) and, in the map, its exact
# negative-winding check of V_0 (no map exists then); the validator uses none of it.
target_link_libraries(meshfix_vol_map PUBLIC Eigen3::Eigen PRIVATE CGAL::CGAL tetgen::tetgen meshfix_vol
                      rt_resample)  # rt_resample/cli.h: check_main's command line; atomic_output.h
qiwarp_target_warnings(meshfix_vol_map)

# The validator as a standalone tool (meshfix-vol --check calls the same run_check()).
add_executable(meshfix-check tools/meshfix_check_main.cpp)
target_link_libraries(meshfix-check PRIVATE meshfix_vol_map)
qiwarp_target_warnings(meshfix-check)

# The applications of §5.5 as a tool (heat-method geodesics, biharmonic weights, --demo).
add_executable(meshfix-vol-apps tools/meshfix_vol_apps_main.cpp)
target_link_libraries(meshfix-vol-apps PRIVATE meshfix_vol_map meshfix_vol rt_resample)  # rt_resample/cli.h, atomic_output.h
qiwarp_target_warnings(meshfix-vol-apps)
qiwarp_install_programs(meshfix-check meshfix-vol-apps)

# Benchmark (not a test, not installed): Ω on a ~29k-face interpenetrating bar, wall and CPU seconds.
add_executable(meshfix-vol-map-bench bench/meshfix_vol_map_bench.cpp)
target_link_libraries(meshfix-vol-map-bench PRIVATE meshfix_vol_map)
qiwarp_target_warnings(meshfix-vol-map-bench)
