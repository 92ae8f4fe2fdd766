# Tests of the emitted C on real compilers and on an emulated Cortex-M4:
# strict host compiles (gcc, clang), back-to-back replay against the
# compiler's own simulation, and QEMU runs. The tools are Debian packages of
# the top-level Makefile's PACKAGES; a missing one fails the test that needs
# it with the package's name (no silent skip).
find_program(QLCC_GCC gcc)
find_program(QLCC_CLANG clang)
find_program(QLCC_NM nm)
find_program(QLCC_ARM_GCC arm-none-eabi-gcc)
find_program(QLCC_ARM_SIZE arm-none-eabi-size)
find_program(QLCC_QEMU_ARM qemu-system-arm)
find_program(QLCC_VALGRIND valgrind)
foreach(tool QLCC_GCC QLCC_CLANG QLCC_NM QLCC_ARM_GCC QLCC_ARM_SIZE QLCC_QEMU_ARM QLCC_VALGRIND)
  if(NOT ${tool})
    set(${tool} "")
  endif()
endforeach()

add_executable(codegen_target_tests target_test.cc)
target_link_libraries(codegen_target_tests PRIVATE qlcc_codegen GTest::gtest_main)
target_compile_definitions(codegen_target_tests PRIVATE
  QLCC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  CODEGEN_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/work"
  CODEGEN_ARM_DIR="${CMAKE_CURRENT_SOURCE_DIR}/arm"
  CODEGEN_DRIVER="${CMAKE_CURRENT_SOURCE_DIR}/driver.c.in"
  TOOL_GCC="${QLCC_GCC}" TOOL_CLANG="${QLCC_CLANG}" TOOL_NM="${QLCC_NM}"
  TOOL_ARM_GCC="${QLCC_ARM_GCC}" TOOL_ARM_SIZE="${QLCC_ARM_SIZE}" TOOL_QEMU_ARM="${QLCC_QEMU_ARM}")
gtest_discover_tests(codegen_target_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)

# The maglev example and its variants as `qlcc compile` emits them: the
# Cortex-M4 size target and host/QEMU bit-identity (example_target_test.cc).
if(TARGET qlcc)
  add_executable(codegen_example_target_tests example_target_test.cc)
  target_link_libraries(codegen_example_target_tests PRIVATE qlcc_codegen GTest::gtest_main)
  add_dependencies(codegen_example_target_tests qlcc)
  target_compile_definitions(codegen_example_target_tests PRIVATE
    QLCC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    QLCC_BINARY="$<TARGET_FILE:qlcc>"
    CODEGEN_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/work"
    CODEGEN_ARM_DIR="${CMAKE_CURRENT_SOURCE_DIR}/arm"
    CODEGEN_DRIVER="${CMAKE_CURRENT_SOURCE_DIR}/driver.c.in"
    TOOL_GCC="${QLCC_GCC}" TOOL_ARM_GCC="${QLCC_ARM_GCC}" TOOL_ARM_SIZE="${QLCC_ARM_SIZE}"
    TOOL_QEMU_ARM="${QLCC_QEMU_ARM}" TOOL_VALGRIND="${QLCC_VALGRIND}")
  # Each case compiles one spec (~3 s; 40-60 s in the sanitizer build, where
  # qlcc runs 10-30x slower) and runs one QEMU replay.
  set(example_target_timeout 60)
  if(QLCC_SANITIZE)
    set(example_target_timeout 600)
  endif()
  gtest_discover_tests(codegen_example_target_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${example_target_timeout})
endif()

# make bench's step bound as a test too: instructions per step of the maglev
# servo/ADRC in q31 and float32 (callgrind) within 2 (w M + s R + F), see
# bench/step_instructions.sh.
if(TARGET qlcc)
  if(QLCC_VALGRIND)
    add_test(NAME codegen.step_instructions_bound
             COMMAND ${PROJECT_SOURCE_DIR}/bench/maglev_steps.sh $<TARGET_FILE:qlcc> ${CMAKE_CURRENT_BINARY_DIR}/work/bench)
    # Four qlcc compiles: ~25 s in Release, minutes in the sanitizer build.
    set(step_bound_timeout 120)
    if(QLCC_SANITIZE)
      set(step_bound_timeout 1200)
    endif()
    set_tests_properties(codegen.step_instructions_bound PROPERTIES TIMEOUT ${step_bound_timeout})
  else()
    add_test(NAME codegen.step_instructions_bound
             COMMAND ${CMAKE_COMMAND} -E echo "valgrind not found: install the Debian package 'valgrind' (make setup)")
    set_tests_properties(codegen.step_instructions_bound PROPERTIES WILL_FAIL TRUE)
  endif()
endif()

# Back-to-back on the maglev example's designs (example_back_to_back_test.cc):
# the pipeline of `qlcc compile` in process, the emitted C built by gcc and
# clang and replayed against the compiler's own loop; one case per spec.
add_executable(codegen_example_back_to_back_tests example_back_to_back_test.cc)
target_link_libraries(codegen_example_back_to_back_tests PRIVATE qlcc::driver GTest::gtest_main)
target_compile_definitions(codegen_example_back_to_back_tests PRIVATE
  QLCC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  CODEGEN_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/work"
  CODEGEN_DRIVER="${CMAKE_CURRENT_SOURCE_DIR}/driver.c.in"
  TOOL_GCC="${QLCC_GCC}" TOOL_CLANG="${QLCC_CLANG}")
# One design (~2 s in Release, about a minute in the sanitizer build) each.
set(example_b2b_timeout 120)
if(QLCC_SANITIZE)
  set(example_b2b_timeout 900)
endif()
gtest_discover_tests(codegen_example_back_to_back_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${example_b2b_timeout})
