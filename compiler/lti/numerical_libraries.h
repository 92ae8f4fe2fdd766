#pragma once
// The numerical libraries this process runs on, for `qlcc --version` and the
// report's generator block: LAPACK with the version it reports itself
// (ILAVER), and the files of BLAS, LAPACK, SLICOT, MUMPS and Ipopt as the
// loader mapped them (dl_iterate_phdr), with the Debian package versions qlcc
// was built against. The build pins the reference BLAS/LAPACK by path
// (cmake/Dependencies.cmake); this says what was actually loaded, so that an
// OpenBLAS that slipped in (LD_PRELOAD) shows.
#include <string>
#include <vector>

namespace qlcc::lti {

struct NumericalLibrary {
  std::string name;     // "LAPACK", "BLAS", "SLICOT", "MUMPS", "Ipopt", or "OpenBLAS" when it is loaded
  std::string version;  // "3.11.0"; "" when unknown
  std::string path;     // the file the loader mapped; "" when linked statically or not found
};

// In that order; a library that is not loaded is listed with an empty path.
std::vector<NumericalLibrary> NumericalLibraries();

// "LAPACK 3.11.0, BLAS 3.11.0, ..." (names and versions only).
std::string NumericalLibrarySummary();

}  // namespace qlcc::lti
