cmake_minimum_required(VERSION 3.25)
project(qlcc VERSION 0.1.0 LANGUAGES C CXX)

# The one build of qlcc. Stages of the pipeline are one static library each
# (compiler/<stage>/), linked in pipeline order, so a stage is built and tested
# on its own. Options:
option(QLCC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(QLCC_BENCHMARKS "Build the benchmarks in bench/" OFF)
option(QLCC_FUZZ "Build the libFuzzer target (clang only)" OFF)
option(QLCC_TESTS "Build the tests" ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 99)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

include(cmake/Dependencies.cmake)

if(QLCC_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

add_compile_options(-Wall -Wextra)

add_subdirectory(compiler)

if(QLCC_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(QLCC_BENCHMARKS)
  add_subdirectory(bench)
endif()
