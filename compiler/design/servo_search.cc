// The servo architecture's search (qlc-theory.md section 6): the pole scale
// for the fastest admissible design (intent inactive), or the fastest whose
// boosted gains meet every spec in simulation (intent boost).
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "compiler/design/architecture_search.h"
#include "compiler/design/sampled_plant.h"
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

// The shape of the servo's poles, apart from their common scale.
struct ServoShape {
  DominantPair pair;
  PoleSelectionOptions poles;
  double observer_ratio = 4.0;
  std::string Describe() const {
    return fmt::format("dominant zeta {:.3g}, extra poles at {:.3g} wn, observer poles {:.3g} x the controller's",
                       pair.zeta, poles.far_pole_ratio, observer_ratio);
  }
};

// The shapes searched when the specs' own misses a spec at every scale: a
// near critically damped pair (less overshoot at a given speed, what a
// right-half-plane zero or a lightly damped plant needs), extra poles
// nearer the pair, a slower observer (less effort at the first sample) and a
// faster one (less observer lag in the loop).
constexpr double kDampedZeta = 0.95;
constexpr double kNearFarPoleRatio = 1.5;
constexpr double kSlowObserverFactor = 0.5;
constexpr double kFastObserverFactor = 2.0;

std::vector<ServoShape> ServoShapes(const DominantPair& pair, const DesignOptions& options) {
  const ServoShape own{pair, options.poles, options.servo_observer_ratio};
  std::vector<ServoShape> shapes = {own};
  ServoShape damped = own;
  damped.pair.zeta = std::max(pair.zeta, kDampedZeta);
  if (damped.pair.zeta != pair.zeta) shapes.push_back(damped);
  ServoShape near = damped;
  near.poles.far_pole_ratio = kNearFarPoleRatio;
  shapes.push_back(near);
  ServoShape slow = own;
  slow.observer_ratio *= kSlowObserverFactor;
  shapes.push_back(slow);
  ServoShape fast = own;
  fast.observer_ratio *= kFastObserverFactor;
  shapes.push_back(fast);
  return shapes;
}

struct ServoFamily {
  const Problem& problem;
  const DesignOptions& options;
  ServoShape shape;
  double sample_time;
  double gain_boost = 1.0;

  ServoDesign Build(double scale) const {
    const int n = problem.plant_ss.order();
    const Eigen::VectorXcd poles = SelectClosedLoopPoles(shape.pair, scale, n + 1, shape.poles);
    const Eigen::VectorXcd obs = shape.observer_ratio * SelectClosedLoopPoles(shape.pair, scale, n, shape.poles);
    ServoOptions so = options.servo;
    so.gain_boost = gain_boost;
    so.computation_delay = problem.spec.implementation && problem.spec.implementation->computation_delay == 1;
    return DesignServo(problem.plant_ss, sample_time, problem.spec.saturation, poles, obs, so);
  }
  // Largest |pole| at scale 1 (the observer's fastest).
  double FastestPoleAtUnitScale() const {
    const int n = problem.plant_ss.order();
    return shape.observer_ratio * MaxPoleModulus(SelectClosedLoopPoles(shape.pair, 1.0, std::max(n, 2), shape.poles));
  }
  double MaxScale(const DesignOptions& o) const {
    return o.max_pole_times_sample / (sample_time * FastestPoleAtUnitScale());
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
  const Judge judge(problem, plant_zoh, r->reference_class);
  const auto evaluate = [&](double scale) -> SpeedCandidate {
    try {
      const double boost = BoostFixedPoint(family, scale, plant_zoh, r->reference_class, problem.plant_dc);
      family.gain_boost = boost;
      return judge(family.Build(scale).controller);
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
  const double scale = found.found ? found.speed : found.closest;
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
        "meets every spec (last violation: {}); the closest, at scale {:.4g}: {}",
        so.min, so.max, found.limiting.Describe(), scale, Failures(*r->verification));
  }
}

// The fastest scale of one shape whose design the judge accepts, verified in
// full (with the slower back-off when the full verification misses); without
// one, the closest design. Writes the design into r.
void SearchShape(const Problem& problem, ServoFamily& family, const lti::DiscreteStateSpace& plant_zoh,
                 const std::vector<double>& steps, const Judge& judge, DesignResult* r) {
  SpeedSearchOptions so;
  const double max_scale = family.MaxScale(family.options);
  so.initial = std::min(1.0, max_scale);
  so.max = max_scale;
  so.min = std::min(so.initial, kSlowestPoleScale);
  const SpeedSearchResult found = SearchFastestSpeed(
      [&](double s) {
        try {
          return judge(family.Build(s).controller);
        } catch (const NumericalError& e) {
          return SpeedCandidate{false, true, Constraint::kNumerical, e.what()};
        }
      },
      so);
  r->evaluations += found.evaluations;
  r->limiting_constraint = found.limiting.Describe();
  const double scale = found.found ? found.speed : found.closest;
  r->speed = scale;
  r->observer_ratio = family.shape.observer_ratio;
  r->far_pole_ratio = family.shape.poles.far_pole_ratio;
  r->pair = family.shape.pair;
  if (!found.found) {
    const std::string why = fmt::format(
        "no pole scale in [{:.4g}, {:.4g}] gives a servo whose simulated saturated loop meets every spec inside "
        "the limits (the constraint that binds: {})",
        so.min, so.max, found.limiting.Describe());
    try {
      r->architecture_design = family.Build(scale);
      Finish(problem, r->servo()->controller, plant_zoh, steps, r);
    } catch (const NumericalError&) {
      // No design at any scale (e.g. the sampled plant is not controllable):
      // nothing to report but the reason.
      DiscardDesign(r, why);
      return;
    }

    // The closest design is still verified in full: it may meet every spec
    // without the search's slack, and the shipped loop's verification has
    // the last word.
    if (r->feasible) return;
    r->reason = fmt::format("{}; the closest, at scale {:.4g}: {}", why, scale, Failures(*r->verification));
    return;
  }
  r->architecture_design = family.Build(scale);
  Finish(problem, r->servo()->controller, plant_zoh, steps, r);
  if (!r->feasible) {
    const std::optional<double> slower =
        SlowerSpeedMeetingSpecs(judge, found.speed, so.min, [&](double s) { return family.Build(s).controller; });
    if (slower) {
      r->limiting_constraint = "specs (the faster designs miss one: " + Failures(*r->verification) + ")";
      r->reason.clear();
      r->speed = *slower;
      r->architecture_design = family.Build(*slower);
      Finish(problem, r->servo()->controller, plant_zoh, steps, r);
    }
  }
}

}  // namespace

