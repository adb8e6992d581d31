# The Python package `qiwarp` (docs/python.md): a package folder qiwarp/ holding __init__.py (the
# documented API, defaults, docstrings) and the pybind11 extension _qiwarp (the engine calls). A
# package rather than a bare extension module so that the Python-side API (keyword defaults,
# docstrings, __version__) stays plain Python and the extension can stay private.
#
# QIWARP_BUILD_PYTHON (top level): AUTO builds when Python 3 (interpreter, development headers,
# NumPy) and pybind11's CMake config are found; ON makes their absence an error; OFF skips.
# Build tree: ${PROJECT_BINARY_DIR}/python/qiwarp/, so PYTHONPATH=<build>/python imports it.
# Install: <prefix>/${QIWARP_PYTHON_INSTALL_DIR}/qiwarp/, RPATH to the prefix's libdir.
if(QIWARP_BUILD_PYTHON STREQUAL "OFF")
  return()
endif()

# Debian's python3-numpy, python3-pytest and python3-opencv (the tests' reference) install for
# /usr/bin/python3; a python3 earlier in PATH (pyenv, conda) usually lacks them, and FindPython3
# would pick it first. So /usr/bin/python3 is the default when the user names no interpreter
# (-DPython3_EXECUTABLE=... chooses another; its NumPy and pytest are then needed).
if(NOT DEFINED Python3_EXECUTABLE AND NOT DEFINED Python3_ROOT_DIR AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
if(QIWARP_BUILD_PYTHON STREQUAL "ON")
  find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module NumPy)
  find_package(pybind11 CONFIG REQUIRED)
else()
  find_package(Python3 COMPONENTS Interpreter Development.Module NumPy)
  find_package(pybind11 CONFIG QUIET)
  if(NOT Python3_FOUND OR NOT pybind11_FOUND)
    message(STATUS "qiwarp Python module: not built (needs python3-dev, python3-numpy, pybind11-dev)")
    return()
  endif()
endif()

pybind11_add_module(qiwarp_python MODULE qiwarp_module.cpp)
set_target_properties(qiwarp_python PROPERTIES
  OUTPUT_NAME _qiwarp
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/qiwarp)
target_link_libraries(qiwarp_python PRIVATE rt_resample)
qiwarp_target_warnings(qiwarp_python)

# The pure-Python half beside the extension in the build tree, with the project version written
# in (configure_file re-runs when the file changes); the same file is installed.
configure_file(qiwarp/__init__.py ${PROJECT_BINARY_DIR}/python/qiwarp/__init__.py @ONLY)
set(QIWARP_PYTHON_BUILD_DIR ${PROJECT_BINARY_DIR}/python CACHE INTERNAL "PYTHONPATH of the built qiwarp package")
set(QIWARP_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} CACHE INTERNAL "the interpreter qiwarp is built for")

# Where Debian's python3 looks: /usr/lib/python3/dist-packages for the /usr prefix (Debian's own
# packages); /usr/local/lib/python3.X/dist-packages for /usr/local (on sys.path by default). Any
# other prefix is not on sys.path: PYTHONPATH=<prefix>/<this dir> (docs/python.md).
if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(_qiwarp_py_dir lib/python3/dist-packages)
else()
  set(_qiwarp_py_dir lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages)
endif()
set(QIWARP_PYTHON_INSTALL_DIR ${_qiwarp_py_dir} CACHE STRING
    "Python site directory relative to the install prefix (the package goes into its qiwarp/)")

if(QIWARP_INSTALL)
  install(TARGETS qiwarp_python LIBRARY DESTINATION ${QIWARP_PYTHON_INSTALL_DIR}/qiwarp COMPONENT Python)
  install(FILES ${PROJECT_BINARY_DIR}/python/qiwarp/__init__.py DESTINATION ${QIWARP_PYTHON_INSTALL_DIR}/qiwarp COMPONENT Python)
  qiwarp_install_rpath(qiwarp_python ${QIWARP_PYTHON_INSTALL_DIR}/qiwarp)
endif()
