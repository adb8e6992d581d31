# qi_design: the quasi-interpolator optimizer (thesis ch. III) and the qi-design tool.
qiwarp_add_library(qi_design
  src/admissibility.cpp
  src/baseline_kernels.cpp
  src/error_kernel.cpp
  src/fixed_point_weights.cpp
  src/generator_space.cpp
  src/kernel_plots.cpp
  src/kernel_record.cpp
  src/kernel_set.cpp
  src/nelder_mead.cpp
  src/objective.cpp
  src/optimize_quasi_interpolator.cpp
  src/optimize_stable_measured.cpp
  src/polynomial.cpp
  src/quasi_interpolator.cpp
  src/shift_gain.cpp
  src/shift_response.cpp
  src/certify_shift_gain.cpp
  src/compounding_error.cpp
  src/spectral_factorization.cpp
  src/stable_prefilter.cpp
  src/write_kernel_files.cpp
)
target_include_directories(qi_design PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
qiwarp_install_headers(${CMAKE_CURRENT_SOURCE_DIR}/include)
find_package(Threads REQUIRED)
target_link_libraries(qi_design PUBLIC Eigen3::Eigen Threads::Threads)
qiwarp_target_warnings(qi_design)

add_executable(qi-design qi_design_main.cpp)
target_link_libraries(qi-design PRIVATE qi_design rt_resample)  # rt_resample: rt_resample/cli.h, atomic_output.h
# The stable kernels' stage 3 measures with the quality bench's own rot30x12 (training_rotations.h,
# qiwarp_quality), so it needs bench/ and platform/ (image files), as the top-level build has. A
# parent project without them gets a qi-design without stage 3, which refuses --regenerate (its
# default search would not reproduce the committed kernels).
if(QIWARP_BUILD_BENCH AND QIWARP_BUILD_PLATFORM)
  target_sources(qi-design PRIVATE training_rotations.cpp)
  target_link_libraries(qi-design PRIVATE qiwarp_quality)
  target_compile_definitions(qi-design PRIVATE QI_DESIGN_HAVE_MEASURED=1)
endif()
target_compile_definitions(qi-design PRIVATE QI_DESIGN_SOURCE_ROOT="${PROJECT_SOURCE_DIR}")
qiwarp_target_warnings(qi-design)
# Installed too; only --regenerate uses QI_DESIGN_SOURCE_ROOT (it rewrites the source tree's files).
qiwarp_install_programs(qi-design)

# qi-kernels: the full search; rewrites the committed rt_resample/generated/qi_kernels.{h,json}
# (atomically, only when the whole run succeeded) and docs/kernels/.
add_custom_target(qi-kernels
  COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_SOURCE_DIR}/docs/kernels
  COMMAND qi-design --regenerate --overwrite --plots ${PROJECT_SOURCE_DIR}/docs/kernels
  DEPENDS qi-design
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  COMMENT "qi-design: full search, regenerating rt_resample/generated/qi_kernels.{h,json}"
  USES_TERMINAL)
