# The command-line grammar every tool shares (rt_resample/cli.h): options, strict numbers, help,
# --version; and the atomic-output facility every tool writes its files through
# (rt_resample/atomic_output.h: POSIX only). It lives in rt_resample (Highway only) because
# --version names the Highway targets compiled in and platform's warp settings parse their
# numbers with it.
target_sources(rt_resample PRIVATE ${CMAKE_CURRENT_LIST_DIR}/cli.cpp ${CMAKE_CURRENT_LIST_DIR}/atomic_output.cpp)
set_source_files_properties(${CMAKE_CURRENT_LIST_DIR}/cli.cpp PROPERTIES
  COMPILE_DEFINITIONS "QIWARP_PROJECT_VERSION=\"${PROJECT_VERSION}\"")
