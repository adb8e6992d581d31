# meshfix_vol: tetrahedral meshes inside self-intersecting surfaces (thesis ch. IV-V).
# CGAL is header-heavy: it is confined to four translation units (exact_predicates.cpp,
# fill_holes.cpp, self_intersections.cpp, surface_queries.cpp) to hold CI compile time down.
# CGAL and tetgen::tetgen: found by offline_mesh/CMakeLists.txt.
qiwarp_add_library(meshfix_vol
  src/advance_towards_input.cpp
  src/check_input.cpp
  src/cmcf_flow.cpp
  src/cotmatrix.cpp
  src/crumpled_vertices.cpp
  src/exact_predicates.cpp
  src/fill_holes.cpp
  src/massmatrix.cpp
  src/mean_edge_length.cpp
  src/mesh_io.cpp
  src/orient_faces.cpp
  src/pipeline.cpp
  src/remove_degenerate_faces.cpp
  src/reorient_components.cpp
  src/repair_surface.cpp
  src/reverse_flow.cpp
  src/rigid_register.cpp
  src/self_intersections.cpp
  src/shapes.cpp
  src/smooth_flaps.cpp
  src/split_nonmanifold_vertices.cpp
  src/surface_queries.cpp
  src/tetgen_input.cpp
  src/tetrahedralize.cpp
  src/tetrahedralize_components.cpp
  src/triangulate_polygon.cpp
  src/unfold_folds.cpp
  src/weld_vertices.cpp
  src/winding_probes.cpp
  src/winding_survey.cpp
  src/write_tet_mesh.cpp)
target_include_directories(meshfix_vol PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
qiwarp_install_headers(${CMAKE_CURRENT_SOURCE_DIR}/include)
# CGAL stays PUBLIC for the existing smoke test, which includes CGAL headers directly.
target_link_libraries(meshfix_vol PUBLIC Eigen3::Eigen CGAL::CGAL tetgen::tetgen
                      PRIVATE rt_resample)  # rt_resample/atomic_output.h: every file written
qiwarp_target_warnings(meshfix_vol)

# --batch (src/batch_*.cpp, spawn_self, remove_orphan_temps): the tool's driver over a folder, one
# child process per file; compiled into the tool, not the library (no API: a command line).
add_executable(meshfix-vol meshfix_vol_main.cpp
  src/batch_inputs.cpp
  src/batch_main.cpp
  src/batch_row.cpp
  src/batch_summary.cpp
  src/remove_orphan_temps.cpp
  src/spawn_self.cpp)
# config_tree.h: rt_resample's JSON reader (exported by rt_resample), for the per-file reports.
target_include_directories(meshfix-vol PRIVATE ${qiwarp_SOURCE_DIR}/rt_resample/src/reference)
target_link_libraries(meshfix-vol PRIVATE meshfix_vol meshfix_vol_map rt_resample)  # rt_resample: rt_resample/cli.h
qiwarp_target_warnings(meshfix-vol)
qiwarp_install_programs(meshfix-vol)

# Benchmark (not a test, not installed): builds a ~30k-face self-intersecting model and times Φ and Ψ.
add_executable(meshfix-vol-bench bench/meshfix_vol_bench.cpp)
target_link_libraries(meshfix-vol-bench PRIVATE meshfix_vol)
qiwarp_target_warnings(meshfix-vol-bench)
