#pragma once
// Verification of a design by simulation of the real saturated, sampled loop,
// for each step size: the discrete controller against the plant (exact ZOH
// for a linear plant, behind PlantSimulator), the metrics of
// verify/step_metrics.h checked against the specs, plus the discrete-time
// re-check of verify/sampled_loop_analysis.h.
//
// Verdict meets_specs = every run meets every given spec
//                       AND, when require_unsaturated, every run keeps u inside the limits
//                           (saturated fraction 0 and limit usage <= 1 - effort_margin)
//                       AND the sampled linear loop is stable (max |pole| < 1).
// A declared load disturbance is simulated in its own run (loop at rest,
// r = y0) and reported (peak deviation); no spec of the language bounds it,
// so it does not enter the verdict.
#include <optional>
#include <string>
#include <vector>

#include "compiler/controller/discrete_controller.h"
#include "compiler/lti/state_space.h"
#include "compiler/spec/spec.h"
#include "compiler/verify/loop_simulation.h"
#include "compiler/verify/plant_simulator.h"
#include "compiler/verify/sampled_loop_analysis.h"
#include "compiler/verify/step_metrics.h"

namespace qlcc::verify {

struct VerifyOptions {
  // The "inactive" intent: the verdict requires that u never leaves the
  // limits. False for the "boost" intent (saturation accepted).
  bool require_unsaturated = true;
  // With require_unsaturated: the peak use of the limits must stay below
  // 1 - effort_margin (ControllerSpec::effort_margin).
  double effort_margin = 0.0;
  // Length of each run; 0 = automatic: max(20 tau, 3 x the settling-time
  // spec, 200 T), tau = -T / ln(max |closed-loop pole|), at most max_samples.
  double duration_s = 0.0;
  long max_samples = 200000;
  LoopSimulationOptions simulation;  // sub_steps: the fine grid of the metrics
  StepMetricsOptions metrics;
  SampledLoopOptions sampled_loop;
  std::optional<LoadDisturbance> disturbance;
  bool keep_trajectories = true;  // for the report's plots
};

// Options for a controller spec: "inactive" requires unsaturated runs with
// its effort_margin; "boost" accepts saturation.
VerifyOptions VerifyOptionsForController(const ControllerSpec& controller);

// The steps a reference asks to verify: {step_max, step_min (default -step_max)}.
std::vector<double> StepsToVerify(const Reference& reference);

// What a check measures, each a figure of a simulated step run.
enum class Metric { kOvershoot, kSettlingTime, kRiseTime, kSteadyStateError, kSaturatedFraction, kLimitUsage };
// Its name in report.json and in messages: "overshoot_pct", "settling_time_s",
// "rise_time_s", "steady_state_error", "saturated_fraction", "limit_usage".
const char* MetricKey(Metric metric);

struct SpecCheck {
  Metric metric = Metric::kOvershoot;
  double value = 0.0;
  double limit = 0.0;
  bool pass = false;
  double margin = 0.0;  // limit - value (> 0 passes; -inf / +inf with an infinite value)
};

struct StepRun {
  double step = 0.0;
  StepResponseMetrics response;  // on the fine grid of the plant output
  EffortMetrics effort;          // on the samples of u
  std::vector<SpecCheck> checks;
  bool meets_specs = false;
  std::optional<LoopTrajectory> trajectory;
};

struct DisturbanceRun {
  LoadDisturbance disturbance;
  double peak_deviation = 0.0;  // max |y - y0| on the fine grid
  double peak_time_s = 0.0;
  double rms_deviation = 0.0;   // over the fine grid
  double final_deviation = 0.0; // mean of y - y0 over the final window
  EffortMetrics effort;
  std::optional<LoopTrajectory> trajectory;
};

struct Verification {
  std::vector<StepRun> runs;
  std::optional<DisturbanceRun> disturbance;
  SampledLoopAnalysis sampled_loop;
  double sample_time = 0.0;
  double duration_s = 0.0;
  int sub_steps = 0;
  bool require_unsaturated = true;
  bool meets_specs = false;
  std::vector<std::string> failures;  // one line per failed check, for the report
};

// `plant_model` is the linear model for the sampled-loop check (for a linear
// plant, the plant itself). Throws NumericalError as the parts it calls do;
// `steps` must be non-empty and non-zero (asserted).
Verification VerifyDesign(PlantSimulator& plant, const lti::StateSpace& plant_model,
                          const DiscreteController& controller,
                          const std::vector<double>& steps, const PerformanceSpecs& specs,
                          const VerifyOptions& options = {});
// A linear plant, simulated exactly (LinearPlantSimulator).
Verification VerifyDesign(const lti::StateSpace& plant,
                          const DiscreteController& controller,
                          const std::vector<double>& steps, const PerformanceSpecs& specs,
                          const VerifyOptions& options = {});

}  // namespace qlcc::verify
