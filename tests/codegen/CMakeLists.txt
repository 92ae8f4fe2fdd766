# Tests of the emitted C on real compilers and on an emulated Cortex-M4:
# strict host compiles (gcc, clang), back-to-back replay against the
# compiler's own simulation, QEMU runs, sizes and the step's instruction
# bound. The tools are Debian packages of the top-level Makefile's PACKAGES;
# a missing one fails the test that needs it with the package's name (no
# silent skip). The emitted C does not depend on how qlcc was built, so these
# run in the Release pass only (label toolchain).
if(QLCC_SANITIZE)
  return()
endif()
find_program(QLCC_GCC gcc)
find_program(QLCC_CLANG clang)
find_program(QLCC_NM nm)
find_program(QLCC_ARM_GCC arm-none-eabi-gcc)
find_program(QLCC_ARM_SIZE arm-none-eabi-size)
find_program(QLCC_QEMU_ARM qemu-system-arm)
find_program(QLCC_VALGRIND valgrind)
find_program(QLCC_CPPCHECK cppcheck)
foreach(tool QLCC_GCC QLCC_CLANG QLCC_NM QLCC_ARM_GCC QLCC_ARM_SIZE QLCC_QEMU_ARM QLCC_VALGRIND QLCC_CPPCHECK)
  if(NOT ${tool})
    set(${tool} "")
  endif()
endforeach()

add_executable(codegen_target_tests target_test.cc)
target_link_libraries(codegen_target_tests PRIVATE qlcc::codegen GTest::gtest_main)
target_compile_definitions(codegen_target_tests PRIVATE
  QLCC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  CODEGEN_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/work"
  CODEGEN_ARM_DIR="${CMAKE_CURRENT_SOURCE_DIR}/arm"
  CODEGEN_DRIVER="${CMAKE_CURRENT_SOURCE_DIR}/driver.c.in"
  TOOL_GCC="${QLCC_GCC}" TOOL_CLANG="${QLCC_CLANG}" TOOL_NM="${QLCC_NM}"
  TOOL_ARM_GCC="${QLCC_ARM_GCC}" TOOL_ARM_SIZE="${QLCC_ARM_SIZE}" TOOL_QEMU_ARM="${QLCC_QEMU_ARM}")
gtest_discover_tests(codegen_target_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900 LABELS toolchain)

# The maglev example and its variants, each compiled once per run by the
# pipeline qlcc compile runs (example_fixture.cc) into ${fixture_dir}/<name>/:
# the fixture every test below reads (and tests/compile's variant checks).
# SPEC+force: a spec whose emitted arithmetic misses the specs (the q15
# maglev loops, tests/compile/failing/), compiled with --force so that its C
# is still checked bit for bit against the compiler's model and on the target.
set(fixture_dir ${CMAKE_CURRENT_BINARY_DIR}/variants)
set(QLCC_MAGLEV_VARIANTS_DIR ${fixture_dir} CACHE INTERNAL "the maglev variants fixture's folder")
set(variants
  "maglev=examples/maglev/maglev.json"
  "maglev-servo-float32=tests/compile/cases/maglev-servo-float32.json"
  "maglev-servo-float64=tests/compile/cases/maglev-servo-float64.json"
  "maglev-servo-q15=tests/compile/failing/maglev-servo-q15.json+force"
  "maglev-adrc-float32=tests/compile/cases/maglev-adrc-float32.json"
  "maglev-adrc-float64=tests/compile/cases/maglev-adrc-float64.json"
  "maglev-adrc-q15=tests/compile/failing/maglev-adrc-q15.json+force"
  "maglev-adrc-q31=tests/compile/cases/maglev-adrc-q31.json"
  "maglev-pid-float32=tests/compile/cases/maglev-pid-float32.json"
  "maglev-pid-float64=tests/compile/cases/maglev-pid-float64.json"
  "maglev-pid-q15=tests/compile/failing/maglev-pid-q15.json+force"
  "maglev-pid-q31=tests/compile/cases/maglev-pid-q31.json"
  # The servo with a computation delay of one sample (its u_prev state).
  "maglev-servo-delay-float32=tests/compile/cases/maglev-servo-delay-float32.json")
add_executable(qlcc_example_fixture example_fixture.cc)
target_link_libraries(qlcc_example_fixture PRIVATE qlcc::driver GTest::gtest)
target_compile_definitions(qlcc_example_fixture PRIVATE
  QLCC_SOURCE_DIR="${PROJECT_SOURCE_DIR}" CODEGEN_DRIVER="${CMAKE_CURRENT_SOURCE_DIR}/driver.c.in")
add_test(NAME codegen.maglev_variants COMMAND qlcc_example_fixture ${fixture_dir} ${variants})
set_tests_properties(codegen.maglev_variants PROPERTIES FIXTURES_SETUP maglev_variants LABELS toolchain TIMEOUT 300)

set(example_definitions
  QLCC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  CODEGEN_FIXTURE_DIR="${fixture_dir}"
  CODEGEN_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/work"
  CODEGEN_ARM_DIR="${CMAKE_CURRENT_SOURCE_DIR}/arm"
  CODEGEN_DRIVER="${CMAKE_CURRENT_SOURCE_DIR}/driver.c.in"
  TOOL_GCC="${QLCC_GCC}" TOOL_CLANG="${QLCC_CLANG}" TOOL_ARM_GCC="${QLCC_ARM_GCC}" TOOL_ARM_SIZE="${QLCC_ARM_SIZE}"
  TOOL_QEMU_ARM="${QLCC_QEMU_ARM}" TOOL_VALGRIND="${QLCC_VALGRIND}")

