#include "compiler/verify/verify_design.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "compiler/lti/non_finite.h"

namespace qlcc::verify {

namespace {

SpecCheck Check(Metric metric, double value, double limit) {
  SpecCheck c;
  c.metric = metric;
  c.value = value;
  c.limit = limit;
  c.pass = value <= limit;  // false for NaN and +inf values
  c.margin = limit - value;
  return c;
}

double AutomaticDuration(const SampledLoopAnalysis& loop, double T, const PerformanceSpecs& specs,
                         long max_samples) {
  double duration = 200.0 * T;
  const double rho = loop.max_pole_modulus;
  if (rho > 0.0 && rho < 1.0) duration = std::max(duration, 20.0 * (-T / std::log(rho)));
  if (specs.settling_time_s) duration = std::max(duration, 3.0 * *specs.settling_time_s);
  return std::min(duration, static_cast<double>(max_samples) * T);
}

}  // namespace

const char* MetricKey(Metric metric) {
  switch (metric) {
    case Metric::kOvershoot: return "overshoot_pct";
    case Metric::kSettlingTime: return "settling_time_s";
    case Metric::kRiseTime: return "rise_time_s";
    case Metric::kSteadyStateError: return "steady_state_error";
    case Metric::kSaturatedFraction: return "saturated_fraction";
    case Metric::kLimitUsage: return "limit_usage";
  }
  return "?";
}

VerifyOptions VerifyOptionsForController(const ControllerSpec& controller) {
  VerifyOptions o;
  o.require_unsaturated = controller.intent != Intent::kBoost;
  o.effort_margin = o.require_unsaturated ? controller.effort_margin : 0.0;
  return o;
}

std::vector<double> StepsToVerify(const Reference& reference) {
  return {reference.step_max, reference.step_min.value_or(-reference.step_max)};
}

Verification VerifyDesign(PlantSimulator& plant, const lti::StateSpace& plant_model,
                          const DiscreteController& controller,
                          const std::vector<double>& steps, const PerformanceSpecs& specs,
                          const VerifyOptions& options) {
  assert(!steps.empty());
  Verification ver;
  ver.sample_time = controller.sample_time;
  ver.sampled_loop = AnalyzeSampledLoop(plant_model, controller, options.sampled_loop);
  ver.duration_s = options.duration_s > 0.0
                       ? options.duration_s
                       : AutomaticDuration(ver.sampled_loop, controller.sample_time, specs,
                                           options.max_samples);
  ver.sub_steps = std::max(1, options.simulation.sub_steps);
  ver.require_unsaturated = options.require_unsaturated;
  if (!ver.sampled_loop.stable) {
    ver.failures.push_back(fmt::format(
        "sampled loop: unstable, max |closed-loop pole| = {:.6g} >= 1", ver.sampled_loop.max_pole_modulus));
  }

  bool all_runs = true;
  for (double step : steps) {
    assert(step != 0.0);
    StepRun run;
    run.step = step;
    LoopScenario scenario;
    scenario.reference_step = step;
    scenario.duration_s = ver.duration_s;
    LoopTrajectory tr = SimulateSampledLoop(plant, controller, scenario, options.simulation);
    run.response = ComputeStepResponseMetrics(tr.t_fine, tr.y_fine, tr.y0, step, options.metrics);
    run.effort = ComputeEffortMetrics(tr.u, controller.limits);
    if (specs.overshoot_pct)
      run.checks.push_back(Check(Metric::kOvershoot, run.response.overshoot_pct, *specs.overshoot_pct));
    if (specs.settling_time_s)
      run.checks.push_back(
          Check(Metric::kSettlingTime, run.response.settling_time_s, *specs.settling_time_s));
    if (specs.rise_time_s)
      run.checks.push_back(Check(Metric::kRiseTime, run.response.rise_time_s, *specs.rise_time_s));
    if (specs.steady_state_error)
      run.checks.push_back(Check(Metric::kSteadyStateError, run.response.steady_state_error,
                                 *specs.steady_state_error));
    if (options.require_unsaturated) {
      run.checks.push_back(Check(Metric::kSaturatedFraction, run.effort.saturated_fraction, 0.0));
      run.checks.push_back(
          Check(Metric::kLimitUsage, run.effort.limit_usage, 1.0 - options.effort_margin));
    }
    run.meets_specs = true;
    for (const SpecCheck& c : run.checks) {
      if (c.pass) continue;
      run.meets_specs = false;
      ver.failures.push_back(
          fmt::format("step {:g}: {} = {:.6g} exceeds {:.6g}", step, MetricKey(c.metric), c.value, c.limit));
    }
    all_runs = all_runs && run.meets_specs;
    if (options.keep_trajectories) run.trajectory = std::move(tr);
    ver.runs.push_back(std::move(run));
  }

  if (options.disturbance && options.disturbance->kind != LoadDisturbance::Kind::kNone) {
    DisturbanceRun dr;
    dr.disturbance = *options.disturbance;
    LoopScenario scenario;
    scenario.reference_step = 0.0;
    scenario.duration_s = ver.duration_s;
    scenario.disturbance = *options.disturbance;
    LoopTrajectory tr = SimulateSampledLoop(plant, controller, scenario, options.simulation);
    double sum_sq = 0.0, final_sum = 0.0;
    int final_count = 0;
    const double t_window =
        tr.t_fine.back() - options.metrics.final_window * (tr.t_fine.back() - tr.t_fine.front());
    for (std::size_t j = 0; j < tr.y_fine.size(); ++j) {
      const double dev = tr.y_fine[j] - tr.y0;
      if (std::abs(dev) > dr.peak_deviation) {
        dr.peak_deviation = std::abs(dev);
        dr.peak_time_s = tr.t_fine[j];
      }
      sum_sq += dev * dev;
      if (tr.t_fine[j] >= t_window) {
        final_sum += dev;
        ++final_count;
      }
    }
    dr.rms_deviation = std::sqrt(sum_sq / tr.y_fine.size());
    dr.final_deviation = final_sum / std::max(final_count, 1);
    dr.effort = ComputeEffortMetrics(tr.u, controller.limits);
    if (options.keep_trajectories) dr.trajectory = std::move(tr);
    ver.disturbance = std::move(dr);
  }

  ver.meets_specs = all_runs && ver.sampled_loop.stable;
  return ver;
}

Verification VerifyDesign(const lti::StateSpace& plant,
                          const DiscreteController& controller,
                          const std::vector<double>& steps, const PerformanceSpecs& specs,
                          const VerifyOptions& options) {
  LinearPlantSimulator sim(plant);
  return VerifyDesign(sim, plant, controller, steps, specs, options);
}

}  // namespace qlcc::verify
