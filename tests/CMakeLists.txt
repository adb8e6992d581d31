# Test suites, one folder per component. Each suite is a doctest executable (see
# cmake/QiwarpTesting.cmake); `ctest` runs them all, the aarch64 ones under qemu.
add_library(qiwarp_test_main STATIC support/test_main.cpp)
target_link_libraries(qiwarp_test_main PUBLIC doctest::doctest rt_resample)
target_include_directories(qiwarp_test_main PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
qiwarp_target_warnings(qiwarp_test_main)

add_subdirectory(rt_resample)
if(NOT QIWARP_PORTABLE_ONLY)
  add_subdirectory(platform)
  add_subdirectory(qi_design)
  add_subdirectory(meshfix_vol)
  add_subdirectory(meshfix_vol_map)
endif()
if(TARGET qiwarp_python)
  add_subdirectory(python)  # pytest suites of the Python module qiwarp
endif()
