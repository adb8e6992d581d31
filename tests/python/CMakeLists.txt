# pytest suites of the Python module qiwarp (rt_resample/python), run by the interpreter the
# module was built for, against the package in the build tree. -p no:cacheprovider and
# PYTHONDONTWRITEBYTECODE keep pytest from writing into the source tree. OpenCV (python3-opencv)
# is the tests' geometric reference only.
set(_qiwarp_py_env
  PYTHONPATH=${QIWARP_PYTHON_BUILD_DIR}
  PYTHONDONTWRITEBYTECODE=1)
if(TARGET rt-warp)
  list(APPEND _qiwarp_py_env QIWARP_RT_WARP=$<TARGET_FILE:rt-warp>)  # kernels() vs --list-kernels
endif()
add_test(NAME python_qiwarp
  COMMAND ${QIWARP_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(python_qiwarp PROPERTIES ENVIRONMENT "${_qiwarp_py_env}" LABELS "python;rt_resample")
