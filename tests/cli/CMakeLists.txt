# Tests of the qlcc command line, run through the real binary:
#  - golden diagnostics: every tests/golden/diagnostics/bad-*.json is checked
#    with `qlcc check`; its stderr must equal bad-*.stderr and its exit code
#    bad-*.exit. QLCC_REBASE=1 in the environment rewrites the expected files;
#    a mismatch prints a unified diff.
#  - check_command_test: --json values against closed forms (qlc-theory.md).
#  - spec_schema_test.py: every example validates against
#    dsl-spec/qlcc-spec.schema.json, every bad-*.json the schema can judge is
#    rejected by it (Debian's python3-jsonschema, via /usr/bin/python3).
if(NOT TARGET qlcc)
  return()
endif()

set(golden_dir ${PROJECT_SOURCE_DIR}/tests/golden/diagnostics)
file(GLOB golden_cases CONFIGURE_DEPENDS ${golden_dir}/bad-*.json)
foreach(case_file IN LISTS golden_cases)
  get_filename_component(case ${case_file} NAME_WE)
  add_test(NAME golden_diagnostics.${case}
    COMMAND ${CMAKE_COMMAND} -DQLCC=$<TARGET_FILE:qlcc> -DCASE_DIR=${golden_dir} -DCASE=${case}
            -DACTUAL_DIR=${CMAKE_CURRENT_BINARY_DIR}/golden-actual
            -P ${CMAKE_CURRENT_SOURCE_DIR}/run_golden_diagnostic.cmake)
  set_tests_properties(golden_diagnostics.${case} PROPERTIES LABELS "golden;sanitize")
endforeach()

# Bad nonlinear plants: the same driver on tests/golden/nonlinear.
set(nonlinear_golden_dir ${PROJECT_SOURCE_DIR}/tests/golden/nonlinear)
file(GLOB nonlinear_golden_cases CONFIGURE_DEPENDS ${nonlinear_golden_dir}/bad-*.json)
foreach(case_file IN LISTS nonlinear_golden_cases)
  get_filename_component(case ${case_file} NAME_WE)
  add_test(NAME golden_nonlinear.${case}
    COMMAND ${CMAKE_COMMAND} -DQLCC=$<TARGET_FILE:qlcc> -DCASE_DIR=${nonlinear_golden_dir} -DCASE=${case}
            -DACTUAL_DIR=${CMAKE_CURRENT_BINARY_DIR}/golden-actual-nonlinear
            -P ${CMAKE_CURRENT_SOURCE_DIR}/run_golden_diagnostic.cmake)
  set_tests_properties(golden_nonlinear.${case} PROPERTIES LABELS "golden;sanitize")
endforeach()

add_executable(cli_tests check_command_test.cc)
target_link_libraries(cli_tests PRIVATE qlcc_spec GTest::gtest_main)
target_compile_definitions(cli_tests PRIVATE
  QLCC_SOURCE_DIR="${PROJECT_SOURCE_DIR}" QLCC_BINARY="$<TARGET_FILE:qlcc>")
add_dependencies(cli_tests qlcc)
gtest_discover_tests(cli_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "e2e;sanitize")

# The schema test needs Debian's python3 with jsonschema (the PATH python3 may
# be another installation without it).
find_program(QLCC_DEBIAN_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
set(QLCC_JSONSCHEMA_FOUND FALSE)
if(QLCC_DEBIAN_PYTHON)
  execute_process(COMMAND ${QLCC_DEBIAN_PYTHON} -c "import jsonschema"
    RESULT_VARIABLE jsonschema_rc OUTPUT_QUIET ERROR_QUIET)
  if(jsonschema_rc EQUAL 0)
    set(QLCC_JSONSCHEMA_FOUND TRUE)
  endif()
endif()
qlcc_require(QLCC_JSONSCHEMA_FOUND python3-jsonschema "python3 with jsonschema (/usr/bin/python3)")
add_test(NAME spec_schema
  COMMAND ${QLCC_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/spec_schema_test.py ${PROJECT_SOURCE_DIR})
# 300 mutated specs in Release; 60 in the sanitizer build, where each qlcc
# process starts ten times slower and the fuzzer covers the same ground.
if(QLCC_SANITIZE)
  set(check_mutation_count 60)
else()
  set(check_mutation_count 300)
endif()
add_test(NAME check_mutations
  COMMAND ${QLCC_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_mutations_test.py
          ${PROJECT_SOURCE_DIR} $<TARGET_FILE:qlcc> ${check_mutation_count})
set_tests_properties(spec_schema PROPERTIES LABELS e2e)
# COST: ctest starts the tests in descending cost, so that no long test is
# left running alone at the end of a parallel run.
set_tests_properties(check_mutations PROPERTIES LABELS adversarial COST 300)
