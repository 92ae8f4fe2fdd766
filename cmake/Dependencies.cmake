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
find_library(SLICOT_LIBRARY slicot)
qlcc_require(SLICOT_LIBRARY libslicot-dev "SLICOT")
find_package(LAPACK QUIET)
qlcc_require(LAPACK_FOUND liblapack-dev "LAPACK")
add_library(qlcc_slicot INTERFACE)
target_link_libraries(qlcc_slicot INTERFACE ${SLICOT_LIBRARY} ${LAPACK_LIBRARIES})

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
