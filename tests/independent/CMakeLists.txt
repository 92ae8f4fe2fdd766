# Independent checks of the shipped C (shipped_loop_check.py, Debian's
# /usr/bin/python3 with python3-numpy and python3-scipy): each compile output
# folder's emitted C, built by gcc and driven in closed loop against a plant
# discretized by scipy (not by qlcc), must reproduce the figures report.json
# states for its verification runs. One ctest per case, reading the folders
# the compile tests write; "SKIP: ..." (nonlinear plant, no C) is a ctest skip.
# Beside each, loop_margins_check.py recomputes the report's stability
# margins from the spec's plant and the design's controller.
#
# The golden cases' folders are fixtures of tests/compile (golden_<case>).
if(NOT TARGET qlcc)
  return()
endif()
find_program(QLCC_INDEPENDENT_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
set(QLCC_SCIPY_FOUND FALSE)
if(QLCC_INDEPENDENT_PYTHON)
  execute_process(COMMAND ${QLCC_INDEPENDENT_PYTHON} -c "import numpy, scipy.signal"
    RESULT_VARIABLE scipy_rc OUTPUT_QUIET ERROR_QUIET)
  if(scipy_rc EQUAL 0)
    set(QLCC_SCIPY_FOUND TRUE)
  endif()
endif()
qlcc_require(QLCC_SCIPY_FOUND python3-scipy "python3 with numpy and scipy (/usr/bin/python3)")
find_program(QLCC_INDEPENDENT_GCC gcc)
qlcc_require(QLCC_INDEPENDENT_GCC gcc "gcc")

set(script ${CMAKE_CURRENT_SOURCE_DIR}/shipped_loop_check.py)
set(margins_script ${CMAKE_CURRENT_SOURCE_DIR}/loop_margins_check.py)
set(src ${PROJECT_SOURCE_DIR})

function(qlcc_shipped_loop_test name spec dir)
  add_test(NAME independent.shipped_loop.${name}
    COMMAND ${QLCC_INDEPENDENT_PYTHON} ${script} ${src}/${spec} ${dir} --gcc ${QLCC_INDEPENDENT_GCC})
  set_tests_properties(independent.shipped_loop.${name} PROPERTIES
    LABELS toolchain TIMEOUT 120 SKIP_REGULAR_EXPRESSION "^SKIP: " ${ARGN})
  # The margins of the same report (loop_margins_check.py): no C needed.
  add_test(NAME independent.loop_margins.${name}
    COMMAND ${QLCC_INDEPENDENT_PYTHON} ${margins_script} ${src}/${spec} ${dir})
  set_tests_properties(independent.loop_margins.${name} PROPERTIES
    LABELS golden TIMEOUT 120 SKIP_REGULAR_EXPRESSION "^SKIP: " ${ARGN})
endfunction()

# The maglev variants fixture (tests/codegen/CMakeLists.txt). Not its q15
# ones: they are forced compiles of loops that miss the specs in a limit
# cycle large enough that a plant discretized by another implementation
# (1e-15 apart) reaches the transition at another phase of the cycle and
# follows another trajectory; their verdict is the golden failing cases'.
if(DEFINED QLCC_MAGLEV_VARIANTS_DIR)
  foreach(entry IN ITEMS
      "maglev=examples/maglev/maglev.json"
      "maglev-servo-float32=tests/compile/cases/maglev-servo-float32.json"
      "maglev-servo-float64=tests/compile/cases/maglev-servo-float64.json"
      "maglev-adrc-float32=tests/compile/cases/maglev-adrc-float32.json"
      "maglev-adrc-float64=tests/compile/cases/maglev-adrc-float64.json"
      "maglev-adrc-q31=tests/compile/cases/maglev-adrc-q31.json"
      "maglev-pid-float32=tests/compile/cases/maglev-pid-float32.json"
      "maglev-pid-float64=tests/compile/cases/maglev-pid-float64.json"
      "maglev-pid-q31=tests/compile/cases/maglev-pid-q31.json"
      "maglev-servo-delay-float32=tests/compile/cases/maglev-servo-delay-float32.json")
    string(REPLACE "=" ";" pair ${entry})
    list(GET pair 0 case)
    list(GET pair 1 spec)
    qlcc_shipped_loop_test(variant.${case} ${spec} ${QLCC_MAGLEV_VARIANTS_DIR}/${case}
                           FIXTURES_REQUIRED maglev_variants)
  endforeach()
endif()

# The golden cases that emit C, in the folders compile.golden.<case> writes
# (tests/compile/CMakeLists.txt golden_cases). maglev-nonlinear SKIPs (the
# verification's plant is the nonlinear ODE) and stays listed so that a change
# of that is seen.
foreach(entry IN ITEMS
    "maglev=examples/maglev/maglev.json"
    "maglev-nonlinear=examples/maglev/maglev-nonlinear.json"
    "maglev-disturbance=examples/maglev/maglev-disturbance.json"
    "dc-motor-gain-range=examples/dc-motor/dc-motor-gain-range.json"
    "seed-fixed-e52-alpha25=examples/seed/fixed-e52-alpha25.json"
    "seed-tf-e513-pi=examples/seed/tf-e513-pi.json"
    "seed-tf-e52-alpha25=examples/seed/tf-e52-alpha25.json")
  string(REPLACE "=" ";" pair ${entry})
  list(GET pair 0 case)
  list(GET pair 1 spec)
  qlcc_shipped_loop_test(golden.${case} ${spec} ${CMAKE_BINARY_DIR}/tests/compile/work/golden/${case}
                         FIXTURES_REQUIRED golden_${case} DEPENDS compile.golden.${case})
endforeach()
