# The aarch64 half of the test command: rt_resample and its SIMD suites cross-built as an external
# project (part of every build of this tree), and each suite registered here to run under
# qemu-aarch64-static once per Highway target and SVE vector length, so one `ctest` covers both
# architectures. QIWARP_AARCH64_TESTS=AUTO enables it when the cross toolchain is installed.
if(QIWARP_AARCH64_TESTS STREQUAL "OFF")
  return()
endif()
find_program(QIWARP_AARCH64_CXX aarch64-linux-gnu-g++)
find_program(QIWARP_QEMU_AARCH64 qemu-aarch64-static)
set(_hwy_arm64 /usr/lib/aarch64-linux-gnu/libhwy.so)
if(NOT QIWARP_AARCH64_CXX OR NOT QIWARP_QEMU_AARCH64 OR NOT EXISTS ${_hwy_arm64})
  if(QIWARP_AARCH64_TESTS STREQUAL "ON")
    message(FATAL_ERROR "aarch64 tests requested but g++-aarch64-linux-gnu, qemu-user-static or "
                        "libhwy-dev:arm64 is missing: run scripts/install-deps.sh")
  endif()
  message(STATUS "aarch64 tests: off (no cross toolchain; scripts/install-deps.sh installs it)")
  return()
endif()

include(ExternalProject)
set(_dir ${PROJECT_BINARY_DIR}/aarch64)
ExternalProject_Add(rt_resample_aarch64
  SOURCE_DIR ${PROJECT_SOURCE_DIR}
  BINARY_DIR ${_dir}
  CMAKE_ARGS -DCMAKE_TOOLCHAIN_FILE=${PROJECT_SOURCE_DIR}/cmake/toolchain-aarch64.cmake
             -DCMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE}
             -DQIWARP_PORTABLE_ONLY=ON
             # Static, as the embedded core is linked; no bindings (host-only packages).
             -DQIWARP_BUILD_SHARED=OFF -DQIWARP_INSTALL=OFF
             -DQIWARP_BUILD_GSTREAMER=OFF -DQIWARP_BUILD_PYTHON=OFF
  INSTALL_COMMAND ""
  BUILD_ALWAYS ON)   # the sources are this tree: let the inner build decide what is stale

# Portable suites without SIMD kernels of their own: once, on qemu's default CPU.
get_property(_portable GLOBAL PROPERTY QIWARP_PORTABLE_SUITES)
foreach(suite IN LISTS _portable)
  add_test(NAME ${suite}.aarch64 COMMAND ${QIWARP_QEMU_AARCH64} -cpu max ${_dir}/bin/${suite})
  set_tests_properties(${suite}.aarch64 PROPERTIES LABELS "aarch64")
endforeach()

# SVE vector lengths to emulate; the target list is the aarch64 one from QiwarpTesting.cmake.
get_property(_suites GLOBAL PROPERTY QIWARP_SIMD_SUITES)
foreach(suite IN LISTS _suites)
  foreach(target NEON SVE SVE2 SVE_256 SVE2_128)
    if(target STREQUAL "NEON")
      set(_vls 128)
    elseif(target STREQUAL "SVE_256")
      set(_vls 256)        # Highway picks SVE_256 only when the vector is exactly 256 bits
    elseif(target STREQUAL "SVE2_128")
      set(_vls 128)
    else()
      set(_vls 128 256 512)
    endif()
    foreach(vl IN LISTS _vls)
      set(name ${suite}.aarch64.${target}.vl${vl})
      add_test(NAME ${name}
               COMMAND ${QIWARP_QEMU_AARCH64} -cpu max,sve${vl}=on ${_dir}/bin/${suite})
      set_tests_properties(${name} PROPERTIES ENVIRONMENT QIWARP_SIMD_TARGET=${target}
                           SKIP_RETURN_CODE 77 LABELS "simd;aarch64")
    endforeach()
  endforeach()
endforeach()
