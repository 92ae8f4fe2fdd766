#include "compiler/verify/verify_design.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "compiler/lti/non_finite.h"
#include "compiler/lti/numerical_error.h"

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
  // A load step run lasts its start plus this: long enough to see the
  // recovery the spec allows.
  if (specs.disturbance.recovery_time_s) duration = std::max(duration, 3.0 * *specs.disturbance.recovery_time_s);
  return std::min(duration, static_cast<double>(max_samples) * T);
}

// The statistics of a random run from the samples after `settle`, in
// batches of equal length (the last samples that do not fill one are left out).
void MeasureRandomRun(const LoopTrajectory& tr, long settle, const Saturation& limits, RandomRun* run) {
  constexpr int kBatches = 20;
  const long n = static_cast<long>(tr.u.size()) - settle;
  const long per = n / kBatches;
  assert(per > 1);
  const double y_level = tr.y0 + run->level;
  std::vector<double> batch_sigma_u, batch_mu_u, batch_sigma_y;
  double sum_u = 0.0, sum_uu = 0.0, sum_yy = 0.0;
  long outside = 0;
  for (int b = 0; b < kBatches; ++b) {
    double bu = 0.0, buu = 0.0, byy = 0.0;
    for (long k = settle + b * per; k < settle + (b + 1) * per; ++k) {
      const double u = tr.u[k], dy = tr.y[k] - y_level;
      bu += u;
      buu += u * u;
      byy += dy * dy;
      if (u < limits.min || u > limits.max) ++outside;
    }
    const double mean = bu / per;
    batch_mu_u.push_back(mean);
    batch_sigma_u.push_back(std::sqrt(std::max(0.0, buu / per - mean * mean)));
    batch_sigma_y.push_back(std::sqrt(byy / per));
    sum_u += bu;
    sum_uu += buu;
    sum_yy += byy;
  }
  const double total = static_cast<double>(per) * kBatches;
  const double mu = sum_u / total;
  run->samples = static_cast<long>(total);
  run->mu_u = qlc::BatchMeansEstimate(batch_mu_u, mu);
  run->sigma_u = qlc::BatchMeansEstimate(batch_sigma_u, std::sqrt(std::max(0.0, sum_uu / total - mu * mu)));
  run->sigma_y = qlc::BatchMeansEstimate(batch_sigma_y, std::sqrt(sum_yy / total));
  run->saturated_fraction = outside / total;
  run->N_effective = 1.0 - run->saturated_fraction;
  constexpr int kBins = 60;
  const auto first = tr.u.begin() + settle, last = first + static_cast<long>(total);
  const auto [lo, hi] = std::minmax_element(first, last);
  if (*hi > *lo) {
    const double width = (*hi - *lo) / kBins;
    run->u_histogram_edges.resize(kBins + 1);
    for (int b = 0; b <= kBins; ++b) run->u_histogram_edges[b] = *lo + b * width;
    run->u_histogram_counts.assign(kBins, 0);
    for (auto it = first; it != last; ++it)
      ++run->u_histogram_counts[std::min(kBins - 1, static_cast<int>((*it - *lo) / width))];
  }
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
    case Metric::kPeakDeviation:
      return "peak_deviation";
    case Metric::kRecoveryTime:
      return "recovery_time_s";
    case Metric::kSigmaU:
      return "sigma_u";
    case Metric::kSigmaY:
      return "sigma_y";
  }
  return "?";
}

VerifyOptions VerifyOptionsForController(const ControllerSpec& controller) {
  VerifyOptions o;
  o.require_unsaturated = controller.intent != Intent::kBoost;
  o.effort_margin = o.require_unsaturated ? controller.effort_margin : 0.0;
  return o;
}

double PeakLimitUsage(const Verification& v) {
  double usage = 0.0;
  for (const StepRun& r : v.runs)
    if (r.kind == StepRun::Kind::kStep) usage = std::max(usage, r.effort.limit_usage);
  for (const LoadStepRun& r : v.load_steps) usage = std::max(usage, r.effort.limit_usage);
  return usage;
}

