# meshfix-vol --repair end to end (issue #16), run with cmake -P:
#   -DTOOL=meshfix-vol -DIN=input -DOUT=output.mesh -DEXPECT=valid|refused|same
#   valid:   without --repair exit 1 (the message names what --repair would do for a fold, or
#            what it repairs); with it exit 0, <OUT stem>.repaired.off written (and no other
#            <OUT stem>.repaired.* file), `--check OUT --against` it VALID (0) and against IN
#            exit 1 (naming the displacement with -DMOVED=1); the report's repair object says
#            changed.
#   refused: with --repair exit 1, the message has EXPECT_MESSAGE, neither OUT nor the repaired
#            surface written; the report's repair object has the reason and the steps before it.
#   same:    OUT with and without --repair byte-identical, the repaired surface too (to IN's
#            bits: compared through --check against both).
#   [-DEXPECT_MESSAGE=text] stderr of the run without --repair (valid) or with it (refused).
get_filename_component(_dir ${OUT} DIRECTORY)
get_filename_component(_stem ${OUT} NAME_WE)
set(REPAIRED ${_dir}/${_stem}.repaired.off)
set(REPORT ${_dir}/${_stem}.json)
file(GLOB _old ${_dir}/${_stem}.*)
if(_old)
  file(REMOVE ${_old})
endif()
function(run)
  execute_process(COMMAND ${TOOL} ${ARGN} RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_VARIABLE out)
  message(STATUS "meshfix-vol ${ARGN}: exit ${rc}\n${err}")
  set(rc ${rc} PARENT_SCOPE)
  set(err "${err}" PARENT_SCOPE)
endfunction()
# Runs the tool and fails with `what` unless it exits with `want`.
function(expect_exit want what)
  run(${ARGN})
  if(NOT rc EQUAL want)
    message(FATAL_ERROR "${what} (exit ${rc}, expected ${want})")
  endif()
  set(err "${err}" PARENT_SCOPE)
endfunction()
function(expect_in text what)
  string(FIND "${text}" "${what}" _at)
  if(_at LESS 0)
    message(FATAL_ERROR "stderr does not say \"${what}\"")
  endif()
endfunction()

if(EXPECT STREQUAL "refused")
  expect_exit(1 "the repair should be refused" ${IN} -o ${OUT} --repair --report ${REPORT} -q ${EXTRA_ARGS})
  expect_in("${err}" "${EXPECT_MESSAGE}")
  if(EXISTS ${OUT} OR EXISTS ${REPAIRED})
    message(FATAL_ERROR "a refused repair wrote ${OUT} or ${REPAIRED}")
  endif()
  file(READ ${REPORT} rep)
  string(JSON status GET "${rep}" status)
  string(JSON stage GET "${rep}" failed_stage)
  if(NOT status STREQUAL "invalid_input" OR NOT stage STREQUAL "repair")
    message(FATAL_ERROR "report: status ${status}, failed_stage ${stage}; expected invalid_input at repair")
  endif()
  # The report keeps the steps done before the refusal, and the refusal's reason.
  string(JSON refused GET "${rep}" repair refused)
  string(JSON steps LENGTH "${rep}" repair steps)
  string(FIND "${refused}" "${EXPECT_MESSAGE}" _at)
  if(_at LESS 0 OR steps LESS 2)
    message(FATAL_ERROR "report: repair.refused '${refused}', ${steps} steps listed")
  endif()
  return()
endif()

if(EXPECT STREQUAL "same")
  expect_exit(0 "the plain run failed" ${IN} -o ${_dir}/${_stem}.plain.mesh -q)
  expect_exit(0 "the --repair run failed" ${IN} -o ${OUT} --repair -q)
  file(SHA256 ${_dir}/${_stem}.plain.mesh _a)
  file(SHA256 ${OUT} _b)
  if(NOT _a STREQUAL _b)
    message(FATAL_ERROR "--repair changed the output of a model that needs no repair")
  endif()
  expect_exit(0 "the output is not VALID against the input (bit-identical boundary)" --check ${OUT} --against ${IN})
  expect_exit(0 "the output is not VALID against the repaired surface" --check ${OUT} --against ${REPAIRED})
  return()
endif()

# valid
expect_exit(1 "without --repair the input should be rejected" ${IN} -o ${OUT} -q)
if(DEFINED EXPECT_MESSAGE)
  expect_in("${err}" "${EXPECT_MESSAGE}")
endif()
expect_exit(0 "meshfix-vol --repair failed" ${IN} -o ${OUT} --repair --report ${REPORT} -q ${EXTRA_ARGS})
expect_in("${err}" "repair folds: ")
file(GLOB _repaired ${_dir}/${_stem}.repaired.*)
if(NOT _repaired STREQUAL REPAIRED)
  message(FATAL_ERROR "expected exactly ${REPAIRED}, found: ${_repaired}")
endif()
expect_exit(0 "--check against the repaired surface is not VALID" --check ${OUT} --against ${REPAIRED})
expect_in("${err}" "VALID")
expect_exit(1 "--check against the original input should be INVALID" --check ${OUT} --against ${IN})
if(MOVED)  # vertices moved (a fold): the check names how far
  expect_in("${err}" "max boundary deviation")
endif()
file(READ ${REPORT} rep)
string(JSON changed GET "${rep}" repair changed)
string(JSON status GET "${rep}" status)
if(NOT changed OR NOT status STREQUAL "valid")
  message(FATAL_ERROR "report: repair.changed ${changed}, status ${status}")
endif()
