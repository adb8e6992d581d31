# qi_design suites. Besides the Eigen smoke test: the error kernel against a 113-bit reference,
# the committed generated files against a re-derivation, polynomial reproduction, the optimizer
# (fast searches from starts that exclude the published kernels) and the command line.
qiwarp_add_doctest(NAME qi_design_tests
  SOURCES eigen_smoke_test.cpp error_kernel_test.cpp committed_kernels_test.cpp stability_test.cpp
          compounding_error_test.cpp stable_prefilter_test.cpp
          polynomial_reproduction_test.cpp
  LIBS qi_design
  LABELS qi_design)
target_compile_definitions(qi_design_tests PRIVATE QI_DESIGN_SOURCE_ROOT="${PROJECT_SOURCE_DIR}")
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  target_compile_definitions(qi_design_tests PRIVATE QI_TEST_FLOAT128)
  target_link_libraries(qi_design_tests PRIVATE quadmath)
endif()

qiwarp_add_doctest(NAME qi_design_optimizer_tests
  SOURCES optimizer_test.cpp
  LIBS qi_design
  LABELS qi_design)

qiwarp_add_doctest(NAME qi_design_cli_tests
  SOURCES cli_test.cpp
  LABELS qi_design)
add_dependencies(qi_design_cli_tests qi-design)
target_compile_definitions(qi_design_cli_tests PRIVATE QI_DESIGN_EXE="$<TARGET_FILE:qi-design>")
if(QIWARP_BUILD_BENCH AND QIWARP_BUILD_PLATFORM)  # qi-design has stage 3 (offline_mesh/qi_design/CMakeLists.txt)
  target_compile_definitions(qi_design_cli_tests PRIVATE QI_DESIGN_HAVE_MEASURED=1)
endif()
