# The command-line grammar every tool shares (rt_resample/cli.h): options, strict numbers, help,
# --version. It lives in rt_resample (Highway only) because --version names the Highway targets
# compiled in and platform's warp settings parse their numbers with it.
target_sources(rt_resample PRIVATE ${CMAKE_CURRENT_LIST_DIR}/cli.cpp)
set_source_files_properties(${CMAKE_CURRENT_LIST_DIR}/cli.cpp PROPERTIES
  COMPILE_DEFINITIONS "QIWARP_PROJECT_VERSION=\"${PROJECT_VERSION}\"")
