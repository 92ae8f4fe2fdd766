# Every dependency is a Debian package; a missing one stops the configure step
# with the package to install (`make setup` installs them all).
find_package(PkgConfig QUIET)

macro(qlcc_require found package what)
  if(NOT ${found})
    message(FATAL_ERROR "qlcc: ${what} not found: install the Debian package '${package}' (or run `make setup`)")
  endif()
endmacro()

find_package(Eigen3 3.3 QUIET NO_MODULE)
qlcc_require(Eigen3_FOUND libeigen3-dev "Eigen 3")

find_package(fmt QUIET)
qlcc_require(fmt_FOUND libfmt-dev "fmt")

find_package(nlohmann_json 3 QUIET)
qlcc_require(nlohmann_json_FOUND nlohmann-json3-dev "nlohmann-json")

qlcc_require(PKG_CONFIG_FOUND pkg-config "pkg-config")
pkg_check_modules(IPOPT QUIET IMPORTED_TARGET ipopt)
qlcc_require(IPOPT_FOUND coinor-libipopt-dev "Ipopt")

find_path(MUSTACHE_INCLUDE_DIR kainjow/mustache.hpp)
qlcc_require(MUSTACHE_INCLUDE_DIR libkainjow-mustache-dev "kainjow mustache")
add_library(qlcc_mustache INTERFACE)
target_include_directories(qlcc_mustache INTERFACE ${MUSTACHE_INCLUDE_DIR})

# SLICOT (Fortran) for Lyapunov, Riccati and pole placement, with LAPACK/BLAS.
#
# One BLAS/LAPACK for every numerical call of the process, whatever the
# system's alternatives select (OpenBLAS, which numpy, scipy and Octave bring,
# gives other last digits and spins threads on tiny matrices): Debian's
# reference libraries, linked by the path of their own packages' folders
# (blas/, lapack/) and found there first through DT_RPATH (not RUNPATH, which
# would apply to qlcc's own dependencies only and yield to LD_LIBRARY_PATH).
# The loader takes each soname once, so Ipopt, MUMPS and SLICOT, which ask for
# liblapack.so.3 and libblas.so.3 by name, get the same files.
find_library(SLICOT_LIBRARY slicot)
qlcc_require(SLICOT_LIBRARY libslicot-dev "SLICOT")
set(QLCC_REFERENCE_BLAS_DIR /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/blas)
set(QLCC_REFERENCE_LAPACK_DIR /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/lapack)
find_library(QLCC_REFERENCE_LAPACK lapack PATHS ${QLCC_REFERENCE_LAPACK_DIR} NO_DEFAULT_PATH)
qlcc_require(QLCC_REFERENCE_LAPACK liblapack-dev "the reference LAPACK (${QLCC_REFERENCE_LAPACK_DIR})")
find_library(QLCC_REFERENCE_BLAS blas PATHS ${QLCC_REFERENCE_BLAS_DIR} NO_DEFAULT_PATH)
qlcc_require(QLCC_REFERENCE_BLAS libblas-dev "the reference BLAS (${QLCC_REFERENCE_BLAS_DIR})")
add_library(qlcc_slicot INTERFACE)
target_link_libraries(qlcc_slicot INTERFACE ${SLICOT_LIBRARY}
  -Wl,--push-state,--no-as-needed ${QLCC_REFERENCE_LAPACK} ${QLCC_REFERENCE_BLAS} -Wl,--pop-state)
target_link_options(qlcc_slicot INTERFACE "LINKER:--disable-new-dtags"
  "LINKER:-rpath,${QLCC_REFERENCE_LAPACK_DIR}:${QLCC_REFERENCE_BLAS_DIR}")

# The Debian package version of a library file, for `qlcc --version` and the
# report's generator block ("" when dpkg does not know the file).
function(qlcc_package_version file out)
  set(version "")
  if(EXISTS "${file}")
    file(REAL_PATH "${file}" real)
    execute_process(COMMAND dpkg-query -S "${real}" OUTPUT_VARIABLE owner ERROR_QUIET OUTPUT_STRIP_TRAILING_WHITESPACE)
    string(REGEX REPLACE ":.*" "" package "${owner}")
    if(package)
      execute_process(COMMAND dpkg-query -W "-f=\${Version}" "${package}" OUTPUT_VARIABLE version ERROR_QUIET
                      OUTPUT_STRIP_TRAILING_WHITESPACE)
    endif()
  endif()
  set(${out} "${version}" PARENT_SCOPE)
endfunction()

pkg_check_modules(GINAC QUIET IMPORTED_TARGET ginac)
qlcc_require(GINAC_FOUND libginac-dev "GiNaC")

# The report calls PLplot's C API (plsabort, plmkstrm), which plplot-c++.pc
# lists only as a private dependency: ask for both modules. The svg output
# driver ships in libplplot17 (a dependency of libplplot-dev), loaded at run time.
pkg_check_modules(PLPLOT QUIET IMPORTED_TARGET plplot-c++ plplot)
if(NOT PLPLOT_FOUND)
  pkg_check_modules(PLPLOT QUIET IMPORTED_TARGET plplotcxx plplot)
endif()
qlcc_require(PLPLOT_FOUND libplplot-dev "PLplot")

if(QLCC_TESTS)
  find_package(GTest QUIET)
  qlcc_require(GTest_FOUND libgtest-dev "GoogleTest")
endif()
if(QLCC_BENCHMARKS)
  find_package(benchmark QUIET)
  qlcc_require(benchmark_FOUND libbenchmark-dev "Google Benchmark")
endif()
