#pragma once
// The declarative manifest of code generation: which template makes which
// file, per realization and numeric type. Every architecture is lowered to
// the state-space realization of DiscreteController today; a
// cascaded second-order-section realization for the tf architecture adds
// rows with realization "sos" (and a view model builder), nothing else.
#include <string>
#include <vector>

#include "compiler/spec/spec.h"

namespace qlcc::codegen {

enum class Realization { kStateSpace, kSecondOrderSections };

struct ManifestEntry {
  Realization realization;
  std::vector<Numeric> numerics;
  std::string source;  // file in codegen-templates/ (or runtime/ when copied)
  std::string output;  // "{prefix}" is replaced by the prefix
  bool render = true;  // false: copied verbatim (a runtime header)
};

const std::vector<ManifestEntry>& CodegenManifest();

// The realization the manifest uses for an architecture.
Realization RealizationFor(Architecture architecture);

// The entries for one realization and numeric type, in manifest order.
std::vector<ManifestEntry> ManifestEntriesFor(Realization realization, Numeric numeric);

const char* NumericName(Numeric numeric);  // "float32", "float64", "q15", "q31"
// The layout the emitted step is written in: the spec's for fixed point;
// floating point is always unrolled, whatever the layout says.
ImplementationSpec::Layout EmittedLayout(Numeric numeric, ImplementationSpec::Layout layout);
const char* LayoutName(ImplementationSpec::Layout layout);  // "tables", "unrolled"

}  // namespace qlcc::codegen
