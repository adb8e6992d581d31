# Offline tools: qi-design (quasi-interpolator optimizer, Eigen) and meshfix-vol (Eigen, CGAL,
# TetGen). Neither is linked into rt_resample; qi-design only writes rt_resample/generated/.
add_subdirectory(qi_design)

# Geometry dependencies, found once for every meshfix-vol library (GLOBAL so sibling folders see
# them). CGAL is header-heavy: keep it in few translation units to hold CI compile time down.
find_package(CGAL 5.5 REQUIRED)
find_package(TetGen REQUIRED)  # cmake/FindTetGen.cmake (also installed with qiwarp's package)
set_target_properties(tetgen::tetgen PROPERTIES IMPORTED_GLOBAL TRUE)

add_subdirectory(meshfix_vol/map)  # meshfix-vol II: volumetric map, validator, applications
add_subdirectory(meshfix_vol)      # meshfix-vol I: checks, flows, TetGen; the meshfix-vol tool
