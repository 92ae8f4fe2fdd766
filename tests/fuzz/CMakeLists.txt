# Fuzzing of the spec pipeline. See README.md here.
#  - qlcc_fuzz_pipeline: the harness (spec_pipeline.h), parse -> lower ->
#    analyze -> design of a spec given as bytes;
#  - replay_corpus + ctest `fuzz_regressions.*`: every input in regressions/
#    (what the fuzzer found) and the seeds (examples/, tests/golden/**/bad-*.json)
#    through the harness, in every build (so under ASan/UBSan in build-asan);
#  - qlcc_spec_fuzzer (only with -DQLCC_FUZZ=ON, clang): the libFuzzer target.
#    `make fuzz` configures build-fuzz with clang and
#    -fsanitize=fuzzer-no-link,address,undefined for the whole library.
add_library(qlcc_fuzz_pipeline STATIC spec_pipeline.cc)
target_include_directories(qlcc_fuzz_pipeline PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(qlcc_fuzz_pipeline PUBLIC qlcc::driver)

add_executable(fuzz_replay_corpus replay_corpus.cc)
target_link_libraries(fuzz_replay_corpus PRIVATE qlcc_fuzz_pipeline)

# A wall-time bound per input (seconds; generous for shared machines: the
# slowest regression takes 3 s of CPU in Release); the sanitizer build runs several times
# slower, so the bound is scaled there.
set(replay_bound 60)
if(QLCC_SANITIZE)
  set(replay_bound 600)
endif()
add_test(NAME fuzz_regressions.found
  COMMAND fuzz_replay_corpus --max-seconds ${replay_bound} ${CMAKE_CURRENT_SOURCE_DIR}/regressions)
add_test(NAME fuzz_regressions.golden_bad
  COMMAND fuzz_replay_corpus --max-seconds ${replay_bound} --prefix bad- --suffix .json
          ${PROJECT_SOURCE_DIR}/tests/golden)
add_test(NAME fuzz_regressions.examples
  COMMAND fuzz_replay_corpus --max-seconds ${replay_bound} --suffix .json ${PROJECT_SOURCE_DIR}/examples)
set_tests_properties(fuzz_regressions.found fuzz_regressions.golden_bad PROPERTIES LABELS "fuzz" TIMEOUT 900)
# One of the longest tests of the sanitizer pass: started early (ctest runs
# the tests in descending COST; a cost set here stays fixed, ctest learns the
# others' from earlier runs in the same build folder).
set_tests_properties(fuzz_regressions.found PROPERTIES COST 100)
# The examples are seeds, not regressions: each is a whole compile (the tf
# designs take seconds), so the sanitizer pass leaves them to the Release one.
set_tests_properties(fuzz_regressions.examples PROPERTIES LABELS "e2e" TIMEOUT 900)

if(QLCC_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "qlcc: QLCC_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++ (Debian packages clang, libclang-rt-14-dev)")
  endif()
  add_executable(qlcc_spec_fuzzer spec_fuzzer.cc)
  target_link_libraries(qlcc_spec_fuzzer PRIVATE qlcc_fuzz_pipeline)
  target_compile_options(qlcc_spec_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(qlcc_spec_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
endif()
