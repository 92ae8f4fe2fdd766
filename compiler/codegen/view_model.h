#pragma once
// The flat view model of the state-space templates: every value the
// templates print, as a string computed here (numbers formatted once,
// exactly), plus booleans and lists for the sections. Templates hold no
// logic; this is the only link between the compiler and the C text, and it
// is written beside the C as codegen-model.json.
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "compiler/codegen/fixed_point_format.h"
#include "compiler/codegen/quantized_loop_check.h"
#include "compiler/codegen/signal_ranges.h"
#include "compiler/controller/discrete_controller.h"
#include "compiler/spec/spec.h"

namespace qlcc::codegen {

struct ViewModelInput {
  const DiscreteController* controller = nullptr;
  std::string prefix;
  Numeric numeric = Numeric::kFloat64;
  std::string spec_name;
  std::string spec_hash;  // FNV-1a 64, hex
  bool forced = false;
  SignalRanges ranges;
  const FixedPointRealization* fixed = nullptr;  // q15, q31
  const QuantizedLoopReport* loop = nullptr;     // may be null
  // Where controller->offsets came from, for the header and README.
  std::string operating_point_source;
  ImplementationSpec::Layout layout = ImplementationSpec::Layout::kTables;
  int computation_delay = 0;  // implementation.computation_delay: when to apply the command
  // plant.units: r and y in output_unit, u in input_unit ("" when not given).
  std::string input_unit, output_unit;
};

nlohmann::json BuildStateSpaceViewModel(const ViewModelInput& in);

// Text from the spec made safe inside a C block comment and a Markdown line:
// printable ASCII only, "*/" broken up, at most 200 characters.
std::string CommentSafe(const std::string& text);

// Bytes of <prefix>_state_t.
int StateBytes(Numeric numeric, int order);

}  // namespace qlcc::codegen
