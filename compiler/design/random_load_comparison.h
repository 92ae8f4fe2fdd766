#pragma once
// The comparison under the random load (the seed's figures of a step with a
// Gaussian load together): every controller of the baselines table and the
// design in one scenario, the largest step of the reference at t = 0 with
// the spec's random load at the plant input (and its sensor noise, when it
// has one) from t = 0, the same realization (the same seeds) for every
// controller, each in its float64 update on the same saturated, sampled
// loop. Every figure of a row comes from that one run:
//
//   overshoot_pct, rise_time_s      of y as a step response (verify/step_metrics.h)
//                                   over the first half, the step's transient
//   max_abs_u, saturated_fraction   of the commanded u over the whole run
//   deviation_rms                   root mean square of y - r over the second half
//   sigma_u                         standard deviation of u over the second half
//
// No settling time: under a random load y leaves any fixed band now and
// then, so the last exit from it measures the load, not the transient.
// The run lasts as long as a baseline's (baselines.h).
#include <optional>
#include <string>
#include <vector>

#include "compiler/controller/discrete_controller.h"
#include "compiler/spec/problem.h"

namespace qlcc::design {

struct RandomLoadRun {
  bool stable = true;  // false: the loop diverged (no figures)
  std::string note;    // why it diverged
  double overshoot_pct = 0.0, rise_time_s = 0.0;
  double max_abs_u = 0.0, saturated_fraction = 0.0;
  double deviation_rms = 0.0, sigma_u = 0.0;
  // At the samples, for the plot.
  std::vector<double> t, r, y, u;
};

struct RandomLoadScenario {
  double step = 0.0;
  double duration_s = 0.0;
  double window_start_s = 0.0;  // the second half, where deviation_rms and sigma_u are taken
};

// nullopt without a step reference or without a random load.
std::optional<RandomLoadScenario> RandomLoadComparisonScenario(const Problem& problem);

// The run of `controller` in that scenario; nullopt when there is none.
std::optional<RandomLoadRun> MeasureUnderRandomLoad(const Problem& problem, const DiscreteController& controller);

}  // namespace qlcc::design
