cmake_minimum_required(VERSION 3.25)
project(qlcc VERSION 0.1.0 LANGUAGES C CXX)

# The one build of qlcc. Stages of the pipeline are one static library each
# (compiler/<stage>/), linked in pipeline order, so a stage is built and tested
# on its own. Options:
option(QLCC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(QLCC_BENCHMARKS "Build the benchmarks in bench/" OFF)
option(QLCC_FUZZ "Build the libFuzzer target (clang only)" OFF)
option(QLCC_TESTS "Build the tests" ON)
option(QLCC_UNITY_BUILD "Compile the sources of each target in batches (unity build)" ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 99)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

include(cmake/Dependencies.cmake)

# Most of the build's time is spent instantiating the same Eigen kernels (and
# parsing the same headers) in every translation unit: compiled as one batch,
# six of the design stage's sources take 13 s of CPU instead of 33 s. Batches
# of 8 keep both cores of a small machine busy. A source that needs to be
# compiled alone sets SKIP_UNITY_BUILD_INCLUSION.
if(QLCC_UNITY_BUILD)
  set(CMAKE_UNITY_BUILD ON)
  set(CMAKE_UNITY_BUILD_BATCH_SIZE 8)
endif()

if(QLCC_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  # With the sanitizers' instrumentation, GCC's -Wmaybe-uninitialized reports
  # variables that are initialized (in std::regex and std::function among
  # others). The Release build keeps the warning.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
endif()

add_compile_options(-Wall -Wextra)
# GCC 12 reports -Wrestrict on std::string concatenations and assignments of
# literals once they are inlined (the overlap it finds is in a branch that
# cannot run): a false positive that unity builds bring out in several files.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-Wno-restrict>)
endif()

add_subdirectory(compiler)
include(cmake/Package.cmake)

if(QLCC_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(QLCC_BENCHMARKS)
  add_subdirectory(bench)
endif()
