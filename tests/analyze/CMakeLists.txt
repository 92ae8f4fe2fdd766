# `qlcc analyze` through the real binary (analyze_command_test.cc): the seed
# table of qlc-theory.md section 10, the Monte Carlo against the linear theory
# and section 9, the maglev's critical N, step references, the S-root locus,
# bad inputs (cases/bad-*.json) and usage.
# Label e2e: the Release pass only (the sanitizer pass does not build them).
if(NOT TARGET qlcc OR QLCC_SANITIZE)
  return()
endif()

add_executable(analyze_tests analyze_command_test.cc)
target_link_libraries(analyze_tests PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_features(analyze_tests PRIVATE cxx_std_20)
target_compile_definitions(analyze_tests PRIVATE
  QLCC_SOURCE_DIR="${PROJECT_SOURCE_DIR}" QLCC_BINARY="$<TARGET_FILE:qlcc>")
add_dependencies(analyze_tests qlcc)
gtest_discover_tests(analyze_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 LABELS e2e)
