// The servo architecture's search (qlc-theory.md section 6): the pole scale
// for the fastest admissible design (intent inactive), or the fastest whose
// boosted gains meet every spec in simulation (intent boost).
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "compiler/design/architecture_search.h"
#include "compiler/design/sampled_closed_loop.h"
#include "compiler/lti/numerical_error.h"

namespace qlcc::design {
namespace {

// The pole scale's search: from the specs' own poles (scale 1) down to 1/64
// of them (six halvings), up to the fastest the sample time allows.
constexpr double kSlowestPoleScale = 1.0 / 64.0;
// The boost's fixed point b = 1/N(b): at most this many secant steps, to a
// relative residual of kBoostTolerance.
constexpr int kBoostIterations = 60;
constexpr double kBoostTolerance = 1e-10;
// Each boosted evaluation is a fixed point and a simulation: the boosted
// search stops at 1 % of the scale, the inactive one at speed_search.h's 0.2 %.
constexpr double kBoostedScaleTolerance = 1e-2;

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
  for (int it = 0; it < kBoostIterations; ++it) {
    const double g = inverse_n(boost);
    const double h = boost - g;
    if (std::abs(h) < kBoostTolerance * boost) break;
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
        return SpeedCandidate{false, true, Constraint::kStability, ""};
      }
      const verify::Verification v =
          verify::VerifyDesign(problem.plant_ss, d.controller, steps, problem.spec.specs, SearchVerifyOptions(cs));
      if (v.meets_specs) return SpeedCandidate{true, true, Constraint::kStability, ""};
      if (!v.sampled_loop.stable) return SpeedCandidate{false, true, Constraint::kStability, ""};
      for (const verify::StepRun& run : v.runs) {
        for (const verify::SpecCheck& c : run.checks) {
          if (!c.pass && (c.metric == verify::Metric::kOvershoot || !std::isfinite(c.value))) {
            return SpeedCandidate{false, true, Constraint::kSimulatedSpecs, verify::MetricKey(c.metric)};
          }
        }
      }
      std::string slow;
      for (const verify::StepRun& run : v.runs)
        for (const verify::SpecCheck& c : run.checks)
          if (!c.pass && slow.find(verify::MetricKey(c.metric)) == std::string::npos)
            slow += (slow.empty() ? "" : ", ") + std::string(verify::MetricKey(c.metric));
      return SpeedCandidate{false, false, Constraint::kSimulatedSpecs, slow + " (too slow)"};
    } catch (const NumericalError& e) {
      return SpeedCandidate{false, true, Constraint::kNumerical, e.what()};
    }
  };
  SpeedSearchOptions so;
  so.initial = std::min(1.0, max_scale);
  so.max = max_scale;
  so.min = std::min(so.initial, kSlowestPoleScale);
  so.rel_tol = kBoostedScaleTolerance;
  const SpeedSearchResult found = SearchFastestSpeed(evaluate, so);
  r->evaluations = found.evaluations;
  const double scale = found.found ? found.speed : so.initial;
  r->speed = scale;
  r->limiting_constraint =
      found.found ? found.limiting.Describe() + " (intent boost: saturation accepted, gains boosted by 1/N)"
                  : "none met the specs (intent boost): " + found.limiting.Describe();
  const double boost = BoostFixedPoint(family, scale, plant_zoh, r->reference_class, problem.plant_dc);
  family.gain_boost = boost;
  r->gain_boost = boost;
  r->architecture_design = family.Build(scale);
  Finish(problem, r->servo()->controller, plant_zoh, steps, r);
  if (found.found && !r->feasible) {
    r->reason = fmt::format(
        "intent boost: the fastest pole scale {:.4g} met every spec in the search's simulation but the full "
        "verification misses: {}",
        scale, Failures(*r->verification));
  } else if (!r->feasible) {
    r->reason = fmt::format(
        "intent boost: no pole scale in [{:.4g}, {:.4g}] gives a boosted servo whose simulated saturated loop "
        "meets every spec (last violation: {}); at the specs' own poles (scale {:.4g}): {}",
        so.min, so.max, found.limiting.Describe(), scale, Failures(*r->verification));
  }
}

}  // namespace

void DesignServoArchitecture(const Problem& problem, const DesignOptions& options,
                             const std::vector<double>& steps, DesignResult* r) {
  const double T = problem.spec.implementation->sample_time_s;
  ServoFamily family{problem, options, r->pair, T};
  const lti::DiscreteStateSpace plant_zoh = lti::DiscretizeZoh(problem.plant_ss, T);
  r->speed_meaning = "scale of every pole (dominant wn x scale)";
  const double max_scale = options.max_pole_times_sample / (T * family.FastestPoleAtUnitScale());

  if (problem.spec.controller.intent == Intent::kBoost) {
    DesignBoostedServo(problem, family, plant_zoh, max_scale, steps, r);
    return;
  }

  SpeedSearchOptions so;
  so.initial = std::min(1.0, max_scale);
  so.max = max_scale;
  so.min = std::min(so.initial, kSlowestPoleScale);
  const SpeedSearchResult found = SearchFastestSpeed(
      [&](double s) {
        try {
          const ServoDesign d = family.Build(s);
          return Check(problem, d.controller, plant_zoh, r->reference_class, steps).candidate;
        } catch (const NumericalError& e) {
          return SpeedCandidate{false, true, Constraint::kNumerical, e.what()};
        }
      },
      so);
  r->evaluations = found.evaluations;
  r->limiting_constraint = found.limiting.Describe();
  if (!found.found) {
    r->reason = fmt::format(
        "no pole scale in [{:.4g}, {:.4g}] keeps the servo inside the limits (violated: {})",
        so.min, so.max, found.limiting.Describe());
    return;
  }
  r->speed = found.speed;
  r->architecture_design = family.Build(found.speed);
  Finish(problem, r->servo()->controller, plant_zoh, steps, r);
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
      r->architecture_design = family.Build(*slower);
      Finish(problem, r->servo()->controller, plant_zoh, steps, r);
    }
  }
}

}  // namespace qlcc::design
