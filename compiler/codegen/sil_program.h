#pragma once
// The software-in-the-loop program emitted beside the controller
// (<prefix>_sil.c): the shipped C in closed loop with the plant sampled
// exactly at the verification's sub-step, over the verification's step runs,
// printing the figures the report gives for them and checking them against
// the spec. A user builds and runs it with cmake and ctest alone; the
// figures are computed as verify/step_metrics.h defines them.
#include <vector>

#include <nlohmann/json.hpp>

#include "compiler/codegen/quantized_loop_check.h"
#include "compiler/spec/spec.h"

namespace qlcc::codegen {

// r = y0 + from before sample first_sample, y0 + to from there on; the
// figures are of the response from y0 + from by `step` (to - from, as the
// verification computed it), over the samples from first_sample on.
struct SilRun {
  double from = 0.0;
  double to = 0.0;
  double step = 0.0;
  long first_sample = 0;
  long samples = 0;
};

struct SilScenario {
  // The plant sampled at T / sub_steps (zero-order hold, deviations from the
  // operating point): the fine grid the verification records y on.
  DiscretePlant fine_plant;
  int sub_steps = 1;
  std::vector<SilRun> runs;
  // The runs' limits: the performance specs, and whether a step run must
  // leave the actuator unsaturated.
  PerformanceSpecs specs;
  bool require_unsaturated = true;
  // The conventions of the figures (verify::StepMetricsOptions' defaults).
  double settling_band = 0.02;
  double rise_low = 0.1;
  double rise_high = 0.9;
  double final_window = 0.1;
};

// The view-model entries the SIL template and the CMakeLists/README
// templates read ("has_sil" and the "sil_*" keys), added to `model`.
void AddSilViewModel(const SilScenario& sil, const DiscreteController& controller, nlohmann::json& model);

}  // namespace qlcc::codegen
