# Runs TOOL ARGS under a 300 MB address-space limit (ulimit -v) and fails unless the exit status
# is EXPECT, stderr contains EXPECT_MESSAGE and none of the files in ABSENT exists afterwards
# (a malformed or oversized input must fail at once with a message, within bounded memory,
# leaving no output). -DTOOL=... "-DARGS=a;b" -DEXPECT=1 "-DEXPECT_MESSAGE=..." ["-DABSENT=f;g"]
# [-DKB=300000]
if(NOT DEFINED KB)
  set(KB 300000)
endif()
foreach(f ${ABSENT})
  file(REMOVE ${f})
endforeach()
execute_process(COMMAND sh -c "ulimit -v ${KB} && exec \"$0\" \"$@\"" ${TOOL} ${ARGS}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL EXPECT)
  message(FATAL_ERROR "exit status ${rc}, expected ${EXPECT}\nstdout: ${out}\nstderr: ${err}")
endif()
if(DEFINED EXPECT_MESSAGE)
  string(FIND "${err}" "${EXPECT_MESSAGE}" at)
  if(at LESS 0)
    message(FATAL_ERROR "stderr does not say \"${EXPECT_MESSAGE}\":\n${err}")
  endif()
endif()
foreach(f ${ABSENT})
  if(EXISTS ${f})
    message(FATAL_ERROR "${f} exists after a failed run")
  endif()
endforeach()
