# The adversarial corpus: every cases/*.json is one ctest
# `adversarial.<case>`, run through the real qlcc binary by run_case.py, which
# asserts the exit code, the diagnostics and a wall-time bound (run_case.py's
# docstring gives the case format). Inputs too big to commit (a 100 MB file, a
# 10 MB name, 10^5 brackets) are generated at test time into this build folder.
# The sanitizer build (QLCC_SANITIZE) runs several times slower: its time
# bounds are scaled by QLCC_ADVERSARIAL_TIME_SCALE.
if(NOT TARGET qlcc)
  return()
endif()
find_program(QLCC_ADVERSARIAL_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
qlcc_require(QLCC_ADVERSARIAL_PYTHON python3 "python3 (/usr/bin/python3)")

if(QLCC_SANITIZE)
  set(QLCC_ADVERSARIAL_TIME_SCALE 6 CACHE STRING "time bounds of adversarial cases x this")
else()
  set(QLCC_ADVERSARIAL_TIME_SCALE 1 CACHE STRING "time bounds of adversarial cases x this")
endif()

file(GLOB adversarial_cases CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cases/*.json)
foreach(case_file IN LISTS adversarial_cases)
  get_filename_component(case ${case_file} NAME_WE)
  add_test(NAME adversarial.${case}
    COMMAND ${QLCC_ADVERSARIAL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/run_case.py
            --qlcc $<TARGET_FILE:qlcc> --case ${case_file}
            --work ${CMAKE_CURRENT_BINARY_DIR}/${case}
            --source-dir ${PROJECT_SOURCE_DIR}
            --time-scale ${QLCC_ADVERSARIAL_TIME_SCALE})
  # The case's time bound is its cost: ctest starts the slow cases first.
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${case_file})
  file(READ ${case_file} case_json)
  string(JSON case_seconds ERROR_VARIABLE case_has_no_bound GET "${case_json}" expect seconds)
  if(case_has_no_bound)
    set(case_seconds 1)
  endif()
  set_tests_properties(adversarial.${case} PROPERTIES LABELS "adversarial" TIMEOUT 600 COST ${case_seconds})
endforeach()

# Fail closed: SIGKILL during `qlcc compile` into an earlier good output, and
# allocation failures (exit 3) under address-space limits -- the latter not in
# the sanitizer build (ASan reserves terabytes of address space).
set(fail_closed_args)
if(NOT QLCC_SANITIZE)
  set(fail_closed_args --oom)
endif()
add_test(NAME adversarial.fail_closed
  COMMAND ${QLCC_ADVERSARIAL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/fail_closed_test.py
          --qlcc $<TARGET_FILE:qlcc> --work ${CMAKE_CURRENT_BINARY_DIR}/fail_closed
          --source-dir ${PROJECT_SOURCE_DIR} ${fail_closed_args})
# The SIGKILL protocol: 14 compiles killed at chosen points, in the Release
# pass only (the sanitizer build adds nothing to a test of the file system).
set_tests_properties(adversarial.fail_closed PROPERTIES LABELS "e2e" TIMEOUT 600)

# Lose nothing: output-folder ownership, full disks (tmpfs, ulimit -f),
# signals, inputs that are not regular files, a broken environment. Small
# specs, so that the sanitizer build runs it too.
add_test(NAME adversarial.filesystem
  COMMAND ${QLCC_ADVERSARIAL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/filesystem_test.py
          --qlcc $<TARGET_FILE:qlcc> --work ${CMAKE_CURRENT_BINARY_DIR}/filesystem
          --time-scale ${QLCC_ADVERSARIAL_TIME_SCALE})
set_tests_properties(adversarial.filesystem PROPERTIES LABELS "adversarial" TIMEOUT 600 COST 20)
