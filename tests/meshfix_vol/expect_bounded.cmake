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
# The exit status and message checks are expect_exit.cmake's, with the tool under the limit.
set(CMD sh -c "ulimit -v ${KB} && exec \"$0\" \"$@\"" ${TOOL})
include(${CMAKE_CURRENT_LIST_DIR}/../meshfix_vol_map/expect_exit.cmake)
foreach(f ${ABSENT})
  if(EXISTS ${f})
    message(FATAL_ERROR "${f} exists after a failed run")
  endif()
endforeach()