# Sizes, QEMU bit-identity and the report's Code figures (example_target_test.cc).
add_executable(codegen_example_target_tests example_target_test.cc)
target_link_libraries(codegen_example_target_tests PRIVATE qlcc::codegen GTest::gtest_main)
add_dependencies(codegen_example_target_tests qlcc)
target_compile_definitions(codegen_example_target_tests PRIVATE ${example_definitions} QLCC_BINARY="$<TARGET_FILE:qlcc>")
gtest_discover_tests(codegen_example_target_tests DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT 120 LABELS toolchain FIXTURES_REQUIRED maglev_variants)

# Back-to-back and the extreme inputs (example_back_to_back_test.cc).
add_executable(codegen_example_back_to_back_tests example_back_to_back_test.cc)
target_link_libraries(codegen_example_back_to_back_tests PRIVATE qlcc::codegen GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(codegen_example_back_to_back_tests PRIVATE ${example_definitions})
gtest_discover_tests(codegen_example_back_to_back_tests DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT 120 LABELS toolchain FIXTURES_REQUIRED maglev_variants)

# make bench's step bound as a test too: instructions per step of the maglev
# servo/ADRC in q31, q15 and float32 (callgrind; the servo's fixed point
# unrolled, the ADRC's in tables) within m (w M + s R + F), see
# bench/step_instructions.sh, on the fixture's folders.
if(QLCC_VALGRIND)
  add_test(NAME codegen.step_instructions_bound
           COMMAND ${PROJECT_SOURCE_DIR}/bench/step_instructions.sh ${fixture_dir}/maglev ${fixture_dir}/maglev-adrc-q31
                   ${fixture_dir}/maglev-servo-q15 ${fixture_dir}/maglev-adrc-q15
                   ${fixture_dir}/maglev-servo-float32 ${fixture_dir}/maglev-adrc-float32)
else()
  add_test(NAME codegen.step_instructions_bound
           COMMAND ${CMAKE_COMMAND} -E echo "valgrind not found: install the Debian package 'valgrind' (make setup)")
  set_tests_properties(codegen.step_instructions_bound PROPERTIES WILL_FAIL TRUE)
endif()
set_tests_properties(codegen.step_instructions_bound PROPERTIES
  TIMEOUT 120 LABELS toolchain FIXTURES_REQUIRED maglev_variants)

# The top-level README's interrupt example, compiled strictly with the golden
# maglev C and run: the absolute command at rest is the operating point's.
add_test(NAME codegen.readme_isr_example
         COMMAND ${QLCC_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/readme_isr_example_test.py ${PROJECT_SOURCE_DIR}
                 ${QLCC_GCC} ${CMAKE_CURRENT_BINARY_DIR}/work/readme_isr_example)
set_tests_properties(codegen.readme_isr_example PROPERTIES LABELS toolchain TIMEOUT 60)

# MISRA C:2012 (cppcheck's addon) over every emitted variant: the maglev
# fixture's servo, ADRC and PID in the four numeric types (with and without an
# operating point; the servo's fixed point unrolled, the others in tables) and
# the static gain of the hand-made cases (a controller without state), in
# both fixed-point layouts: every finding must be a deviation the folder's
# README lists.
set(misra_folders)
foreach(entry IN LISTS variants)
  string(REPLACE "=" ";" pair ${entry})
  list(GET pair 0 name)
  list(APPEND misra_folders ${fixture_dir}/${name})
endforeach()
foreach(numeric float32 float64 q15 q31 q15_unrolled q31_unrolled)
  list(APPEND misra_folders ${PROJECT_SOURCE_DIR}/tests/golden/codegen/gain_${numeric})
endforeach()
add_test(NAME codegen.misra
         COMMAND ${QLCC_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/misra_check.py "${QLCC_CPPCHECK}"
                 ${PROJECT_SOURCE_DIR}/runtime ${CMAKE_CURRENT_BINARY_DIR}/work/misra ${misra_folders})
set_tests_properties(codegen.misra PROPERTIES LABELS toolchain TIMEOUT 300 FIXTURES_REQUIRED maglev_variants)

# The software-in-the-loop program of the emitted folder, built and run with
# cmake and ctest alone; its figures against the report's (q31 absolute,
# float32 absolute, float64 without an operating point, and a forced q15
# whose figures miss the specs).
add_test(NAME codegen.sil_example
         COMMAND ${QLCC_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/sil_example_test.py ${CMAKE_COMMAND}
                 ${CMAKE_CTEST_COMMAND} ${CMAKE_CURRENT_BINARY_DIR}/work/sil
                 ${fixture_dir}/maglev ${fixture_dir}/maglev-servo-float32 ${fixture_dir}/maglev-servo-float64
                 ${fixture_dir}/maglev-servo-q15+fails)
set_tests_properties(codegen.sil_example PROPERTIES LABELS toolchain TIMEOUT 120 FIXTURES_REQUIRED maglev_variants)

# The step's instructions on the Cortex-M4, counted under QEMU (one
# instruction per translation block), against the report's bound: the maglev
# example (q31, unrolled), the q31 ADRC (tables), and the q15 servo
# (unrolled) and ADRC (tables).
add_test(NAME codegen.cortex_m4_step_instructions
         COMMAND ${PROJECT_SOURCE_DIR}/bench/cortex_m4_step_instructions.sh ${fixture_dir}/maglev
                 ${fixture_dir}/maglev-adrc-q31 ${fixture_dir}/maglev-servo-q15 ${fixture_dir}/maglev-adrc-q15)
set_tests_properties(codegen.cortex_m4_step_instructions PROPERTIES
  TIMEOUT 300 LABELS toolchain FIXTURES_REQUIRED maglev_variants)
