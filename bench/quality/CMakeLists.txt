# The quality bench (core issue): the thesis's experiments on natural images, double reference path.
add_library(qiwarp_quality STATIC quality_experiments.cpp line_plot.cpp)
target_include_directories(qiwarp_quality PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(qiwarp_quality PUBLIC rt_resample rt_platform)  # rt_platform: load_image (PNG, JPEG)
qiwarp_target_warnings(qiwarp_quality)

find_package(Threads REQUIRED)
add_executable(rt-quality rt_quality_main.cpp)
target_link_libraries(rt-quality PRIVATE qiwarp_quality rt_platform Threads::Threads)
target_include_directories(rt-quality PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)  # bench_frames.h
qiwarp_target_warnings(rt-quality)
qiwarp_install_programs(rt-quality)

if(QIWARP_BUILD_TESTS)
  # The output folder is made with std::filesystem, not a shell: a quote and a ';' in its name are
  # just characters (no 'pwned' file appears, the results land in the folder as named).
  set(_odd_dir "${CMAKE_CURRENT_BINARY_DIR}/odd dir/it's; touch pwned")
  add_test(NAME rt_quality_out_dir_is_not_a_shell_word COMMAND sh -c
    "rm -rf \"$1/odd dir\" && cd \"$1\" && \"$2\" --fast --kernels sacht-linear --images \"$3\" --out \"$4\" && test -f \"$4/quality.md\" && test ! -e pwned && echo out-dir-ok"
    sh ${CMAKE_CURRENT_BINARY_DIR} $<TARGET_FILE:rt-quality>
    /usr/lib/python3/dist-packages/skimage/data/chessboard_GRAY.png "${_odd_dir}")
  set_tests_properties(rt_quality_out_dir_is_not_a_shell_word PROPERTIES LABELS cli TIMEOUT 300
                       PASS_REGULAR_EXPRESSION "out-dir-ok")
  # The compounding curves on a small crop (seconds), checked against what the kernels must do.
  set(_chelsea /usr/lib/python3/dist-packages/skimage/data/chelsea.png)
  add_test(NAME rt_quality_compounding COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/compounding_test.sh
           $<TARGET_FILE:rt-quality> ${_chelsea} ${CMAKE_CURRENT_BINARY_DIR}/compounding_test)
  set_tests_properties(rt_quality_compounding PROPERTIES LABELS cli TIMEOUT 300
                       PASS_REGULAR_EXPRESSION "compounding-ok")
  # --update-kernels-md on temporary files: the block replaced, the rest byte-identical, no markers refused.
  add_test(NAME rt_quality_update_kernels_md COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/kernels_md_test.sh
           $<TARGET_FILE:rt-quality> ${_chelsea} ${CMAKE_CURRENT_BINARY_DIR}/kernels_md_test)
  set_tests_properties(rt_quality_update_kernels_md PROPERTIES LABELS cli TIMEOUT 300
                       PASS_REGULAR_EXPRESSION "kernels-md-ok")
endif()
