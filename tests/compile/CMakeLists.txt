# End-to-end tests of `qlcc compile SPEC -o DIR` through the real binary
# (compile_test.py, Debian's /usr/bin/python3 with python3-jsonschema):
#  - golden: report.json, report.md and the emitted C of each example that
#    compiles, and the DIR.failed report of one that cannot, against
#    tests/compile/golden/<case>/ (QLCC_REBASE=1 in the environment rebases;
#    a mismatch prints a unified diff); schema and SVG checks on each;
#  - variants of examples/maglev/maglev.json (cases/: servo and ADRC in every
#    numeric type): exit 0, meets_specs with the peak effort margin, the C
#    built strictly with gcc and run in the codegen harness's driver;
#  - determinism, a failed design beside a good output, stale temporary
#    folders of a killed run, usage errors, --force.
if(NOT TARGET qlcc)
  return()
endif()
find_program(QLCC_COMPILE_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
qlcc_require(QLCC_COMPILE_PYTHON python3-jsonschema "/usr/bin/python3 (with python3-jsonschema)")
find_program(QLCC_COMPILE_GCC gcc)
qlcc_require(QLCC_COMPILE_GCC gcc "gcc")

set(script ${CMAKE_CURRENT_SOURCE_DIR}/compile_test.py)
set(work ${CMAKE_CURRENT_BINARY_DIR}/work)
set(qlcc $<TARGET_FILE:qlcc>)
set(src ${PROJECT_SOURCE_DIR})

# The sanitizer build runs each compile 10-30x slower than Release (a maglev
# compile: 1.7 s Release, 40-50 s under ASan+UBSan on a loaded 2-core
# machine), and killed_mid_write runs 14 of them.
set(compile_timeout 600)
if(QLCC_SANITIZE)
  set(compile_timeout 1800)
endif()
function(qlcc_compile_test name labels)
  add_test(NAME compile.${name} COMMAND ${QLCC_COMPILE_PYTHON} ${script} ${ARGN} WORKING_DIRECTORY ${src})
  set_tests_properties(compile.${name} PROPERTIES TIMEOUT ${compile_timeout} ENVIRONMENT "QLCC_SOURCE_DIR=${src}"
                       LABELS "${labels}")
endfunction()

# Golden cases: <case> -> spec (relative to the source folder).
set(golden_cases
  "maglev=examples/maglev/maglev.json"
  "maglev-seed=examples/maglev/maglev-seed.json"
  "maglev-nonlinear=examples/maglev/maglev-nonlinear.json"
  # The maglev against load steps of +-0.3 V at the coil (one at rest at
  # once, one 0.3 s in) and a random load: each load step verified at rest
  # and at +-2 mm against specs.disturbance.
  "maglev-disturbance=examples/maglev/maglev-disturbance.json"
  # A DC motor whose gain may be anywhere from 0.3 to 3 times the nominal:
  # the ADRC designed for the nominal plant overshoots 14 % at 0.3; designed
  # for the range, it meets every spec at the corners and the samples.
  "dc-motor-gain-range=examples/dc-motor/dc-motor-gain-range.json"
  # The maglev's equations over gaps from 15 to 25 mm (PID, float32): every
  # corner and sample of the range verified from rest there.
  "maglev-gap-range=examples/maglev/maglev-gap-range.json"
  # The maglev with qlcc's PID in q31: meets every spec.
  "maglev-pid-q31=tests/compile/cases/maglev-pid-q31.json"
  "seed-fixed-e52-alpha25=examples/seed/fixed-e52-alpha25.json"
  "seed-tf-e513-pi=examples/seed/tf-e513-pi.json"
  "seed-tf-e52-alpha25=examples/seed/tf-e52-alpha25.json"
  # The seed's chapter-5 examples with no admissible K (exit 1, no C): the
  # S-root locus terminates before the admissible region (alpha 10, 5; the
  # 0.1 s lead at 25), or stability ends before the 2.5 % static error
  # (e513); DIR.failed reports the closest gain and its simulated figures.
  "seed-tf-e52-alpha10=examples/seed/tf-e52-alpha10.json"
  "seed-tf-e52-alpha5=examples/seed/tf-e52-alpha5.json"
  "seed-tf-e512-alpha25=examples/seed/tf-e512-alpha25.json"
  "seed-tf-e513=examples/seed/tf-e513.json"
  # The maglev servo and ADRC in q15: the float64 update meets every spec, the
  # q15 C does not (limit cycles, overshoot, small steps lost): exit 1, the
  # report names the state that lacks resolution, the word length it needs
  # and q31, which meets every spec. The wide-range one declares y in [-5, 5].
  "maglev-adrc-q15=tests/compile/failing/maglev-adrc-q15.json"
  "maglev-servo-q15=tests/compile/failing/maglev-servo-q15.json"
  # A slow first-order process (600 s, 1 s samples) and a DC motor servo in
  # q15: the integrator's Q format cannot resolve the small steps (the
  # process's 0.02 step gives u == 0, its 0.2 step ends 6.8 % off; the
  # motor's small steps end 3-15 % off in a limit cycle): exit 1 naming the
  # integrator and the word it needs; q31 meets every spec.
  "slow-process-q15=tests/compile/failing/slow-process-q15.json"
  "dc-motor-small-steps-q15=tests/compile/failing/dc-motor-small-steps-q15.json"
  "maglev-adrc-q15-wide-range=tests/compile/failing/maglev-adrc-q15-wide-range.json"
  # The maglev PID in q15: as the servo and ADRC, the integral lacks
  # resolution (a limit cycle), q31 meets every spec.
  "maglev-pid-q15=tests/compile/failing/maglev-pid-q15.json")
foreach(entry IN LISTS golden_cases)
  string(REPLACE "=" ";" pair ${entry})
  list(GET pair 0 case)
  list(GET pair 1 spec)
  qlcc_compile_test(golden.${case} golden golden ${qlcc} ${src} ${case} ${spec} ${work}/golden)
  # Its output folder, read by tests/independent.
  set_tests_properties(compile.golden.${case} PROPERTIES FIXTURES_SETUP golden_${case})
endforeach()

# The variants read the maglev variants fixture (tests/codegen/CMakeLists.txt):
# each spec compiled once per run, read by every test of its emitted C.
if(DEFINED QLCC_MAGLEV_VARIANTS_DIR)
  qlcc_compile_test(variant.maglev toolchain variant ${QLCC_MAGLEV_VARIANTS_DIR}/maglev ${src} examples/maglev/maglev.json
                    ${QLCC_COMPILE_GCC})
  set_tests_properties(compile.variant.maglev PROPERTIES FIXTURES_REQUIRED maglev_variants)
  file(GLOB variant_specs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cases/*.json)
  foreach(spec_file IN LISTS variant_specs)
    get_filename_component(case ${spec_file} NAME_WE)
    file(RELATIVE_PATH spec ${src} ${spec_file})
    qlcc_compile_test(variant.${case} toolchain variant ${QLCC_MAGLEV_VARIANTS_DIR}/${case} ${src} ${spec} ${QLCC_COMPILE_GCC})
    set_tests_properties(compile.variant.${case} PROPERTIES FIXTURES_REQUIRED maglev_variants)
  endforeach()
endif()

# One compile per architecture and numeric type through the binary, in both
# passes (the sanitizer pass's end-to-end compiles): servo q31, ADRC q31, tf
# float64, fixed float32.
foreach(entry IN ITEMS "servo-q31=examples/maglev/maglev.json" "adrc-q31=tests/compile/cases/maglev-adrc-q31.json"
                       "tf-float64=tests/compile/sanitize/tf-float64.json"
                       "fixed-float32=tests/compile/sanitize/fixed-float32.json")
  string(REPLACE "=" ";" pair ${entry})
  list(GET pair 0 case)
  list(GET pair 1 spec)
  qlcc_compile_test(sanitize.${case} "e2e;sanitize" sanitize ${qlcc} ${src} ${spec} ${work}/sanitize/${case}
                    ${QLCC_COMPILE_GCC})
endforeach()

qlcc_compile_test(deterministic e2e deterministic ${qlcc} ${src} examples/maglev/maglev.json ${work}/deterministic)
qlcc_compile_test(failed_keeps_good e2e failed ${qlcc} ${src} examples/maglev/maglev.json
                  examples/maglev/maglev-seed.json ${work}/failed)
qlcc_compile_test(stale_temporaries e2e stale ${qlcc} ${src} examples/maglev/maglev.json ${work}/stale)
qlcc_compile_test(usage e2e usage ${qlcc} ${src} examples/maglev/maglev.json ${work}/usage)
qlcc_compile_test(force e2e force ${qlcc} ${src} examples/maglev/maglev.json ${work}/force)
qlcc_compile_test(load_steps e2e load_steps ${qlcc} ${src} examples/maglev/maglev-disturbance.json ${work}/load_steps)
qlcc_compile_test(operating_range e2e operating_range ${qlcc} ${src} examples/maglev/maglev-gap-range.json
                  ${work}/operating_range)
qlcc_compile_test(killed_mid_write e2e killed ${qlcc} ${src} examples/maglev/maglev.json
                  tests/compile/cases/maglev-servo-float64.json ${work}/killed)

# The atomic folder replacement on its own (the cli sources are compiled
# into the executable, not a library, so the one file is compiled here).
add_executable(compile_output_folder_tests output_folder_test.cc ${PROJECT_SOURCE_DIR}/compiler/cli/output_folder.cc
               ${PROJECT_SOURCE_DIR}/compiler/cli/signal_cleanup.cc)
target_include_directories(compile_output_folder_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(compile_output_folder_tests PRIVATE fmt::fmt GTest::gtest_main)
target_compile_definitions(compile_output_folder_tests PRIVATE
  OUTPUT_FOLDER_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/output-folder-work")
gtest_discover_tests(compile_output_folder_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