std::vector<double> LoadStepLevels(const Reference& reference) {
  if (reference.kind != Reference::Kind::kStep) return {0.0};
  return {0.0, reference.step_max, reference.step_min.value_or(-reference.step_max)};
}

double RecoveryBand(const Reference& reference, const StepMetricsOptions& metrics) {
  return reference.kind == Reference::Kind::kStep ? metrics.settling_band * reference.step_max : 0.0;
}

VerifyOptions VerifyOptionsForSpec(const Spec& spec) {
  VerifyOptions o = VerifyOptionsForController(spec.controller);
  const int delay = spec.implementation ? spec.implementation->computation_delay : 0;
  o.simulation.computation_delay = delay;
  o.sampled_loop.computation_delay = delay;
  o.recovery_band = RecoveryBand(spec.reference, o.metrics);
  for (const LoadStep& load : spec.load_steps)
    for (double level : LoadStepLevels(spec.reference)) o.load_steps.push_back({level, load.size, load.time_s});
  o.random_inputs = SpecRandomInputs(spec);
  if (o.random_inputs.any()) o.random_levels = LoadStepLevels(spec.reference);
  return o;
}

void AddOperatingLevels(const Spec& spec, bool corners_only, VerifyOptions* options) {
  options->operating_levels.clear();
  options->level_steps.clear();
  if (spec.reference.kind != Reference::Kind::kStep) return;
  // A point at the nominal level is the nominal runs themselves.
  for (const PlantSpec::OperatingLevel& l : spec.plant.operating_levels)
    if (l.level != 0.0 && (!corners_only || l.kind == "corner")) options->operating_levels.push_back(l.level);
  if (!options->operating_levels.empty()) options->level_steps = StepsToVerify(spec.reference);
}

RandomInputs SpecRandomInputs(const Spec& spec) { return RandomInputs{spec.noise, spec.disturbance}; }

long RandomRunSamples(double max_pole_modulus, double sample_time, const RandomInputs& inputs) {
  constexpr double kTimeConstants = 2000.0;
  constexpr long kMin = 20000, kMax = 100000;
  double tau = sample_time;
  if (max_pole_modulus > 0.0 && max_pole_modulus < 1.0) tau = std::max(tau, -sample_time / std::log(max_pole_modulus));
  // The Butterworth filter's slowest mode decays as exp(-Omega t / 2).
  if (inputs.noise && inputs.noise->bandwidth) tau = std::max(tau, 2.0 / *inputs.noise->bandwidth);
  if (inputs.load) tau = std::max(tau, 2.0 / inputs.load->bandwidth);
  const double samples = kTimeConstants * tau / sample_time;
  return samples >= static_cast<double>(kMax) ? kMax : std::max(kMin, static_cast<long>(std::ceil(samples)));
}

std::vector<double> StepsToVerify(const Reference& reference) {
  return {reference.step_max, reference.step_min.value_or(-reference.step_max)};
}

double SmallestStep(const Reference& reference) { return reference.step_smallest.value_or(reference.step_max / 100.0); }

std::vector<double> StepLadder(const Reference& reference) {
  const double smallest = SmallestStep(reference);
  const double hi = reference.step_max;
  const double lo = reference.step_min.value_or(-hi);
  std::vector<double> ladder;
  // The extremes always; the others not below `smallest`, not beyond their
  // extreme, no repeats.
  auto add = [&](double s, double extreme) {
    if (s != extreme && (std::abs(s) < smallest * (1.0 - 1e-12) || std::abs(s) > std::abs(extreme))) return;
    for (double t : ladder)
      if (std::abs(s - t) <= 1e-12 * std::abs(t)) return;
    ladder.push_back(s);
  };
  for (double s : {hi, hi / 10.0, smallest}) add(s, hi);
  for (double s : {lo, lo / 10.0, -smallest}) add(s, lo);
  return ladder;
}

