# meshfix_vol: tetrahedral meshes inside self-intersecting surfaces (thesis ch. IV-V).
# CGAL and tetgen::tetgen are found in offline_mesh/CMakeLists.txt. The volumetric map,
# validator and applications (library meshfix_vol_map) live in map/.

add_library(meshfix_vol INTERFACE)
target_include_directories(meshfix_vol INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(meshfix_vol INTERFACE Eigen3::Eigen CGAL::CGAL tetgen::tetgen)

add_executable(meshfix-vol meshfix_vol_main.cpp)
target_link_libraries(meshfix-vol PRIVATE meshfix_vol)
qiwarp_target_warnings(meshfix-vol)
