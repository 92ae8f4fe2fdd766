#include "compiler/design/design_controller.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>

#include <fmt/format.h>

#include "compiler/design/sampled_closed_loop.h"
#include "compiler/design/speed_search.h"
#include "compiler/lti/numerical_error.h"
#include "compiler/qlc/trackable_domain.h"

namespace qlcc::design {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::vector<double> DeclaredSteps(const Reference& reference) {
  if (reference.kind != Reference::Kind::kStep) return {};
  return verify::StepsToVerify(reference);
}

double MaxAbs(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

// Fast verification options for the search (no trajectories, a coarse
// frequency grid: only the effort and the specs are looked at).
verify::VerifyOptions SearchVerifyOptions(const ControllerSpec& controller) {
  verify::VerifyOptions o = verify::VerifyOptionsForController(controller);
  o.keep_trajectories = false;
  o.simulation.sub_steps = 2;
  o.sampled_loop.frequency_points = 200;
  return o;
}

// Effort inside the limits with the margin, for every run.
bool EffortInside(const verify::Verification& v, double margin) {
  for (const verify::StepRun& run : v.runs) {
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

// ---------------------------------------------------------------------------
// Servo.

struct ServoFamily {
  const Problem& problem;
  const DesignOptions& options;
  DominantPair pair;
  double sample_time;
  double gain_boost = 1.0;

  ServoDesign Build(double scale) const {
    const int n = problem.plant_ss.order();
    const Eigen::VectorXcd poles = SelectClosedLoopPoles(pair, scale, n + 1, options.poles);
    const Eigen::VectorXcd obs =
        options.servo_observer_ratio * SelectClosedLoopPoles(pair, scale, n, options.poles);
    ServoOptions so = options.servo;
    so.gain_boost = gain_boost;
    return DesignServo(problem.plant_ss, sample_time, problem.spec.saturation, poles, obs, so);
  }
  // Largest |pole| at scale 1 (the observer's fastest).
  double FastestPoleAtUnitScale() const {
    const int n = problem.plant_ss.order();
    return options.servo_observer_ratio *
           MaxPoleModulus(SelectClosedLoopPoles(pair, 1.0, std::max(n, 2), options.poles));
  }
};

struct AdrcFamily {
  const Problem& problem;
  DominantPair pair;
  double sample_time;
  double ratio;

  AdrcDesign Build(double scale) const {
    AdrcOptions o;
    o.b0 = problem.spec.controller.b0;
    o.observer_bandwidth_ratio = ratio;
    o.max_observer_bandwidth_ratio = ratio;  // no growth inside the search
    return DesignAdrc(problem.plant_tf, problem.plant_ss, sample_time, problem.spec.saturation,
                      scale * pair.wn, o);
  }
};

struct Evaluated {
  SpeedCandidate candidate;
  std::optional<SampledQuasilinearResult> ql;
};

// The three admissibility checks shared by both architectures.
Evaluated Check(const Problem& problem, const DiscreteController& c,
                const lti::DiscreteStateSpace& plant_zoh, const RandomSignal& ref,
                const std::vector<double>& steps) {
  Evaluated e;
  const ControllerSpec& cs = problem.spec.controller;
  if (!lti::IsSchur(SampledClosedLoop(plant_zoh, c, 1.0).A)) {
    e.candidate = {false, true, "stability"};
    return e;
  }
  e.ql = SolveSampledQuasilinearGain(plant_zoh, c, ref, problem.plant_dc);
  if (e.ql->principal.N < cs.n_min) {
    e.candidate = {false, true, "quasilinear_gain"};
    return e;
  }
  const verify::Verification v =
      verify::VerifyDesign(problem.plant_ss, c, steps, problem.spec.specs, SearchVerifyOptions(cs));
  if (!EffortInside(v, cs.effort_margin)) {
    e.candidate = {false, true, "effort"};
    return e;
  }
  e.candidate = {true, true, ""};
  return e;
}

void Finish(const Problem& problem, const DiscreteController& c,
            const lti::DiscreteStateSpace& plant_zoh, const std::vector<double>& steps,
            DesignResult* r) {
  r->controller = c;
  r->quasilinear = SolveSampledQuasilinearGain(plant_zoh, c, r->reference_class, problem.plant_dc);
  r->verification = verify::VerifyDesign(problem.plant_ss, c, steps, problem.spec.specs,
                                         verify::VerifyOptionsForController(problem.spec.controller));
  r->feasible = r->verification->meets_specs;
  if (!r->feasible) {
    r->reason = fmt::format(
        "at the fastest speed that keeps the effort inside the limits (limited by {}) the "
        "simulated loop misses the specs: {}; fastest settling time reached inside the limits: "
        "{:.6g} s",
        r->limiting_constraint, Failures(*r->verification), WorstSettling(*r->verification));
  }
}

// When the fastest admissible speed misses a spec (e.g. the overshoot of a
// non-minimum-phase loop grows with speed), slower speeds are tried in
// geometric steps for the fastest one that meets every spec while staying
// admissible. Returns that speed, or nullopt.
std::optional<double> SlowerSpeedMeetingSpecs(
    const Problem& problem, double fastest, double slowest,
    const std::function<DiscreteController(double)>& build,
    const lti::DiscreteStateSpace& plant_zoh, const RandomSignal& ref,
    const std::vector<double>& steps) {
  for (double s = fastest * 0.9; s >= slowest; s *= 0.9) {
    try {
      const DiscreteController c = build(s);
      if (!Check(problem, c, plant_zoh, ref, steps).candidate.admissible) continue;
      const verify::Verification v = verify::VerifyDesign(
          problem.plant_ss, c, steps, problem.spec.specs, SearchVerifyOptions(problem.spec.controller));
      if (v.meets_specs) return s;
    } catch (const NumericalError&) {
      continue;
    }
  }
  return std::nullopt;
}

// The gain boost b = 1/N(b) of the servo at pole scale `scale`: the fixed
// point of "boost the gains by 1/N, re-solve N for the boosted loop"
// (qlc-theory.md section 6: K_lin / N keeps the poles at N). Throws when the
// boosted loop has no quasilinear solution.
double BoostFixedPoint(ServoFamily& family, double scale, const lti::DiscreteStateSpace& plant_zoh,
                       const RandomSignal& reference_class, const lti::DcGain& plant_dc) {
  // h(b) = b - 1/N(b) = 0 by the secant method from the plain iteration's
  // first two points (the plain iteration b <- 1/N(b) converges linearly,
  // slowly when N is small); a secant step that leaves b > 0 falls back to
  // the plain step.
  const auto inverse_n = [&](double b) {
    family.gain_boost = b;
    const ServoDesign d = family.Build(scale);
    const SampledQuasilinearResult ql =
        SolveSampledQuasilinearGain(plant_zoh, d.controller, reference_class, plant_dc);
    if (!(ql.principal.N > 0.0)) {
      throw NumericalError("intent boost: the boosted servo loop has no quasilinear solution",
                           "use intent \"inactive\" or slower specs");
    }
    return 1.0 / ql.principal.N;
  };
  double b_prev = 1.0;
  double h_prev = b_prev - inverse_n(b_prev);
  double boost = b_prev - h_prev;  // the plain step
  for (int it = 0; it < 60; ++it) {
    const double g = inverse_n(boost);
    const double h = boost - g;
    if (std::abs(h) < 1e-10 * boost) break;
    double next = h != h_prev ? boost - h * (boost - b_prev) / (h - h_prev) : g;
    if (!(next > 0.0) || !std::isfinite(next)) next = g;
    b_prev = boost;
    h_prev = h;
    boost = next;
  }
  return boost;
}

// Intent "boost" (saturation accepted, qlc-theory.md section 6): for each
// pole scale the gains are boosted by 1/N (BoostFixedPoint), and the scale is
// searched (speed_search.h) for the fastest whose SIMULATED saturated sampled
// loop meets every spec; a miss of the overshoot, an unstable or diverging
// loop means too fast, a miss of settling, rise or steady-state error too
// slow. Without such a scale the specs' own poles (scale 1) are reported as
// failing.
void DesignBoostedServo(const Problem& problem, ServoFamily& family,
                        const lti::DiscreteStateSpace& plant_zoh, double max_scale,
                        const std::vector<double>& steps, DesignResult* r) {
  const ControllerSpec& cs = problem.spec.controller;
  const auto evaluate = [&](double scale) -> SpeedCandidate {
    try {
      const double boost = BoostFixedPoint(family, scale, plant_zoh, r->reference_class, problem.plant_dc);
      family.gain_boost = boost;
      const ServoDesign d = family.Build(scale);
      if (!lti::IsSchur(SampledClosedLoop(plant_zoh, d.controller, 1.0).A)) {
        return SpeedCandidate{false, true, "stability"};
      }
      const verify::Verification v =
          verify::VerifyDesign(problem.plant_ss, d.controller, steps, problem.spec.specs, SearchVerifyOptions(cs));
      if (v.meets_specs) return SpeedCandidate{true, true, ""};
      if (!v.sampled_loop.stable) return SpeedCandidate{false, true, "stability"};
      for (const verify::StepRun& run : v.runs) {
        for (const verify::SpecCheck& c : run.checks) {
          if (!c.pass && (c.metric == "overshoot_pct" || !std::isfinite(c.value))) {
            return SpeedCandidate{false, true, "simulated " + c.metric};
          }
        }
      }
      std::string slow;
      for (const verify::StepRun& run : v.runs)
        for (const verify::SpecCheck& c : run.checks)
          if (!c.pass && slow.find(c.metric) == std::string::npos) slow += (slow.empty() ? "" : ", ") + c.metric;
      return SpeedCandidate{false, false, "simulated " + slow + " (too slow)"};
    } catch (const NumericalError& e) {
      return SpeedCandidate{false, true, std::string("numerical: ") + e.what()};
    }
  };
  SpeedSearchOptions so;
  so.initial = std::min(1.0, max_scale);
  so.max = max_scale;
  so.min = std::min(so.initial, 1.0 / 64.0);
  so.rel_tol = 1e-2;  // each evaluation is a boost fixed point and a simulation
  const SpeedSearchResult found = SearchFastestSpeed(evaluate, so);
  r->evaluations = found.evaluations;
  const double scale = found.found ? found.speed : so.initial;
  r->speed = scale;
  r->limiting_constraint =
      found.found ? found.limiting + " (intent boost: saturation accepted, gains boosted by 1/N)"
                  : "none met the specs (intent boost): " + found.limiting;
  const double boost = BoostFixedPoint(family, scale, plant_zoh, r->reference_class, problem.plant_dc);
  family.gain_boost = boost;
  r->gain_boost = boost;
  r->servo = family.Build(scale);
  Finish(problem, r->servo->controller, plant_zoh, steps, r);
  if (found.found && !r->feasible) {
    r->reason = fmt::format(
        "intent boost: the fastest pole scale {:.4g} met every spec in the search's simulation but the full "
        "verification misses: {}",
        scale, Failures(*r->verification));
  } else if (!r->feasible) {
    r->reason = fmt::format(
        "intent boost: no pole scale in [{:.4g}, {:.4g}] gives a boosted servo whose simulated saturated loop "
        "meets every spec (last violation: {}); at the specs' own poles (scale {:.4g}): {}",
        so.min, so.max, found.limiting, scale, Failures(*r->verification));
  }
}

void DesignServoArchitecture(const Problem& problem, const DesignOptions& options,
                             const std::vector<double>& steps, DesignResult* r) {
  const double T = problem.spec.implementation->sample_time_s;
  ServoFamily family{problem, options, r->pair, T};
  const lti::DiscreteStateSpace plant_zoh = lti::DiscretizeZoh(problem.plant_ss, T);
  r->speed_meaning = "scale of every pole (dominant wn x scale)";
  const double max_scale = options.max_pole_times_sample / (T * family.FastestPoleAtUnitScale());

  if (problem.spec.controller.intent == "boost") {
    DesignBoostedServo(problem, family, plant_zoh, max_scale, steps, r);
    return;
  }

  SpeedSearchOptions so;
  so.initial = std::min(1.0, max_scale);
  so.max = max_scale;
  so.min = std::min(so.initial, 1.0 / 64.0);
  const SpeedSearchResult found = SearchFastestSpeed(
      [&](double s) {
        try {
          const ServoDesign d = family.Build(s);
          return Check(problem, d.controller, plant_zoh, r->reference_class, steps).candidate;
        } catch (const NumericalError& e) {
          return SpeedCandidate{false, true, std::string("numerical: ") + e.what()};
        }
      },
      so);
  r->evaluations = found.evaluations;
  r->limiting_constraint = found.limiting;
  if (!found.found) {
    r->reason = fmt::format(
        "no pole scale in [{:.4g}, {:.4g}] keeps the servo inside the limits (violated: {})",
        so.min, so.max, found.limiting);
    return;
  }
  r->speed = found.speed;
  r->servo = family.Build(found.speed);
  Finish(problem, r->servo->controller, plant_zoh, steps, r);
  if (!r->feasible) {
    const std::optional<double> slower = SlowerSpeedMeetingSpecs(
        problem, found.speed, so.min,
        [&](double s) { return family.Build(s).controller; }, plant_zoh, r->reference_class,
        steps);
    if (slower) {
      r->limiting_constraint = "specs (the faster admissible designs miss one: " +
                               Failures(*r->verification) + ")";
      r->reason.clear();
      r->speed = *slower;
      r->servo = family.Build(*slower);
      Finish(problem, r->servo->controller, plant_zoh, steps, r);
    }
  }
}

void DesignAdrcArchitecture(const Problem& problem, const DesignOptions& options,
                            const std::vector<double>& steps, DesignResult* r) {
  const double T = problem.spec.implementation->sample_time_s;
  const lti::DiscreteStateSpace plant_zoh = lti::DiscretizeZoh(problem.plant_ss, T);
  r->speed_meaning = "wc / wn (wc = speed x dominant wn, rad/s)";
  const double ratio0 = problem.spec.controller.observer_bandwidth_ratio;
  std::string notes;
  // The observer ratio is grown (x1.5) only when the search at the given one
  // finds no design that meets the specs; the report says so.
  for (double ratio = ratio0; ratio <= 60.0; ratio *= 1.5) {
    AdrcFamily family{problem, r->pair, T, ratio};
    r->observer_ratio = ratio;
    SpeedSearchOptions so;
    so.max = options.max_pole_times_sample / (T * ratio * r->pair.wn);
    so.initial = std::min(2.0, so.max);
    so.min = std::min(so.initial, 1.0 / 8.0);
    const SpeedSearchResult found = SearchFastestSpeed(
        [&](double s) {
          try {
            const AdrcDesign d = family.Build(s);
            return Check(problem, d.controller, plant_zoh, r->reference_class, steps).candidate;
          } catch (const NumericalError& e) {
            // DesignAdrc throws when the loop with the real plant is unstable:
            // for an unstable plant that happens when wc is too small.
            return SpeedCandidate{false, false, "stability"};
          }
        },
        so);
    r->evaluations += found.evaluations;
    r->limiting_constraint = found.limiting;
    if (!found.found) {
      notes += fmt::format("observer ratio {:.4g}: no admissible wc (violated: {}); ", ratio,
                           found.limiting);
      continue;
    }
    r->speed = found.speed;
    r->adrc = family.Build(found.speed);
    Finish(problem, r->adrc->controller, plant_zoh, steps, r);
    if (!r->feasible) {
      const std::string missed = Failures(*r->verification);
      const std::optional<double> slower = SlowerSpeedMeetingSpecs(
          problem, found.speed, so.min, [&](double s) { return family.Build(s).controller; },
          plant_zoh, r->reference_class, steps);
      if (slower) {
        r->reason.clear();
        r->speed = *slower;
        r->adrc = family.Build(*slower);
        Finish(problem, r->adrc->controller, plant_zoh, steps, r);
        if (r->feasible) {
          r->limiting_constraint = "specs (the faster admissible designs miss one: " + missed + ")";
        }
      }
    }
    if (r->feasible) {
      r->reason.clear();
      if (ratio != ratio0) {
        r->diagnostics.Warning("/controller/observer_bandwidth_ratio", "observer-ratio-raised",
                               fmt::format("the observer ratio was raised from {:.4g} to {:.4g}: {}",
                                           ratio0, ratio, notes),
                               "set observer_bandwidth_ratio to the reported value");
      }
      return;
    }
    notes += fmt::format("observer ratio {:.4g}: {}; ", ratio, r->reason);
  }
  r->reason = "no ADRC design meets the specs inside the limits: " + notes;
}

// tf: the gain K of the given structure by the S-root locus; fixed: the
// given controller analysed and verified (tf_gain_design.h).
void DesignTfArchitecture(const Problem& problem, const std::vector<double>& steps, DesignResult* r) {
  const Spec& spec = problem.spec;
  if (!spec.controller.tf) {
    r->diagnostics.Error("/controller/tf", "missing", "the tf and fixed architectures need a controller tf");
    r->failure = DesignFailureCode::kNoControllerTf;
    r->reason = "no controller tf";
    return;
  }
  TfGainDesignOptions o;
  o.verify = verify::VerifyOptionsForController(spec.controller);
  const double T = spec.implementation->sample_time_s;
  TfGainDesign d =
      spec.controller.architecture == Architecture::kTf
          ? DesignTfGain(problem.plant_tf, *spec.controller.tf, spec.saturation, steps, spec.specs, T, o)
          : AnalyzeFixedController(problem.plant_tf, *spec.controller.tf, spec.saturation, steps,
                                   spec.specs, T, o);
  r->adjoint_bandwidth = d.prototype;
  r->reference_class = d.reference_class;
  r->speed = d.K;
  r->speed_meaning = "controller gain K";
  if (d.realization) r->controller = d.realization->controller;
  r->verification = d.verification;
  r->feasible = d.feasible;
  r->reason = d.reason;
  for (const std::string& note : d.notes) r->diagnostics.Warning("/controller/tf", "tf-analysis", note);
  r->tf = std::move(d);
}

}  // namespace

StepExistence CheckStepExistence(const Problem& problem) {
  StepExistence ex;
  const Saturation& sat = problem.spec.saturation;
  const lti::DcGain& dc = problem.plant_dc;
  ex.steps = DeclaredSteps(problem.spec.reference);
  ex.plant_dc_gain = qlc::DcGainValue(dc);
  // The exact-tracking domain (e_ss = 0, integral action, C0 = inf): P0 [lo, hi]
  // (qlc/trackable_domain.h).
  lti::DcGain integral_action;
  integral_action.infinite = true;
  integral_action.value = 1.0;
  integral_action.integrators = 1;
  const qlc::TrackableDomain domain = qlc::ComputeTrackableDomain(dc, integral_action, sat);
  ex.exact_tracking_max = domain.max;
  ex.exact_tracking_min = domain.min;
  for (double r0 : ex.steps) {
    ex.steady_state_inputs.push_back(dc.infinite ? 0.0 : (dc.value == 0.0 ? r0 * kInf : r0 / dc.value));
  }
  if (ex.steps.empty()) return ex;
  // The verdict is section 3's existence condition itself, the one function
  // the analysis uses too (qlc::CheckControllerExistence): with the allowed
  // steady-state error e_ss* a controller without integral action may leave
  // the error e_ss* r0, so steps up to hi P0 / (1 - e_ss*) exist, beyond the
  // exact-tracking domain hi P0.
  const std::optional<double>& spec_error = problem.spec.specs.steady_state_error;
  const bool error_given = spec_error && *spec_error >= 0.0 && *spec_error < 1.0;
  qlc::ExistenceOptions eo;
  eo.steady_state_error = error_given ? *spec_error : 0.0;
  const double step_max = *std::max_element(ex.steps.begin(), ex.steps.end());
  const double step_min = *std::min_element(ex.steps.begin(), ex.steps.end());
  const qlc::Existence e = qlc::CheckControllerExistence(dc, sat, std::max(step_max, 0.0),
                                                         std::min(step_min, 0.0), eo);
  ex.steady_state_error = eo.steady_state_error;
  ex.largest_positive_step = e.max_step;
  ex.largest_negative_step = e.min_step;
  ex.exists = e.exists;
  if (!ex.exists) {
    const bool max_fails = e.violated != "min";
    const double r0 = max_fails ? step_max : step_min;
    const size_t i = static_cast<size_t>(
        std::find(ex.steps.begin(), ex.steps.end(), r0) - ex.steps.begin());
    const double u_min = ex.steady_state_inputs[i] * (1.0 - eo.steady_state_error);
    ex.reason =
        error_given
            ? fmt::format("the step {:.6g} needs at least the steady-state input {:.6g} (= r0 (1 - e_ss*) / P0 "
                          "with the allowed steady-state error e_ss* = {:.6g}, P0 = {:.6g}), outside the "
                          "limits [{:.6g}, {:.6g}]: the largest trackable steps are {:.6g} and {:.6g} (= P0 "
                          "[lo, hi] / (1 - e_ss*), qlc-theory.md section 3)",
                          r0, u_min, eo.steady_state_error, ex.plant_dc_gain, sat.min, sat.max, e.max_step,
                          e.min_step)
            : fmt::format("the step {:.6g} needs the steady-state input {:.6g} (= r0 / P0, P0 = {:.6g}), "
                          "outside the limits [{:.6g}, {:.6g}]: the largest trackable steps are {:.6g} and "
                          "{:.6g} (= P0 [lo, hi], qlc-theory.md section 3)",
                          r0, u_min, ex.plant_dc_gain, sat.min, sat.max, e.max_step, e.min_step);
  }
  return ex;
}

DesignResult DesignController(const Problem& problem, const DesignOptions& options) {
  DesignResult r;
  const Spec& spec = problem.spec;
  r.architecture = spec.controller.architecture;
  r.intent = spec.controller.intent;
  r.effort_margin = spec.controller.effort_margin;
  r.n_min = spec.controller.n_min;
  r.far_pole_ratio = options.poles.far_pole_ratio;
  r.observer_ratio = options.servo_observer_ratio;

  // 1. Existence.
  r.existence = CheckStepExistence(problem);
  const std::vector<double> steps = r.existence.steps;
  if (steps.empty()) {
    r.diagnostics.Error("/reference", "design-needs-steps",
                        "the servo and ADRC designs are specified by step references",
                        "declare a step reference");
    r.failure = DesignFailureCode::kNoStepReference;
    r.reason = "no step reference";
    return r;
  }
  if (!r.existence.exists) {
    r.failure = DesignFailureCode::kInfeasible;
    r.reason = r.existence.reason;
    r.diagnostics.Error("/reference", "infeasible", r.existence.reason,
                        "reduce the step or widen the limits");
    return r;
  }
  if (!spec.implementation || !(spec.implementation->sample_time_s > 0.0)) {
    r.diagnostics.Error("/implementation/sample_time_s", "missing",
                        "the design is made in discrete time and needs a sample time");
    r.failure = DesignFailureCode::kNoSampleTime;
    r.reason = "no sample time";
    return r;
  }
  if (!spec.specs.settling_time_s && !spec.specs.rise_time_s) {
    r.diagnostics.Error("/specs", "missing",
                        "a settling or rise time is needed to choose the closed-loop speed");
    r.failure = DesignFailureCode::kNoTimeSpec;
    r.reason = "no time spec";
    return r;
  }
  // A static plant has no poles to place (issue 8: SelectClosedLoopPoles
  // threw std::invalid_argument on it, an internal error).
  if ((spec.controller.architecture == Architecture::kServo ||
       spec.controller.architecture == Architecture::kAdrc) &&
      problem.plant_tf.den.size() < 2) {
    r.diagnostics.Error("/plant", "static-plant",
                        "the plant has no dynamics (order 0): the servo and ADRC designs need a "
                        "plant of order 1 or more",
                        "model the actuator or sensor lag (e.g. den [tau, 1]), or use the \"tf\" "
                        "or \"fixed\" architecture");
    r.failure = DesignFailureCode::kStaticPlant;
    r.reason = "static plant";
    return r;
  }

  // 2. Adjoint bandwidth and the reference class.
  r.adjoint_bandwidth = qlc::ComputeAdjointBandwidth(spec.specs.overshoot_pct,
                                                     spec.specs.settling_time_s,
                                                     spec.specs.rise_time_s);
  r.reference_class.sigma = MaxAbs(steps);
  r.reference_class.bandwidth = r.adjoint_bandwidth->omega_a;
  r.reference_class.mean = 0.0;
  r.pair = DominantPairFromSpecs(spec.specs, options.poles);

  // 3. The architecture.
  try {
    switch (spec.controller.architecture) {
      case Architecture::kServo:
        DesignServoArchitecture(problem, options, steps, &r);
        break;
      case Architecture::kAdrc:
        if (spec.controller.intent == "boost") {
          r.diagnostics.Warning("/controller/intent", "boost-not-for-adrc",
                                "intent \"boost\" applies to the servo; the ADRC is designed "
                                "with saturation inactive");
        }
        DesignAdrcArchitecture(problem, options, steps, &r);
        break;
      case Architecture::kTf:
      case Architecture::kFixed:
        DesignTfArchitecture(problem, steps, &r);
        break;
    }
  } catch (const NumericalError& e) {
    r.diagnostics.Error("/controller", "numerical", e.what(), e.hint());
    r.failure = DesignFailureCode::kNumerical;
    r.reason = e.what();
    r.feasible = false;
  }
  if (!r.feasible && r.failure == DesignFailureCode::kNone)
    r.failure = r.controller ? DesignFailureCode::kMissesSpecs : DesignFailureCode::kNoAdmissibleDesign;
  if (!r.feasible && !r.reason.empty()) {
    r.diagnostics.Error("/specs", "design-failed", r.reason);
  }
  return r;
}

bool IsSpecFailure(DesignFailureCode code) {
  switch (code) {
    case DesignFailureCode::kNoStepReference:
    case DesignFailureCode::kNoSampleTime:
    case DesignFailureCode::kNoTimeSpec:
    case DesignFailureCode::kNoControllerTf:
      return true;
    default:
      return false;
  }
}

}  // namespace qlcc::design