double OutputResolutionNeeded(const PerformanceSpecs& specs, double step) {
  return 0.25 * specs.steady_state_error.value_or(0.01) * std::abs(step);
}

namespace {

// The figures of the segment of `tr` that starts at sample `first` (r steps
// by `step` from the level y0 + from there), checked against the specs.
StepRun MeasureRun(const LoopTrajectory& tr, long first, double from, double step, const PerformanceSpecs& specs,
                   const VerifyOptions& options, bool check_effort, double resolution, const Saturation& limits) {
  StepRun run;
  run.from = from;
  run.step = step;
  run.step_time_s = first * tr.sample_time;
  const std::size_t sub_steps = (tr.t_fine.size() - 1) / tr.t.size();
  const auto fine_first = static_cast<std::ptrdiff_t>(static_cast<std::size_t>(first) * sub_steps);
  if (first == 0) {
    run.response = ComputeStepResponseMetrics(tr.t_fine, tr.y_fine, tr.y0, step, options.metrics);
  } else {
    std::vector<double> t(tr.t_fine.begin() + fine_first, tr.t_fine.end());
    const std::vector<double> y(tr.y_fine.begin() + fine_first, tr.y_fine.end());
    for (double& ti : t) ti -= run.step_time_s;
    run.response = ComputeStepResponseMetrics(t, y, tr.y0 + from, step, options.metrics);
  }
  // The effort of the segment: a transition's own, from its step on.
  run.effort = first == 0 ? ComputeEffortMetrics(tr.u, limits)
                          : ComputeEffortMetrics(std::vector<double>(tr.u.begin() + first, tr.u.end()), limits);
  run.hold = AnalyzeHold(tr.t, tr.u, tr.t_fine, tr.y_fine, run.step_time_s, resolution, limits,
                         OutputResolutionNeeded(specs, step));
  if (specs.overshoot_pct)
    run.checks.push_back(Check(Metric::kOvershoot, run.response.overshoot_pct, *specs.overshoot_pct));
  if (specs.settling_time_s)
    run.checks.push_back(Check(Metric::kSettlingTime, run.response.settling_time_s, *specs.settling_time_s));
  if (specs.rise_time_s) run.checks.push_back(Check(Metric::kRiseTime, run.response.rise_time_s, *specs.rise_time_s));
  if (specs.steady_state_error)
    run.checks.push_back(Check(Metric::kSteadyStateError, run.response.steady_state_error, *specs.steady_state_error));
  if (check_effort && options.require_unsaturated) {
    run.checks.push_back(Check(Metric::kSaturatedFraction, run.effort.saturated_fraction, 0.0));
    run.checks.push_back(Check(Metric::kLimitUsage, run.effort.limit_usage, 1.0 - options.effort_margin));
  }
  return run;
}

// The figures of a load step run from sample `first` on.
LoadStepRun MeasureLoadStep(const LoopTrajectory& tr, long first, const LoadStepCase& load,
                            const PerformanceSpecs& specs, const VerifyOptions& options, const Saturation& limits) {
  LoadStepRun run;
  run.load = load;
  run.load.start_s = first * tr.sample_time;
  run.band = options.recovery_band;
  const std::size_t sub_steps = (tr.t_fine.size() - 1) / tr.t.size();
  const std::size_t j0 = static_cast<std::size_t>(first) * sub_steps;
  const double level = tr.y0 + load.level;
  std::size_t last_outside = 0;
  bool left = false;
  for (std::size_t j = j0; j < tr.y_fine.size(); ++j) {
    const double dev = std::abs(tr.y_fine[j] - level);
    if (!(dev <= run.peak_deviation)) {
      run.peak_deviation = dev;
      run.peak_time_s = tr.t_fine[j] - *run.load.start_s;
    }
    if (!(dev <= run.band)) {
      left = true;
      last_outside = j;
    }
  }
  if (!left)
    run.recovery_time_s = 0.0;
  else if (last_outside + 1 >= tr.y_fine.size())
    run.recovery_time_s = kInf;
  else
    run.recovery_time_s = tr.t_fine[last_outside + 1] - *run.load.start_s;
  run.effort = ComputeEffortMetrics(std::vector<double>(tr.u.begin() + first, tr.u.end()), limits);
  const DisturbanceSpecs& ds = specs.disturbance;
  if (ds.peak_deviation) run.checks.push_back(Check(Metric::kPeakDeviation, run.peak_deviation, *ds.peak_deviation));
  if (ds.recovery_time_s) run.checks.push_back(Check(Metric::kRecoveryTime, run.recovery_time_s, *ds.recovery_time_s));
  if (options.require_unsaturated) {
    run.checks.push_back(Check(Metric::kSaturatedFraction, run.effort.saturated_fraction, 0.0));
    run.checks.push_back(Check(Metric::kLimitUsage, run.effort.limit_usage, 1.0 - options.effort_margin));
  }
  return run;
}

std::string LoadStepName(const LoadStepRun& run) {
  return fmt::format("load step {:g} at level {:g}", run.load.size, run.load.level);
}

std::string RunName(const StepRun& run) {
  if (run.kind == StepRun::Kind::kTransition)
    return fmt::format("transition {:g} -> {:g}", run.from, run.from + run.step);
  if (run.from != 0.0) return fmt::format("step {:g} from rest at {:g}", run.step, run.from);
  return fmt::format("step {:g}", run.step);
}

}  // namespace

