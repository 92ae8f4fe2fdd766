#include "compiler/codegen/manifest.h"

#include <algorithm>

namespace qlcc::codegen {

const std::vector<ManifestEntry>& CodegenManifest() {
  using N = Numeric;
  static const std::vector<ManifestEntry> kManifest = {
      {Realization::kStateSpace, {N::kFloat32, N::kFloat64}, "statespace_float.h.mustache", "{prefix}.h"},
      {Realization::kStateSpace, {N::kFloat32, N::kFloat64}, "statespace_float.c.mustache", "{prefix}.c"},
      {Realization::kStateSpace, {N::kQ15, N::kQ31}, "statespace_fixed.h.mustache", "{prefix}.h"},
      {Realization::kStateSpace, {N::kQ15, N::kQ31}, "statespace_fixed.c.mustache", "{prefix}.c"},
      {Realization::kStateSpace, {N::kQ15, N::kQ31}, "qlcc_fixed.h", "qlcc_fixed.h", false},
      {Realization::kStateSpace, {N::kFloat32, N::kFloat64, N::kQ15, N::kQ31}, "CMakeLists.txt.mustache",
       "CMakeLists.txt"},
      {Realization::kStateSpace, {N::kFloat32, N::kFloat64, N::kQ15, N::kQ31}, "README.md.mustache",
       "README.md"},
  };
  return kManifest;
}

Realization RealizationFor(Architecture) {
  // Every architecture reaches codegen as a DiscreteController (servo, ADRC,
  // and tf/fixed controllers realized in state space by the design stage).
  return Realization::kStateSpace;
}

std::vector<ManifestEntry> ManifestEntriesFor(Realization realization, Numeric numeric) {
  std::vector<ManifestEntry> out;
  for (const auto& e : CodegenManifest()) {
    if (e.realization == realization &&
        std::find(e.numerics.begin(), e.numerics.end(), numeric) != e.numerics.end()) {
      out.push_back(e);
    }
  }
  return out;
}

ImplementationSpec::Layout EmittedLayout(Numeric numeric, ImplementationSpec::Layout layout) {
  return IsFixedPoint(numeric) ? layout : ImplementationSpec::Layout::kUnrolled;
}

const char* LayoutName(ImplementationSpec::Layout layout) {
  return layout == ImplementationSpec::Layout::kUnrolled ? "unrolled" : "tables";
}

const char* NumericName(Numeric numeric) {
  switch (numeric) {
    case Numeric::kFloat32: return "float32";
    case Numeric::kFloat64: return "float64";
    case Numeric::kQ15: return "q15";
    case Numeric::kQ31: return "q31";
  }
  return "?";
}

}  // namespace qlcc::codegen
