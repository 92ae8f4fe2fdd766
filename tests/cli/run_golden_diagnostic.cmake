# One golden diagnostics case: `qlcc check CASE.json` run in CASE_DIR (so the
# rendered FILE is the bare file name, the same on every machine).
# Inputs: QLCC, CASE_DIR, CASE, ACTUAL_DIR. Environment QLCC_REBASE=1 rewrites
# CASE.stderr and CASE.exit from the actual run.
execute_process(COMMAND ${QLCC} check ${CASE}.json
  WORKING_DIRECTORY ${CASE_DIR}
  RESULT_VARIABLE actual_exit
  OUTPUT_VARIABLE actual_stdout
  ERROR_VARIABLE actual_stderr)

if("$ENV{QLCC_REBASE}" STREQUAL "1")
  file(WRITE ${CASE_DIR}/${CASE}.stderr "${actual_stderr}")
  file(WRITE ${CASE_DIR}/${CASE}.exit "${actual_exit}\n")
  message(STATUS "rebased ${CASE}: exit ${actual_exit}")
  return()
endif()

set(failed FALSE)
if(NOT EXISTS ${CASE_DIR}/${CASE}.exit OR NOT EXISTS ${CASE_DIR}/${CASE}.stderr)
  message(FATAL_ERROR "${CASE}: missing ${CASE}.exit or ${CASE}.stderr; run with QLCC_REBASE=1 to create them\n"
                      "actual exit ${actual_exit}, stderr:\n${actual_stderr}")
endif()
file(READ ${CASE_DIR}/${CASE}.exit expected_exit)
string(STRIP "${expected_exit}" expected_exit)
file(READ ${CASE_DIR}/${CASE}.stderr expected_stderr)

if(NOT actual_exit STREQUAL expected_exit)
  message("${CASE}: exit code ${actual_exit}, expected ${expected_exit}")
  set(failed TRUE)
endif()
if(NOT actual_stderr STREQUAL expected_stderr)
  file(MAKE_DIRECTORY ${ACTUAL_DIR})
  file(WRITE ${ACTUAL_DIR}/${CASE}.stderr "${actual_stderr}")
  find_program(DIFF diff)
  if(DIFF)
    execute_process(COMMAND ${DIFF} -u --label expected/${CASE}.stderr --label actual/${CASE}.stderr
      ${CASE_DIR}/${CASE}.stderr ${ACTUAL_DIR}/${CASE}.stderr OUTPUT_VARIABLE d)
    message("${CASE}: stderr differs:\n${d}")
  else()
    message("${CASE}: stderr differs.\nexpected:\n${expected_stderr}\nactual:\n${actual_stderr}")
  endif()
  set(failed TRUE)
endif()
# A crash or an internal error is never an acceptable diagnostic.
if(actual_exit GREATER 2 OR NOT actual_exit MATCHES "^[0-9]+$")
  message("${CASE}: qlcc did not exit cleanly (${actual_exit})")
  set(failed TRUE)
endif()
if(failed)
  message(FATAL_ERROR "${CASE}: golden mismatch (QLCC_REBASE=1 ctest -R golden_diagnostics rewrites the expected files)")
endif()
