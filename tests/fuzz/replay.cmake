# Corpus replay through a libFuzzer binary (the QIWARP_FUZZ build's fuzz.<parser> tests):
#   cmake -DFUZZER=fuzz_x -DCORPUS=dir [-DEXTRA=dirs-or-files] -P replay.cmake
# Runs FUZZER once on every file of CORPUS and of the EXTRA paths that exist (missing ones are
# skipped with a note: optional test-data packages). libFuzzer given only files runs each once
# and stops at the first crash, naming it.
file(GLOB_RECURSE files LIST_DIRECTORIES false ${CORPUS}/*)
foreach(e IN LISTS EXTRA)
  if(IS_DIRECTORY ${e})
    file(GLOB_RECURSE more LIST_DIRECTORIES false ${e}/*)
    list(APPEND files ${more})
  elseif(EXISTS ${e})
    list(APPEND files ${e})
  else()
    message(STATUS "note: ${e} does not exist (not installed?): skipped")
  endif()
endforeach()
list(LENGTH files n)
if(n EQUAL 0)
  message(FATAL_ERROR "no inputs in ${CORPUS}")
endif()
list(SORT files)
# In chunks: a few hundred paths per command line.
set(done 0)
while(done LESS n)
  list(SUBLIST files ${done} 200 chunk)
  execute_process(COMMAND ${FUZZER} -rss_limit_mb=2048 -timeout=10 ${chunk}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${FUZZER} failed (${rc}):\n${out}")
  endif()
  math(EXPR done "${done} + 200")
endwhile()
message(STATUS "replayed ${n} inputs")
