# meshfix_vol: tetrahedral meshes inside self-intersecting surfaces (thesis ch. IV-V).
# CGAL is header-heavy: it is confined to three translation units (exact_predicates.cpp,
# self_intersections.cpp, surface_queries.cpp) to hold CI compile time down.
find_package(CGAL 5.5 REQUIRED)
find_library(TETGEN_LIBRARY tet REQUIRED)
find_path(TETGEN_INCLUDE_DIR tetgen.h REQUIRED)
if(NOT TARGET tetgen::tetgen)
  add_library(tetgen::tetgen UNKNOWN IMPORTED)
  set_target_properties(tetgen::tetgen PROPERTIES
    IMPORTED_LOCATION ${TETGEN_LIBRARY}
    INTERFACE_INCLUDE_DIRECTORIES ${TETGEN_INCLUDE_DIR}
    INTERFACE_COMPILE_DEFINITIONS TETLIBRARY)
endif()

add_library(meshfix_vol STATIC
  src/check_input.cpp
  src/cmcf_flow.cpp
  src/cotmatrix.cpp
  src/exact_predicates.cpp
  src/massmatrix.cpp
  src/mesh_io.cpp
  src/pipeline.cpp
  src/reverse_flow.cpp
  src/rigid_register.cpp
  src/self_intersections.cpp
  src/shapes.cpp
  src/surface_queries.cpp
  src/tetgen_input.cpp
  src/tetrahedralize.cpp
  src/winding_probes.cpp
  src/write_tet_mesh.cpp)
target_include_directories(meshfix_vol PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# CGAL stays PUBLIC for the existing smoke test, which includes CGAL headers directly.
target_link_libraries(meshfix_vol PUBLIC Eigen3::Eigen CGAL::CGAL tetgen::tetgen)
qiwarp_target_warnings(meshfix_vol)

add_executable(meshfix-vol meshfix_vol_main.cpp)
target_link_libraries(meshfix-vol PRIVATE meshfix_vol meshfix_vol_map)
qiwarp_target_warnings(meshfix-vol)

# Benchmark (not a test): builds a ~30k-face self-intersecting model and times Φ and Ψ.
add_executable(meshfix-vol-bench bench/meshfix_vol_bench.cpp)
target_link_libraries(meshfix-vol-bench PRIVATE meshfix_vol)
qiwarp_target_warnings(meshfix-vol-bench)
