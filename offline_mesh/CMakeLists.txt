# Offline tools: qi-design (quasi-interpolator optimizer, Eigen) and meshfix-vol (Eigen, CGAL,
# TetGen). Neither is linked into rt_resample; qi-design only writes rt_resample/generated/.
add_subdirectory(qi_design)
add_subdirectory(meshfix_vol)
