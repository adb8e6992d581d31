# Fuzz targets of the parsers of outside data (docs/fuzzing.md).
#
# qiwarp_add_fuzz_target(<parser> SOURCES <files...> LIBS <targets...> [CORPUS_EXTRA <dirs or files...>])
#   Makes the executable fuzz_<parser> from a harness defining LLVMFuzzerTestOneInput (no other
#   target of the build is named fuzz_*). Its seed corpus is tests/fuzz/corpus/<parser>/;
#   CORPUS_EXTRA adds inputs from outside the tree (e.g. Debian's test-data packages), which may be
#   missing: the replay skips them with a note.
#   QIWARP_FUZZ=OFF (the default gcc build): the harness is linked with tests/fuzz/replay_main.cpp,
#     which runs it once over every file of the corpus, and registered as the CTest test
#     fuzz.<parser> (label fuzz).
#   QIWARP_FUZZ=ON (the `fuzz` preset, clang): a libFuzzer binary (linked with -fsanitize=fuzzer;
#     the preset compiles everything with -fsanitize=fuzzer-no-link and ASan+UBSan); fuzz.<parser>
#     replays the same corpus through it (tests/fuzz/replay.cmake), so the sanitized build guards
#     every seed and every crash-<sha1> regression input too.
option(QIWARP_FUZZ "Build the fuzz_* targets as libFuzzer binaries (clang; see the fuzz preset)" OFF)
if(QIWARP_FUZZ AND NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "QIWARP_FUZZ=ON needs clang (libFuzzer): use `cmake --preset fuzz`")
endif()

set(QIWARP_FUZZ_DIR ${PROJECT_SOURCE_DIR}/tests/fuzz)

if(NOT QIWARP_FUZZ AND NOT TARGET qiwarp_fuzz_replay_main)
  add_library(qiwarp_fuzz_replay_main STATIC ${QIWARP_FUZZ_DIR}/replay_main.cpp)
  qiwarp_target_warnings(qiwarp_fuzz_replay_main)
endif()

function(qiwarp_add_fuzz_target parser)
  cmake_parse_arguments(F "" "" "SOURCES;LIBS;CORPUS_EXTRA" ${ARGN})
  if(NOT F_SOURCES)
    message(FATAL_ERROR "qiwarp_add_fuzz_target(${parser}): SOURCES is required")
  endif()
  set(target fuzz_${parser})
  set(corpus ${QIWARP_FUZZ_DIR}/corpus/${parser})
  if(NOT IS_DIRECTORY ${corpus})
    message(FATAL_ERROR "qiwarp_add_fuzz_target(${parser}): no seed corpus ${corpus}")
  endif()
  add_executable(${target} ${F_SOURCES})
  target_link_libraries(${target} PRIVATE ${F_LIBS})
  qiwarp_target_warnings(${target})
  # The harness's own helpers (tests/fuzz/fuzz_support.h).
  target_include_directories(${target} PRIVATE ${QIWARP_FUZZ_DIR})
  if(QIWARP_FUZZ)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
    add_test(NAME fuzz.${parser}
             COMMAND ${CMAKE_COMMAND} -DFUZZER=$<TARGET_FILE:${target}> -DCORPUS=${corpus}
                     "-DEXTRA=${F_CORPUS_EXTRA}" -P ${QIWARP_FUZZ_DIR}/replay.cmake)
  else()
    target_link_libraries(${target} PRIVATE qiwarp_fuzz_replay_main)
    set(extra_args)
    foreach(e IN LISTS F_CORPUS_EXTRA)
      list(APPEND extra_args --optional ${e})
    endforeach()
    add_test(NAME fuzz.${parser} COMMAND ${target} ${corpus} ${extra_args})
  endif()
  set_tests_properties(fuzz.${parser} PROPERTIES LABELS fuzz)
  # The corpus paths for scripts/fuzz.sh (one a line: the seeds, then the extras).
  string(REPLACE ";" "\n" corpus_lines "${corpus};${F_CORPUS_EXTRA}")
  file(WRITE ${PROJECT_BINARY_DIR}/fuzz-targets/${parser}.corpus "${corpus_lines}\n")
  set_property(GLOBAL APPEND PROPERTY QIWARP_FUZZ_TARGETS ${target})
endfunction()
