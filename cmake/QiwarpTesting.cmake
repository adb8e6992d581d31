# Test helpers: every suite is a doctest executable registered with CTest.
#
# qiwarp_add_doctest(NAME n SOURCES s... [LIBS l...] [LABELS l...] [SIMD] [PORTABLE])
#   PORTABLE: the suite depends on rt_resample alone; the aarch64 cross build runs it once under
#   qemu (see QiwarpAarch64.cmake).
#   SIMD (implies PORTABLE): the suite exercises Highway kernels. Besides the plain run (best target), it is run once
#   per SIMD target with QIWARP_SIMD_TARGET set; the test main forces that target and exits 77
#   (CTest: skipped) when the CPU lacks it. SIMD suites are also what the aarch64 cross build runs
#   under qemu (see QiwarpAarch64.cmake), so they must depend on rt_resample alone.
if(NOT TARGET doctest::doctest)
  find_package(doctest REQUIRED)
endif()

if(CMAKE_SYSTEM_PROCESSOR MATCHES "aarch64|arm64")
  set(QIWARP_SIMD_TEST_TARGETS NEON SVE SVE2 SVE_256 SVE2_128)
else()
  set(QIWARP_SIMD_TEST_TARGETS AVX3 AVX2 SSE4 SSSE3 SCALAR)
endif()

function(qiwarp_add_doctest)
  cmake_parse_arguments(T "SIMD;PORTABLE" "NAME" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE qiwarp_test_main ${T_LIBS})
  qiwarp_target_warnings(${T_NAME})
  add_test(NAME ${T_NAME} COMMAND ${T_NAME})
  set_tests_properties(${T_NAME} PROPERTIES LABELS "${T_LABELS}")
  if(T_PORTABLE AND NOT T_SIMD)
    set_property(GLOBAL APPEND PROPERTY QIWARP_PORTABLE_SUITES ${T_NAME})
  endif()
  if(T_SIMD)
    set_property(GLOBAL APPEND PROPERTY QIWARP_SIMD_SUITES ${T_NAME})
    foreach(target IN LISTS QIWARP_SIMD_TEST_TARGETS)
      set(name ${T_NAME}.${CMAKE_SYSTEM_PROCESSOR}.${target})
      add_test(NAME ${name} COMMAND ${T_NAME})
      set_tests_properties(${name} PROPERTIES ENVIRONMENT QIWARP_SIMD_TARGET=${target}
                           SKIP_RETURN_CODE 77 LABELS "simd;${T_LABELS}")
    endforeach()
  endif()
endfunction()
