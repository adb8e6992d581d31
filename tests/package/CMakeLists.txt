# The package test: installs this build into a temporary prefix and builds and runs consumers
# against it (find_package, pkg-config, add_subdirectory), so the package cannot rot. See
# run-package-test.sh. It installs the build tree, so it needs the whole build (run it after
# `cmake --build`); RUN_SERIAL: the add_subdirectory consumer recompiles rt_resample on every core.
get_property(_pkg_libs GLOBAL PROPERTY QIWARP_EXPORTED_LIBRARIES)
get_property(_pkg_tools GLOBAL PROPERTY QIWARP_INSTALLED_PROGRAMS)
list(JOIN _pkg_libs " " _pkg_libs)
list(JOIN _pkg_tools " " _pkg_tools)
if(QIWARP_BUILD_SHARED)
  set(_pkg_shared ON)
else()
  set(_pkg_shared OFF)
endif()
add_test(NAME package_install_consumers
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run-package-test.sh
          ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${CMAKE_COMMAND} ${CMAKE_GENERATOR}
          ${CMAKE_MAKE_PROGRAM} ${CMAKE_CXX_COMPILER} ${CMAKE_INSTALL_LIBDIR} ${_pkg_shared}
          "${_pkg_libs}" "${_pkg_tools}" "${CMAKE_CXX_COMPILER_LAUNCHER}")
# The installed GStreamer plugin and Python module, when this build has them, are run from the
# prefix too (their folders relative to it).
set(_pkg_env "")
if(TARGET gstqiwarp)
  list(APPEND _pkg_env "QIWARP_PACKAGE_GST_DIR=${CMAKE_INSTALL_LIBDIR}/gstreamer-1.0")
endif()
if(TARGET qiwarp_python)
  find_package(Python3 COMPONENTS Interpreter QUIET)
  list(APPEND _pkg_env "QIWARP_PACKAGE_PYTHON_DIR=${QIWARP_PYTHON_INSTALL_DIR}"
                       "QIWARP_PACKAGE_PYTHON=${Python3_EXECUTABLE}")
endif()
set_tests_properties(package_install_consumers PROPERTIES LABELS package RUN_SERIAL TRUE TIMEOUT 1200
                     ENVIRONMENT "${_pkg_env}")
