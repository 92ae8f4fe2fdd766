# qlcc_add_controller(<target> SPEC <spec.json> [OUTPUT_DIR <dir>] [FORCE])
#
# A static library <target> built from the C that `qlcc compile` emits for the
# spec. The C is generated at build time into OUTPUT_DIR (default
# ${CMAKE_CURRENT_BINARY_DIR}/<target>) and generated again whenever the spec
# or the qlcc executable changes. The library's PUBLIC include folder is
# OUTPUT_DIR, so `#include "<prefix>.h"` works in whatever links it; the
# target's properties QLCC_OUTPUT_DIR and QLCC_PREFIX name the folder (its
# report.json, README.md) and the prefix.
#
# The spec is read at configure time for the names of the emitted files
# (implementation.prefix) and the flags their arithmetic needs
# (implementation.numeric), and is a configure dependency: editing it
# re-runs CMake, so a changed prefix or numeric type is picked up.
#
# FORCE (or implementation.force in the spec) passes --force: the C is
# emitted even when the design fails verification (its first line says so),
# and the build goes on although qlcc exits 1. Without it, a spec that no
# design meets fails the build with qlcc's diagnostics; the report is then in
# OUTPUT_DIR.failed/report.md.
#
# OUTPUT_DIR belongs to qlcc: it replaces the folder as a whole on every
# compile and refuses one that holds files it did not write, so give each
# controller a folder of its own and put nothing else into it.

set(_qlcc_forced_compile_script "${CMAKE_CURRENT_LIST_DIR}/qlccForcedCompile.cmake")

# A function runs under the policies in effect where it is defined: these,
# whatever cmake_minimum_required() the including project has.
cmake_policy(PUSH)
cmake_policy(VERSION 3.19)
function(qlcc_add_controller target)
  cmake_parse_arguments(PARSE_ARGV 1 arg "FORCE" "SPEC;OUTPUT_DIR" "")
  if(arg_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "qlcc_add_controller(${target}): unknown arguments: ${arg_UNPARSED_ARGUMENTS}")
  endif()
  if(NOT arg_SPEC)
    message(FATAL_ERROR "qlcc_add_controller(${target}): SPEC <spec.json> is required")
  endif()
  get_property(languages GLOBAL PROPERTY ENABLED_LANGUAGES)
  if(NOT "C" IN_LIST languages)
    message(FATAL_ERROR "qlcc_add_controller(${target}): the emitted controller is C99: enable C in project() "
                        "or with enable_language(C)")
  endif()

  get_filename_component(spec "${arg_SPEC}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
  if(NOT EXISTS "${spec}" OR IS_DIRECTORY "${spec}")
    message(FATAL_ERROR "qlcc_add_controller(${target}): the spec ${spec} is not a file")
  endif()
  set(dir "${CMAKE_CURRENT_BINARY_DIR}/${target}")
  if(arg_OUTPUT_DIR)
    get_filename_component(dir "${arg_OUTPUT_DIR}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_BINARY_DIR}")
  endif()

  file(READ "${spec}" text)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${spec}")
  string(JSON type ERROR_VARIABLE error TYPE "${text}")
  if(error)
    message(FATAL_ERROR "qlcc_add_controller(${target}): ${spec} is not JSON: ${error}")
  elseif(NOT type STREQUAL "OBJECT")
    message(FATAL_ERROR "qlcc_add_controller(${target}): ${spec} is not a JSON object")
  endif()
  # The file names depend on the prefix: without it there is nothing to name.
  string(JSON prefix ERROR_VARIABLE error GET "${text}" implementation prefix)
  if(error)
    message(FATAL_ERROR "qlcc_add_controller(${target}): ${spec}: /implementation/prefix is missing: "
                        "the emitted files are named after it")
  endif()
  # The spec language's rule, checked here too because the prefix becomes
  # file names before qlcc has seen the spec; qlcc checks the rest.
  if(NOT prefix MATCHES "^[A-Za-z][A-Za-z0-9_]*$")
    message(FATAL_ERROR "qlcc_add_controller(${target}): ${spec}: /implementation/prefix '${prefix}' is not a "
                        "C identifier")
  endif()
  # numeric is optional in the spec language, float64 by default.
  string(JSON numeric ERROR_VARIABLE error GET "${text}" implementation numeric)
  if(error)
    set(numeric float64)
  endif()
  if(NOT numeric MATCHES "^(float32|float64|q15|q31)$")
    message(FATAL_ERROR "qlcc_add_controller(${target}): ${spec}: /implementation/numeric '${numeric}' is not "
                        "one of float32, float64, q15, q31")
  endif()
  string(JSON spec_force ERROR_VARIABLE error GET "${text}" implementation force)
  if(error)
    set(spec_force OFF)
  endif()

  set(outputs "${dir}/${prefix}.c" "${dir}/${prefix}.h")
  if(numeric MATCHES "^q")
    list(APPEND outputs "${dir}/qlcc_fixed.h")
  endif()
  # A forced compile of a design that fails verification exits 1 although
  # it wrote the C; the script tells that apart from a compile that wrote none.
  if(arg_FORCE OR spec_force)
    set(command "${CMAKE_COMMAND}" "-DQLCC=$<TARGET_FILE:qlcc::qlcc>" "-DSPEC=${spec}" "-DOUTPUT_DIR=${dir}"
                -P "${_qlcc_forced_compile_script}")
    set(script "${_qlcc_forced_compile_script}")
  else()
    set(command "$<TARGET_FILE:qlcc::qlcc>" compile "${spec}" -o "${dir}")
    set(script "")
  endif()
  add_custom_command(
    OUTPUT ${outputs}
    BYPRODUCTS "${dir}/README.md" "${dir}/report.json"
    COMMAND ${command}
    DEPENDS "${spec}" qlcc::qlcc ${script}
    WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}"
    COMMENT "qlcc: compiling ${arg_SPEC} into ${dir}"
    VERBATIM)

  add_library(${target} STATIC "${dir}/${prefix}.c" "${dir}/${prefix}.h")
  target_include_directories(${target} PUBLIC "${dir}")
  # As the CMakeLists.txt that qlcc emits beside the C: the float step is
  # verified without contraction (a * b + c in one rounding), and GCC
  # contracts by default and ignores the C pragma that turns it off.
  if(numeric MATCHES "^float" AND CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(${target} PRIVATE -ffp-contract=off)
  endif()
  set_target_properties(${target} PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  set_target_properties(${target} PROPERTIES QLCC_OUTPUT_DIR "${dir}" QLCC_PREFIX "${prefix}")
endfunction()
cmake_policy(POP)
