#include "compiler/lti/numerical_libraries.h"

#include <link.h>

#include <cstring>
#include <fmt/format.h>

extern "C" void ilaver_(int* major, int* minor, int* patch);

namespace qlcc::lti {
namespace {

// Versions of the packages qlcc was built against (compiler/CMakeLists.txt).
#ifndef QLCC_BLAS_VERSION
#define QLCC_BLAS_VERSION ""
#endif
#ifndef QLCC_SLICOT_VERSION
#define QLCC_SLICOT_VERSION ""
#endif
#ifndef QLCC_MUMPS_VERSION
#define QLCC_MUMPS_VERSION ""
#endif
#ifndef QLCC_IPOPT_VERSION
#define QLCC_IPOPT_VERSION ""
#endif

struct Match {
  const char* stem;  // the soname's start: "liblapack.so"
  std::string path;
};

int CollectLoaded(dl_phdr_info* info, size_t, void* data) {
  auto* matches = static_cast<std::vector<Match>*>(data);
  const char* name = info->dlpi_name;
  if (name == nullptr || *name == '\0') return 0;
  const char* base = std::strrchr(name, '/');
  base = base ? base + 1 : name;
  for (Match& m : *matches)
    if (m.path.empty() && std::strncmp(base, m.stem, std::strlen(m.stem)) == 0) m.path = name;
  return 0;
}

}  // namespace

std::vector<NumericalLibrary> NumericalLibraries() {
  std::vector<Match> matches = {{"liblapack.so", ""}, {"libblas.so", ""},        {"libslicot.so", ""},
                                {"libdmumps", ""},    {"libipopt.so", ""},       {"libopenblas", ""}};
  dl_iterate_phdr(&CollectLoaded, &matches);
  int major = 0, minor = 0, patch = 0;
  ilaver_(&major, &minor, &patch);
  std::vector<NumericalLibrary> libraries = {
      {"LAPACK", fmt::format("{}.{}.{}", major, minor, patch), matches[0].path},
      {"BLAS", QLCC_BLAS_VERSION, matches[1].path},
      {"SLICOT", QLCC_SLICOT_VERSION, matches[2].path},
      {"MUMPS", QLCC_MUMPS_VERSION, matches[3].path},
      {"Ipopt", QLCC_IPOPT_VERSION, matches[4].path}};
  if (!matches[5].path.empty()) libraries.push_back({"OpenBLAS", "", matches[5].path});
  return libraries;
}

std::string NumericalLibrarySummary() {
  std::string s;
  for (const NumericalLibrary& l : NumericalLibraries())
    s += (s.empty() ? "" : ", ") + l.name + (l.version.empty() ? "" : " " + l.version);
  return s;
}

}  // namespace qlcc::lti
