# Runs CMD with ARGS and fails unless its exit status is EXPECT (ctest's WILL_FAIL cannot tell
# "unreadable" (2) from "invalid" (1)) and, when EXPECT_MESSAGE is set, stderr contains it.
execute_process(COMMAND ${CMD} ${ARGS} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL EXPECT)
  message(FATAL_ERROR "exit status ${rc}, expected ${EXPECT}\nstdout: ${out}\nstderr: ${err}")
endif()
if(DEFINED EXPECT_MESSAGE)
  string(FIND "${err}" "${EXPECT_MESSAGE}" at)
  if(at LESS 0)
    message(FATAL_ERROR "stderr does not say \"${EXPECT_MESSAGE}\":\n${err}")
  endif()
endif()
