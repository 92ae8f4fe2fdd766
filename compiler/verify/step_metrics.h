#pragma once
// Figures of merit of a step response and of the actuator effort, from
// sampled signals (the conventions the report states next to each number).
//
// The response is normalized by the step: yn(t) = (y(t) - y0) / step, so the
// target is 1 for a step of either sign. The final value yn_f is the mean of
// yn over the last `final_window` fraction of the run. Then
//   overshoot_pct      = 100 max(0, max yn - yn_f) / |yn_f|        (relative to the final value)
//   settling_time_s    = the last time |yn - yn_f| leaves the band settling_band |yn_f| (2 %),
//                        interpolated linearly between samples; +inf when the
//                        last sample is still outside the band (not settled)
//   rise_time_s        = t(yn first reaches rise_high yn_f) - t(yn first reaches rise_low yn_f)
//                        (10-90 %), each crossing interpolated linearly; +inf if never reached
//   steady_state_error = |1 - yn_f|                                   (a fraction of the step)
// These are MATLAB stepinfo's conventions; overshoot and settling refer to
// the final value, so a steady-state error is judged by its own spec.
#include <vector>

#include "compiler/spec/spec.h"

namespace qlcc::verify {

struct StepMetricsOptions {
  double settling_band = 0.02;  // 2 % settling
  double rise_low = 0.1;        // 10-90 % rise time
  double rise_high = 0.9;
  double final_window = 0.1;    // fraction of the run (at its end) averaged for the final value
};

struct StepResponseMetrics {
  double final_value = 0.0;  // yn_f (1 = on target)
  double peak_value = 0.0;   // max yn
  double peak_time_s = 0.0;
  double overshoot_pct = 0.0;
  double settling_time_s = 0.0;
  bool settled = false;
  double rise_time_s = 0.0;
  double steady_state_error = 0.0;
};

// t strictly increasing, t.size() == y.size() >= 2, step != 0 (asserted).
StepResponseMetrics ComputeStepResponseMetrics(const std::vector<double>& t,
                                               const std::vector<double>& y, double y0,
                                               double step, const StepMetricsOptions& options = {});

struct EffortMetrics {
  double max_abs_u = 0.0;
  double min_u = 0.0;
  double max_u = 0.0;
  // Fraction of the samples with u outside [limits.min, limits.max].
  double saturated_fraction = 0.0;
  // Largest use of either limit: max(max_u / limits.max, min_u / limits.min)
  // (1 = touches a limit; needs limits.min < 0 < limits.max).
  double limit_usage = 0.0;
};
EffortMetrics ComputeEffortMetrics(const std::vector<double>& u, const Saturation& limits);

}  // namespace qlcc::verify
