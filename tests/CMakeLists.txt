# Test suites, one folder per component. Each suite is a doctest executable (see
# cmake/QiwarpTesting.cmake); `ctest` runs them all, the aarch64 ones under qemu.
add_library(qiwarp_test_main STATIC support/test_main.cpp)
target_link_libraries(qiwarp_test_main PUBLIC doctest::doctest rt_resample)
target_include_directories(qiwarp_test_main PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
qiwarp_target_warnings(qiwarp_test_main)

add_subdirectory(rt_resample)
add_subdirectory(cli)  # the tools' shared command-line grammar, a test per rule per tool
add_subdirectory(fuzz)  # fuzz_<parser> targets: corpus replays here, libFuzzer in the fuzz preset
if(QIWARP_BUILD_PLATFORM)
  add_subdirectory(platform)
  add_subdirectory(soak)  # rt-camera's 60-second soak (label soak; the 10-minute run: bench/soak)
endif()
if(QIWARP_BUILD_MESH)
  add_subdirectory(qi_design)
  add_subdirectory(meshfix_vol)
  add_subdirectory(meshfix_vol_map)
endif()
if(QIWARP_INSTALL AND NOT CMAKE_CROSSCOMPILING)
  add_subdirectory(package)  # installs this build and builds consumers against it
endif()
if(TARGET qiwarp_python)
  add_subdirectory(python)  # pytest suites of the Python module qiwarp
endif()
if(TARGET gstqiwarp)
  add_subdirectory(gstreamer)  # the GStreamer element, in-process pipelines against the engine
endif()