Verification VerifyDesign(PlantSimulator& plant, const lti::StateSpace& plant_model,
                          const DiscreteController& controller,
                          const std::vector<double>& steps, const PerformanceSpecs& specs,
                          const VerifyOptions& options) {
  Float64Implementation implementation(controller);
  return VerifyDesign(plant, plant_model, controller, implementation, steps, specs, options);
}

Verification VerifyDesign(PlantSimulator& plant, const lti::StateSpace& plant_model,
                          const DiscreteController& controller, ControllerImplementation& implementation,
                          const std::vector<double>& steps, const PerformanceSpecs& specs,
                          const VerifyOptions& options) {
  assert(!steps.empty());
  Verification ver;
  ver.arithmetic = implementation.Arithmetic();
  ver.command_resolution = implementation.CommandResolution();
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
  const double T = controller.sample_time;
  const double resolution = ver.command_resolution;

  bool all_runs = true;
  // True when every check passes; each miss is a line of the failures.
  auto passes = [&ver](const std::vector<SpecCheck>& checks, const std::string& run_name) {
    bool all = true;
    for (const SpecCheck& c : checks) {
      if (c.pass) continue;
      all = false;
      ver.failures.push_back(
          fmt::format("{}: {} = {:.6g} exceeds {:.6g}", run_name, MetricKey(c.metric), c.value, c.limit));
    }
    return all;
  };
  auto judge = [&](StepRun run, LoopTrajectory tr) {
    run.meets_specs = passes(run.checks, RunName(run));
    if (options.check_hold && !run.hold.met) {
      run.meets_specs = false;
      ver.failures.push_back(fmt::format(
          "{}: a limit cycle in the hold from {:.6g} s: y peak-to-peak {:.6g} (at most {:.3g}), u peak-to-peak "
          "{:.6g} (at most {:.3g}){}",
          RunName(run), run.hold.start_s, run.hold.peak_to_peak_y, run.hold.y_tolerance, run.hold.peak_to_peak_u,
          run.hold.u_tolerance,
          run.hold.period_s > 0.0 ? fmt::format(", period {:.6g} s", run.hold.period_s) : std::string()));
    }
    all_runs = all_runs && run.meets_specs;
    if (options.keep_trajectories) run.trajectory = std::move(tr);
    ver.runs.push_back(std::move(run));
  };

  for (double step : steps) {
    assert(step != 0.0);
    LoopScenario scenario;
    scenario.reference_step = step;
    scenario.duration_s = ver.duration_s;
    LoopTrajectory tr = SimulateSampledLoop(plant, implementation, T, scenario, options.simulation);
    StepRun run = MeasureRun(tr, 0, 0.0, step, specs, options, true, resolution, controller.limits);
    judge(std::move(run), std::move(tr));
  }

  // From rest at each operating level (the plant's simulator finds the rest
  // state there; the controller starts bumpless), r steps by `step`.
  for (double level : options.operating_levels) {
    for (double step : options.level_steps) {
      LoopScenario scenario;
      scenario.rest_output = level;
      scenario.rest_input_limits = controller.limits;
      scenario.reference_step = step;
      scenario.duration_s = ver.duration_s;
      LoopTrajectory tr = SimulateSampledLoop(plant, implementation, T, scenario, options.simulation);
      StepRun run = MeasureRun(tr, 0, level, step, specs, options, true, resolution, controller.limits);
      judge(std::move(run), std::move(tr));
    }
  }

  if (options.transition && options.transition->to != options.transition->from) {
    LoopScenario scenario;
    scenario.initial_reference = options.transition->from;
    scenario.reference_step = options.transition->to;
    const long first = std::max(1L, std::lround(ver.duration_s / T));
    scenario.step_time_s = first * T;
    scenario.duration_s = 2.0 * first * T;
    LoopTrajectory tr = SimulateSampledLoop(plant, implementation, T, scenario, options.simulation);
    StepRun run = MeasureRun(tr, first, options.transition->from, options.transition->to - options.transition->from,
                             specs, options, false, resolution, controller.limits);
    run.kind = StepRun::Kind::kTransition;
    judge(std::move(run), std::move(tr));
  }

  bool bumpless_ok = true;
  if (options.bumpless_level && *options.bumpless_level != 0.0) {
    const double level = *options.bumpless_level;
    plant.Reset();
    if (!plant.ResetToOutput(plant.Output() + level)) {
      ver.bumpless_note = fmt::format("the plant's simulator has no rest state with output {:g}", level);
    } else {
      LoopScenario scenario;
      scenario.rest_output = level;
      scenario.rest_input_limits = controller.limits;
      scenario.duration_s = ver.duration_s;
      BumplessStart b;
      b.level = level;
      b.limit = options.metrics.settling_band * std::abs(level);
      std::string why;
      try {
        const LoopTrajectory tr = SimulateSampledLoop(plant, implementation, T, scenario, options.simulation);
        for (double y : tr.y_fine) b.peak_deviation = std::max(b.peak_deviation, std::abs(y - tr.y0));
        b.first_u = tr.u.empty() ? 0.0 : tr.u.front();
        b.hold = AnalyzeHold(tr.t, tr.u, tr.t_fine, tr.y_fine, 0.0, resolution, controller.limits,
                             OutputResolutionNeeded(specs, level));
        b.met = b.peak_deviation <= b.limit && !(options.check_hold && !b.hold.met);
        if (!b.met)
          why = fmt::format("y moves by {:.6g} (the settling band is {:.6g}){}", b.peak_deviation, b.limit,
                            !b.hold.met ? fmt::format(", u keeps cycling by {:.6g}", b.hold.peak_to_peak_u) : "");
      } catch (const NumericalError& e) {
        b.peak_deviation = kInf;
        b.met = false;
        why = e.what();
      }
      if (!b.met) {
        bumpless_ok = false;
        ver.failures.push_back(fmt::format("bumpless start at {:g}: {}", level, why));
      }
      ver.bumpless = b;
    }
  }

  if (options.disturbance && options.disturbance->kind != LoadDisturbance::Kind::kNone) {
    DisturbanceRun dr;
    dr.disturbance = *options.disturbance;
    LoopScenario scenario;
    scenario.reference_step = 0.0;
    scenario.duration_s = ver.duration_s;
    scenario.disturbance = *options.disturbance;
    LoopTrajectory tr = SimulateSampledLoop(plant, implementation, T, scenario, options.simulation);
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

  for (const LoadStepCase& load : options.load_steps) {
    const long first = load.start_s ? std::lround(*load.start_s / T)
                                    : (load.level == 0.0 ? 0L : std::max(1L, std::lround(ver.duration_s / T)));
    LoopScenario scenario;
    scenario.reference_step = load.level;
    scenario.duration_s = first * T + ver.duration_s;
    scenario.disturbance.kind = LoadDisturbance::Kind::kStep;
    scenario.disturbance.step = load.size;
    scenario.disturbance.start_s = first * T;
    LoadStepRun run;
    try {
      LoopTrajectory tr = SimulateSampledLoop(plant, implementation, T, scenario, options.simulation);
      run = MeasureLoadStep(tr, first, load, specs, options, controller.limits);
      if (options.keep_trajectories) run.trajectory = std::move(tr);
    } catch (const NumericalError& e) {
      // A run that diverges misses every bound (and stays a run of the report).
      run = LoadStepRun{};
      run.load = load;
      run.load.start_s = first * T;
      run.band = options.recovery_band;
      run.peak_deviation = run.recovery_time_s = kInf;
      run.effort.limit_usage = run.effort.saturated_fraction = kInf;
      ver.failures.push_back(fmt::format("{}: {}", LoadStepName(run), e.what()));
      if (specs.disturbance.peak_deviation)
        run.checks.push_back(Check(Metric::kPeakDeviation, kInf, *specs.disturbance.peak_deviation));
      if (specs.disturbance.recovery_time_s)
        run.checks.push_back(Check(Metric::kRecoveryTime, kInf, *specs.disturbance.recovery_time_s));
    }
    run.meets_specs = passes(run.checks, LoadStepName(run)) && std::isfinite(run.peak_deviation);
    all_runs = all_runs && run.meets_specs;
    ver.load_steps.push_back(std::move(run));
  }

  if (options.random_inputs.any()) {
    const std::optional<double> sigma_u_limit = SigmaULimit(specs.noise, controller.limits);
    // At least two samples per batch of the statistics.
    constexpr long kFewestSamples = 40;
    const long samples = options.random_samples > 0
                             ? std::max(kFewestSamples, options.random_samples)
                             : RandomRunSamples(ver.sampled_loop.max_pole_modulus, T, options.random_inputs);
    const long settle = std::max(1L, std::lround(ver.duration_s / T));
    for (double level : options.random_levels) {
      RandomRun run;
      run.level = level;
      run.samples = samples;
      run.settle_s = settle * T;
      LoopScenario scenario;
      scenario.reference_step = level;
      scenario.duration_s = (settle + samples) * T;
      if (options.random_inputs.load) {
        scenario.disturbance.kind = LoadDisturbance::Kind::kRandom;
        scenario.disturbance.random = *options.random_inputs.load;
      }
      if (options.random_inputs.noise) scenario.measurement_noise = MeasurementNoise{*options.random_inputs.noise};
      LoopSimulationOptions sim = options.simulation;
      sim.record_fine_grid = false;
      const std::string name = fmt::format("random run at level {:g}", level);
      try {
        const LoopTrajectory tr = SimulateSampledLoop(plant, implementation, T, scenario, sim);
        MeasureRandomRun(tr, settle, controller.limits, &run);
      } catch (const NumericalError& e) {
        run.sigma_u.mean = run.sigma_y.mean = kInf;
        run.saturated_fraction = 1.0;
        ver.failures.push_back(fmt::format("{}: {}", name, e.what()));
      }
      if (sigma_u_limit) run.checks.push_back(Check(Metric::kSigmaU, run.sigma_u.mean, *sigma_u_limit));
      if (specs.disturbance.sigma_y && options.random_inputs.load)
        run.checks.push_back(Check(Metric::kSigmaY, run.sigma_y.mean, *specs.disturbance.sigma_y));
      run.meets_specs = passes(run.checks, name) && std::isfinite(run.sigma_u.mean);
      all_runs = all_runs && run.meets_specs;
      ver.random_runs.push_back(std::move(run));
    }
  }

  ver.meets_specs = all_runs && bumpless_ok && ver.sampled_loop.stable;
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
