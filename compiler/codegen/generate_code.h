#pragma once
// Code generation: a verified DiscreteController and the spec's
// implementation block in, standalone C99 files out (in memory; only the
// command line writes them):
//
//   <prefix>.h, <prefix>.c   the controller (init/step/reset on a
//                            caller-owned <prefix>_state_t)
//   qlcc_fixed.h             (q15, q31) the fixed-point runtime
//   CMakeLists.txt           static library target <prefix>
//   README.md                API and the scaling of every input and output
//   <prefix>_sil.c           (with a SIL scenario) software in the loop:
//                            the C against the plant, the runs' figures
//   codegen-model.json       the view model the templates were rendered from
//
// Fixed point is designed from bounds (fixed_point_format.h) and
// re-verified in closed loop against the float64 controller
// (quantized_loop_check.h); a loop that fails is not emitted. Output is
// byte-identical on every run: no time stamps, numbers printed round-trip.
#include <map>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "compiler/codegen/fixed_point_format.h"
#include "compiler/codegen/quantized_loop_check.h"
#include "compiler/codegen/signal_ranges.h"
#include "compiler/codegen/sil_program.h"
#include "compiler/codegen/step_cost.h"
#include "compiler/codegen/target_size.h"
#include "compiler/controller/discrete_controller.h"
#include "compiler/spec/diagnostic.h"
#include "compiler/spec/spec.h"

namespace qlcc::codegen {

struct CodegenInput {
  DiscreteController controller;
  // The spec: implementation (prefix, numeric, ranges), reference, specs.
  Spec spec;
  // The canonical spec text (e.g. the parsed JSON dumped with sorted keys);
  // its FNV-1a 64 hash goes into the banner of every file.
  std::string spec_text;
  // For the re-verification of the quantized loop (required for q15/q31):
  // the plant discretized at the sample time, or a runner of the
  // verification stage's simulator (takes precedence over the plant's).
  std::optional<DiscretePlant> plant;
  ClosedLoopRunner runner;
  // The verification's runs and plant for the software-in-the-loop program;
  // none: no such program is emitted.
  std::optional<SilScenario> sil;
  // The design, or its shipped arithmetic, failed verification and the user
  // forced emission: the first line of every C file says so.
  bool forced = false;
};

struct CodegenOptions {
  FixedPointOptions fixed_point;
  QuantizedLoopOptions loop;
  // Samples per verification run of the default scenarios.
  int loop_steps = 2000;
  // Read templates from this folder instead of the embedded copies.
  std::string template_dir;
  // Quantization error of r and y allowed, as a fraction of the spec's
  // steady-state error tolerance (default 1 % of the step) times the step.
  double resolution_fraction = 0.25;
};

struct CodegenResult {
  std::map<std::string, std::string> files;  // empty when diagnostics has errors
  Diagnostics diagnostics;
  nlohmann::json view_model;
  // For the report: what was checked and measured.
  std::optional<FixedPointRealization> fixed_point;
  std::optional<QuantizedLoopReport> loop;
  int state_bytes = 0;
  // Multiply-accumulates, stored rows and the instruction bound of one step.
  StepCost step_cost;
  // Cortex-M4 sizes: set by the command line (MeasureCortexM4Size), which
  // compiles the emitted C; GenerateCode itself runs no tool.
  std::optional<TargetSize> target_size;
};

// RealizeCode then EmitCode.
CodegenResult GenerateCode(const CodegenInput& input, const CodegenOptions& options = {});
// The checks and the realization in the numeric type (fixed-point formats,
// the quantized loop's figures), no files: what verification of the shipped
// arithmetic needs (shipped_controller.h) before anything is emitted.
CodegenResult RealizeCode(const CodegenInput& input, const CodegenOptions& options = {});
// The files of a realization without errors (nothing when it has errors).
void EmitCode(const CodegenInput& input, CodegenResult& result, const CodegenOptions& options = {});

// "" when `name` can be the prefix of the emitted symbols, else why not:
// qlcc::CheckCPrefix (spec/c_identifier.h), at most 20 characters (so that
// <prefix>_init_per_y stays within C99's 31 significant characters), and
// not qlcc_ (the runtime's functions).
std::string CheckPrefix(const std::string& name);

}  // namespace qlcc::codegen
