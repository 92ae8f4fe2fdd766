include(GoogleTest)

# Every test carries one of the labels
#   unit         a stage's own tests, in process (tests/unit, tests/architecture)
#   golden       output compared with files under tests/ (compile, diagnostics)
#   e2e          the qlcc binary end to end (tests/compile, tests/analyze, tests/cli)
#   toolchain    the emitted C on gcc, clang, the Cortex-M4 compiler and QEMU,
#                and the installed CMake package (tests/cmake_package)
#   adversarial  hostile and careless inputs (tests/adversarial)
#   fuzz         the fuzzer's regressions and seeds replayed (tests/fuzz)
# and, besides, sanitize when it also runs in the sanitizer pass beyond the
# unit, adversarial and fuzz labels (make test-sanitize: ctest -L
# 'unit|adversarial|fuzz|sanitize').
#
# Unit tests: one executable per stage, from tests/unit/<stage>/*_test.cc,
# linked against that stage's library.
file(GLOB unit_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/unit/*)
foreach(dir IN LISTS unit_dirs)
  if(IS_DIRECTORY ${dir})
    get_filename_component(stage ${dir} NAME)
    file(GLOB test_sources CONFIGURE_DEPENDS ${dir}/*_test.cc)
    if(test_sources)
      add_executable(${stage}_unit_tests ${test_sources})
      target_link_libraries(${stage}_unit_tests PRIVATE qlcc_${stage} GTest::gtest_main)
      target_compile_definitions(${stage}_unit_tests PRIVATE
        QLCC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
      if(stage STREQUAL "spec")
        # The spec stage's tests reach its symbolic internals, which no other
        # stage sees.
        target_link_libraries(${stage}_unit_tests PRIVATE PkgConfig::GINAC)
      endif()
      if(stage STREQUAL "report")
        # The report tests read the sample compile (sample_report.h), made by
        # the driver once per process: one ctest runs them all.
        target_link_libraries(${stage}_unit_tests PRIVATE qlcc::driver)
        add_test(NAME report.unit COMMAND ${stage}_unit_tests)
        set_tests_properties(report.unit PROPERTIES ENVIRONMENT "QLCC_SOURCE_DIR=${PROJECT_SOURCE_DIR}" LABELS unit)
      else()
        gtest_discover_tests(${stage}_unit_tests DISCOVERY_TIMEOUT 60
          PROPERTIES ENVIRONMENT "QLCC_SOURCE_DIR=${PROJECT_SOURCE_DIR}" LABELS unit)
      endif()
    endif()
  endif()
endforeach()

# Other test areas (golden, end-to-end, back-to-back, embedded, adversarial)
# bring their own CMakeLists.txt.
file(GLOB area_lists ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
foreach(list IN LISTS area_lists)
  get_filename_component(area ${list} DIRECTORY)
  add_subdirectory(${area})
endforeach()
