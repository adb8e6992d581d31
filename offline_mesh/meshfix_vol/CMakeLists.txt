# meshfix_vol: tetrahedral meshes inside self-intersecting surfaces (thesis ch. IV-V).
# CGAL is header-heavy: keep it in few translation units to hold CI compile time down.
find_package(CGAL 5.5 REQUIRED)
find_library(TETGEN_LIBRARY tet REQUIRED)
find_path(TETGEN_INCLUDE_DIR tetgen.h REQUIRED)
add_library(tetgen::tetgen UNKNOWN IMPORTED)
set_target_properties(tetgen::tetgen PROPERTIES
  IMPORTED_LOCATION ${TETGEN_LIBRARY}
  INTERFACE_INCLUDE_DIRECTORIES ${TETGEN_INCLUDE_DIR}
  INTERFACE_COMPILE_DEFINITIONS TETLIBRARY)

add_library(meshfix_vol INTERFACE)
target_include_directories(meshfix_vol INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(meshfix_vol INTERFACE Eigen3::Eigen CGAL::CGAL tetgen::tetgen)

add_executable(meshfix-vol meshfix_vol_main.cpp)
target_link_libraries(meshfix-vol PRIVATE meshfix_vol)
qiwarp_target_warnings(meshfix-vol)
