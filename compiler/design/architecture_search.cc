#include "compiler/design/architecture_search.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include <fmt/format.h>

#include "compiler/design/random_input_gain.h"
#include "compiler/design/sampled_closed_loop.h"
#include "compiler/lti/numerical_error.h"

namespace qlcc::design {
namespace {

// The slower speeds tried when the fastest admissible one misses a spec:
// each 10 % slower than the last.
constexpr double kBackOffFactor = 0.9;
// The search's runs: this many times the settling-time spec (or ten rise
// times), at least this many samples.
constexpr double kSearchRunSettlingMultiple = 10.0;
constexpr double kRiseTimeRunMultiple = 10.0;
constexpr double kSearchRunSamples = 200.0;

}  // namespace

std::vector<double> SearchSteps(const Problem& problem) {
  // A linear plant's unsaturated step runs scale with the step: the ladder's
  // smaller steps have the largest ones' figures (overshoot, settling band
  // and error are relative to the step), so the extremes judge them, unless
  // saturation is accepted (intent boost) or the plant is nonlinear.
  const bool linear_unsaturated =
      problem.spec.plant.kind != PlantSpec::Kind::kNonlinear && problem.spec.controller.intent == Intent::kInactive;
  return linear_unsaturated ? verify::StepsToVerify(problem.spec.reference)
                            : verify::StepLadder(problem.spec.reference);
}

PerformanceSpecs WithSlack(const PerformanceSpecs& specs) {
  PerformanceSpecs s = specs;
  const double keep = 1.0 - kSpecSlack;
  if (s.overshoot_pct) *s.overshoot_pct *= keep;
  if (s.settling_time_s) *s.settling_time_s *= keep;
  if (s.rise_time_s) *s.rise_time_s *= keep;
  if (s.steady_state_error) *s.steady_state_error *= keep;
  if (s.disturbance.peak_deviation) *s.disturbance.peak_deviation *= keep;
  if (s.disturbance.recovery_time_s) *s.disturbance.recovery_time_s *= keep;
  if (s.disturbance.sigma_y) *s.disturbance.sigma_y *= keep;
  if (s.noise.sigma_u) *s.noise.sigma_u *= keep;
  if (s.noise.sigma_u_pct) *s.noise.sigma_u_pct *= keep;
  return s;
}

verify::VerifyOptions SearchVerifyOptions(const Problem& problem) {
  verify::VerifyOptions o = verify::VerifyOptionsForSpec(problem.spec);
  o.keep_trajectories = false;
  // The random runs are long: the judge predicts them instead (ClassifyRandomInputs).
  o.random_inputs = {};
  o.random_levels.clear();
  o.simulation.sub_steps = 2;
  o.sampled_loop.frequency_points = 200;
  // Runs of a fixed length: a slow candidate's long time constant would
  // otherwise lengthen its own runs (20 tau) up to the sample cap. The final
  // verification runs the automatic length.
  const PerformanceSpecs& s = problem.spec.specs;
  const double horizon = s.settling_time_s ? *s.settling_time_s : kRiseTimeRunMultiple * s.rise_time_s.value_or(1.0);
  o.duration_s =
      std::max(kSearchRunSettlingMultiple * horizon, kSearchRunSamples * problem.spec.implementation->sample_time_s);
  if (s.disturbance.recovery_time_s) o.duration_s = std::max(o.duration_s, 3.0 * *s.disturbance.recovery_time_s);
  const double hi = problem.spec.reference.step_max;
  o.transition = verify::VerifyOptions::Transition{problem.spec.reference.step_min.value_or(-hi), hi};
  return o;
}

// Effort inside the limits with the margin, for every step run.
bool EffortInside(const verify::Verification& v, double margin) {
  for (const verify::StepRun& run : v.runs) {
    if (run.kind != verify::StepRun::Kind::kStep) continue;
    if (run.effort.saturated_fraction > 0.0 || run.effort.limit_usage > 1.0 - margin) return false;
  }
  return true;
}

std::string Failures(const verify::Verification& v) {
  std::string s;
  for (const std::string& f : v.failures) s += (s.empty() ? "" : "; ") + f;
  return s;
}

double WorstSettling(const verify::Verification& v) {
  double ts = 0.0;
  for (const auto& run : v.runs) ts = std::max(ts, run.response.settling_time_s);
  return ts;
}

double MaxPoleModulus(const Eigen::VectorXcd& p) {
  double m = 0.0;
  for (Eigen::Index i = 0; i < p.size(); ++i) m = std::max(m, std::abs(p(i)));
  return m;
}

Judge::Judge(const Problem& problem, const lti::DiscreteStateSpace& plant_zoh, const RandomSignal& reference_class)
    : problem_(problem),
      plant_zoh_(plant_zoh),
      reference_class_(reference_class),
      plant_(verify::MakePlantFactory(problem)),
      uncertain_(UncertainPlants(problem)),
      options_(SearchVerifyOptions(problem)),
      nonlinear_options_(options_),
      ladder_(SearchSteps(problem)),
      specs_(WithSlack(problem.spec.specs)) {
  // An operating range is judged on the plant's own simulator, at its
  // corners (the samples judge the final design).
  verify::AddOperatingLevels(problem.spec, true, &nonlinear_options_);
}

namespace {

// A verification's miss as the search's move (Judge, architecture_search.h).
SpeedCandidate Classify(const verify::Verification& v, const verify::VerifyOptions& options) {
  if (!v.sampled_loop.stable) return {false, true, Constraint::kStability, ""};
  if (options.require_unsaturated && !EffortInside(v, options.effort_margin))
    return {false, true, Constraint::kEffort, ""};
  std::string slow;
  for (const verify::StepRun& run : v.runs) {
    for (const verify::SpecCheck& check : run.checks) {
      if (check.pass) continue;
      const std::string key = verify::MetricKey(check.metric);
      if (check.metric == verify::Metric::kOvershoot || !std::isfinite(check.value) ||
          run.effort.saturated_fraction > 0.0) {
        return {false, true, Constraint::kSimulatedSpecs, key};
      }
      if (slow.find(key) == std::string::npos) slow += (slow.empty() ? "" : ", ") + key;
    }
  }
  // A load step as a step run: too much effort, a run that never recovers
  // or one that saturated while missing a bound means too fast; a deviation
  // too large or a recovery too slow, too slow.
  for (const verify::LoadStepRun& run : v.load_steps) {
    for (const verify::SpecCheck& check : run.checks) {
      if (check.pass) continue;
      if (check.metric == verify::Metric::kSaturatedFraction || check.metric == verify::Metric::kLimitUsage)
        return {false, true, Constraint::kEffort, "load step"};
      if (!std::isfinite(check.value) || run.effort.saturated_fraction > 0.0)
        return {false, true, Constraint::kSimulatedSpecs, verify::MetricKey(check.metric)};
      const std::string key = verify::MetricKey(check.metric);
      if (slow.find(key) == std::string::npos) slow += (slow.empty() ? "" : ", ") + key;
    }
  }
  if (!slow.empty()) return {false, false, Constraint::kSimulatedSpecs, slow + " (too slow)"};
  return {true, true, Constraint::kStability, ""};
}

// The random inputs' predicted response of the unsaturated loop against
// specs.noise and specs.disturbance.sigma_y (one Lyapunov equation instead of
// the verification's long runs, which judge the final design): a command too
// noisy means too fast, an output too noisy too slow.
SpeedCandidate ClassifyRandomInputs(const Spec& spec, const PerformanceSpecs& specs, const lti::StateSpace& plant,
                                    const DiscreteController& c) {
  const RandomInputs inputs = verify::SpecRandomInputs(spec);
  const std::optional<double> sigma_u_limit = SigmaULimit(specs.noise, c.limits);
  const bool bound_y = specs.disturbance.sigma_y && inputs.load;
  if (!inputs.any() || (!sigma_u_limit && !bound_y)) return {true, true, Constraint::kStability, ""};
  // The inputs held as the verification's random runs hold them.
  const verify::VerifyOptions vo = verify::VerifyOptionsForSpec(spec);
  RandomInputOptions o;
  o.sub_steps = vo.simulation.sub_steps;
  o.computation_delay = vo.simulation.computation_delay;
  const RandomInputSolution s = RandomInputStatistics(plant, c, inputs, 1.0, o);
  if (sigma_u_limit && !(s.sigma_u <= *sigma_u_limit))
    return {false, true, Constraint::kRandomInputs,
            fmt::format("sigma_u {:.4g} > {:.4g} (specs.noise less the search's slack): a faster loop passes more "
                        "of the random inputs to u",
                        s.sigma_u, *sigma_u_limit)};
  if (bound_y && !(s.sigma_y <= *specs.disturbance.sigma_y))
    return {false, false, Constraint::kRandomInputs,
            fmt::format("sigma_y {:.4g} > {:.4g} (specs.disturbance.sigma_y less the search's slack): a slower "
                        "loop rejects less of the random load",
                        s.sigma_y, *specs.disturbance.sigma_y)};
  return {true, true, Constraint::kStability, ""};
}

}  // namespace

SpeedCandidate Judge::operator()(const DiscreteController& c) const {
  const ControllerSpec& cs = problem_.spec.controller;
  try {
    if (!lti::IsSchur(SampledClosedLoop(plant_zoh_, c, 1.0).A)) return {false, true, Constraint::kStability, ""};
    if (cs.intent == Intent::kInactive && cs.n_min &&
        SolveSampledQuasilinearGain(plant_zoh_, c, reference_class_, problem_.plant_dc).principal.N < *cs.n_min) {
      return {false, true, Constraint::kQuasilinearGain, ""};
    }
    // The linear model first (exact ZOH, cheap): over the whole ladder.
    const SpeedCandidate linear =
        Classify(verify::VerifyDesign(problem_.plant_ss, c, ladder_, specs_, options_), options_);
    if (!linear.admissible) return linear;
    const SpeedCandidate random = ClassifyRandomInputs(problem_.spec, specs_, problem_.plant_ss, c);
    if (!random.admissible) return random;
    for (const UncertainPlant& p : uncertain_) {
      SpeedCandidate on = Classify(verify::VerifyDesign(p.problem.plant_ss, c, ladder_, specs_, options_), options_);
      if (on.admissible) on = ClassifyRandomInputs(problem_.spec, specs_, p.problem.plant_ss, c);
      if (on.admissible) continue;
      on.detail = fmt::format("at plant gain {:.4g}{}{}", p.gain, on.detail.empty() ? "" : ": ", on.detail);
      return on;
    }
    if (problem_.spec.plant.kind != PlantSpec::Kind::kNonlinear) return linear;
    // The nonlinear equations for what leaves the linearization's
    // neighbourhood: the extreme steps and the transition (the ladder's
    // small steps stay where the linear model holds).
    const std::unique_ptr<verify::PlantSimulator> plant = plant_();
    return Classify(verify::VerifyDesign(*plant, problem_.plant_ss, c, verify::StepsToVerify(problem_.spec.reference),
                                         specs_, nonlinear_options_),
                    nonlinear_options_);
  } catch (const NumericalError& e) {
    // A run that leaves the equations' domain or diverges: too fast.
    return {false, true, Constraint::kNumerical, e.what()};
  }
}

void DiscardDesign(DesignResult* r, std::string reason) {
  r->architecture_design = std::monostate{};
  r->controller.reset();
  r->quasilinear.reset();
  r->verification.reset();
  r->feasible = false;
  r->reason = std::move(reason);
}

void Finish(const Problem& problem, const DiscreteController& c,
            const lti::DiscreteStateSpace& plant_zoh, const std::vector<double>& steps,
            DesignResult* r) {
  r->controller = c;
  r->quasilinear = SolveSampledQuasilinearGain(plant_zoh, c, r->reference_class, problem.plant_dc);
  r->verification =
      verify::VerifyDesign(problem.plant_ss, c, steps, problem.spec.specs, verify::VerifyOptionsForSpec(problem.spec));
  r->feasible = r->verification->meets_specs;
  const ControllerSpec& cs = problem.spec.controller;
  if (r->feasible && cs.intent == Intent::kInactive && cs.n_min && r->quasilinear->principal.N < *cs.n_min) {
    r->feasible = false;
    r->reason = fmt::format("the quasilinear gain N = {:.6g} of the design is below controller.n_min = {:.6g}",
                            r->quasilinear->principal.N, *cs.n_min);
    return;
  }
  if (!r->feasible) {
    r->reason = fmt::format(
        "at the fastest speed the search accepted (limited by {}) the full verification misses the specs: {}; "
        "its settling time: {:.6g} s",
        r->limiting_constraint, Failures(*r->verification), WorstSettling(*r->verification));
  }
}

// When the fastest accepted speed misses a spec in the full verification
// (its finer grid and run length differ from the search's), slower speeds are
// tried in geometric steps for the fastest one the judge accepts.
std::optional<double> SlowerSpeedMeetingSpecs(const Judge& judge, double fastest, double slowest,
                                              const std::function<DiscreteController(double)>& build) {
  for (double s = fastest * kBackOffFactor; s >= slowest; s *= kBackOffFactor) {
    try {
      if (judge(build(s)).admissible) return s;
    } catch (const NumericalError&) {
      continue;
    }
  }
  return std::nullopt;
}

}  // namespace qlcc::design