void DesignServoArchitecture(const Problem& problem, const DesignOptions& options, const std::vector<double>& steps,
                             DesignResult* r) {
  const double T = problem.spec.implementation->sample_time_s;
  const lti::DiscreteStateSpace plant_zoh = SampledPlant(problem, T);
  r->speed_meaning = "scale of every pole (dominant wn x scale)";
  const std::vector<ServoShape> shapes = ServoShapes(r->pair, options);

  if (problem.spec.controller.intent == Intent::kBoost) {
    ServoFamily family{problem, options, shapes.front(), T};
    DesignBoostedServo(problem, family, plant_zoh, family.MaxScale(options), steps, r);
    return;
  }

  // The specs' own shape first; when its design misses, every other shape,
  // and the one whose design meets every spec with the shortest settling
  // time wins (the first shape's closest design is reported when none does).
  const Judge judge(problem, plant_zoh, r->reference_class);
  ServoFamily own{problem, options, shapes.front(), T};
  try {
    SearchShape(problem, own, plant_zoh, steps, judge, r);
  } catch (const NumericalError& e) {
    // The other shapes may still design; this one reports the reason only.
    DiscardDesign(r, e.what());
  }
  if (r->feasible) return;
  std::optional<DesignResult> best;
  std::string best_shape, tried;
  for (std::size_t i = 1; i < shapes.size(); ++i) {
    DesignResult candidate = *r;
    candidate.reason.clear();
    ServoFamily family{problem, options, shapes[i], T};
    try {
      SearchShape(problem, family, plant_zoh, steps, judge, &candidate);
    } catch (const NumericalError& e) {
      tried += fmt::format("; {}: {}", shapes[i].Describe(), e.what());
      continue;
    }
    r->evaluations = candidate.evaluations;
    if (!candidate.feasible) {
      tried += fmt::format("; {}: {}", shapes[i].Describe(), candidate.reason);
      continue;
    }
    if (!best || WorstSettling(*candidate.verification) < WorstSettling(*best->verification)) {
      best = candidate;
      best_shape = shapes[i].Describe();
    }
  }
  if (best) {
    best->evaluations = r->evaluations;
    best->limiting_constraint += " (pole shape: " + best_shape + ")";
    *r = std::move(*best);
    return;
  }
  r->reason += "; the other pole shapes tried" + tried;
}

}  // namespace qlcc::design
