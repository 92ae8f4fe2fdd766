#include "compiler/verify/verify_design.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

#include <fmt/format.h>

namespace qlcc::verify {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

SpecCheck Check(const std::string& metric, double value, double limit) {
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

nlohmann::json Number(double x) {
  if (!std::isfinite(x)) return nullptr;
  return x;
}

nlohmann::json EffortJson(const EffortMetrics& e) {
  return {{"max_abs_u", Number(e.max_abs_u)},
          {"min_u", Number(e.min_u)},
          {"max_u", Number(e.max_u)},
          {"saturated_fraction", Number(e.saturated_fraction)},
          {"limit_usage", Number(e.limit_usage)}};
}

}  // namespace

VerifyOptions VerifyOptionsForController(const ControllerSpec& controller) {
  VerifyOptions o;
  o.require_unsaturated = controller.intent != "boost";
  o.effort_margin = o.require_unsaturated ? controller.effort_margin : 0.0;
  return o;
}

std::vector<double> StepsToVerify(const Reference& reference) {
  return {reference.step_max, reference.step_min.value_or(-reference.step_max)};
}

Verification VerifyDesign(PlantSimulator& plant, const lti::StateSpace& plant_model,
                          const design::DiscreteController& controller,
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
      run.checks.push_back(Check("overshoot_pct", run.response.overshoot_pct, *specs.overshoot_pct));
    if (specs.settling_time_s)
      run.checks.push_back(
          Check("settling_time_s", run.response.settling_time_s, *specs.settling_time_s));
    if (specs.rise_time_s)
      run.checks.push_back(Check("rise_time_s", run.response.rise_time_s, *specs.rise_time_s));
    if (specs.steady_state_error)
      run.checks.push_back(Check("steady_state_error", run.response.steady_state_error,
                                 *specs.steady_state_error));
    if (options.require_unsaturated) {
      run.checks.push_back(Check("saturated_fraction", run.effort.saturated_fraction, 0.0));
      run.checks.push_back(
          Check("limit_usage", run.effort.limit_usage, 1.0 - options.effort_margin));
    }
    run.meets_specs = true;
    for (const SpecCheck& c : run.checks) {
      if (c.pass) continue;
      run.meets_specs = false;
      ver.failures.push_back(
          fmt::format("step {:g}: {} = {:.6g} exceeds {:.6g}", step, c.metric, c.value, c.limit));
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
                          const design::DiscreteController& controller,
                          const std::vector<double>& steps, const PerformanceSpecs& specs,
                          const VerifyOptions& options) {
  LinearPlantSimulator sim(plant);
  return VerifyDesign(sim, plant, controller, steps, specs, options);
}

nlohmann::json ToJson(const Verification& v) {
  double os = 0.0, ts = 0.0, tr = 0.0, ess = 0.0, umax = 0.0, sat = 0.0;
  nlohmann::json runs = nlohmann::json::array();
  for (const StepRun& r : v.runs) {
    os = std::max(os, r.response.overshoot_pct);
    ts = std::max(ts, r.response.settling_time_s);
    tr = std::max(tr, r.response.rise_time_s);
    ess = std::max(ess, r.response.steady_state_error);
    umax = std::max(umax, r.effort.max_abs_u);
    sat = std::max(sat, r.effort.saturated_fraction);
    nlohmann::json checks = nlohmann::json::array();
    for (const SpecCheck& c : r.checks) {
      checks.push_back({{"metric", c.metric},
                        {"value", Number(c.value)},
                        {"limit", Number(c.limit)},
                        {"pass", c.pass},
                        {"margin", Number(c.margin)}});
    }
    nlohmann::json run = {{"step", r.step},
                          {"overshoot_pct", Number(r.response.overshoot_pct)},
                          {"settling_time_s", Number(r.response.settling_time_s)},
                          {"settled", r.response.settled},
                          {"rise_time_s", Number(r.response.rise_time_s)},
                          {"steady_state_error", Number(r.response.steady_state_error)},
                          {"final_value", Number(r.response.final_value)},
                          {"peak_time_s", Number(r.response.peak_time_s)},
                          {"checks", checks},
                          {"meets_specs", r.meets_specs}};
    run.update(EffortJson(r.effort));
    runs.push_back(std::move(run));
  }
  const SampledLoopAnalysis& s = v.sampled_loop;
  nlohmann::json poles = nlohmann::json::array();
  for (const auto& p : s.closed_loop_poles) poles.push_back({p.real(), p.imag()});
  nlohmann::json j = {
      {"overshoot_pct", Number(os)},
      {"settling_time_s", Number(ts)},
      {"rise_time_s", Number(tr)},
      {"steady_state_error", Number(ess)},
      {"max_abs_u", Number(umax)},
      {"saturated_fraction", Number(sat)},
      {"meets_specs", v.meets_specs},
      {"require_unsaturated", v.require_unsaturated},
      {"runs", runs},
      {"sampled_loop",
       {{"stable", s.stable},
        {"max_pole_modulus", Number(s.max_pole_modulus)},
        {"closed_loop_poles_z", poles},
        {"phase_margin_deg", Number(s.phase_margin_deg)},
        {"gain_crossover_rad_s", Number(s.gain_crossover_rad_s)},
        {"gain_margin_db", Number(s.gain_margin_db)},
        {"phase_crossover_rad_s", Number(s.phase_crossover_rad_s)},
        {"lower_gain_margin_db", Number(s.lower_gain_margin_db)},
        {"modulus_margin", Number(s.modulus_margin)},
        {"nyquist_rad_s", Number(s.nyquist_rad_s)},
        {"loop_break", "plant input (L = -K P, ZOH plant, controller sees its own v = u)"}}},
      {"simulation",
       {{"sample_time_s", v.sample_time},
        {"duration_s", v.duration_s},
        {"sub_steps", v.sub_steps},
        {"plant_integration", "exact zero-order hold between samples"}}},
      {"failures", v.failures}};
  if (v.disturbance) {
    const DisturbanceRun& d = *v.disturbance;
    nlohmann::json dj = {{"kind", d.disturbance.kind == LoadDisturbance::Kind::kStep ? "step" : "random"},
                         {"peak_deviation", Number(d.peak_deviation)},
                         {"peak_time_s", Number(d.peak_time_s)},
                         {"rms_deviation", Number(d.rms_deviation)},
                         {"final_deviation", Number(d.final_deviation)}};
    if (d.disturbance.kind == LoadDisturbance::Kind::kStep) {
      dj["step"] = d.disturbance.step;
    } else {
      dj["sigma"] = d.disturbance.random.sigma;
      dj["mean"] = d.disturbance.random.mean;
      dj["bandwidth"] = d.disturbance.random.bandwidth;
      dj["seed"] = d.disturbance.seed;
    }
    dj.update(EffortJson(d.effort));
    j["disturbance"] = std::move(dj);
  }
  return j;
}

}  // namespace qlcc::verify
