// The ADRC architecture's search (qlc-theory.md section 7): the controller
// bandwidth wc for the fastest admissible design, the observer ratio grown
// only when none at the given ratio meets the specs.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "compiler/design/architecture_search.h"
#include "compiler/design/sampled_plant.h"
#include "compiler/lti/numerical_error.h"

namespace qlcc::design {
namespace {

// The observer ratio wo / wc grows by kObserverRatioGrowth, up to
// kMaxObserverRatio, only when no design at the given one meets the specs.
constexpr double kObserverRatioGrowth = 1.5;
constexpr double kMaxObserverRatio = 60.0;
// wc is searched from twice the specs' wn down to an eighth of it.
constexpr double kInitialBandwidthScale = 2.0;
constexpr double kSlowestBandwidthScale = 1.0 / 8.0;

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
    o.computation_delay = problem.spec.implementation->computation_delay == 1;
    return DesignAdrc(problem.plant_tf, problem.plant_ss, sample_time, problem.spec.saturation,
                      scale * pair.wn, o);
  }
};

}  // namespace

void DesignAdrcArchitecture(const Problem& problem, const DesignOptions& options,
                            const std::vector<double>& steps, DesignResult* r) {
  const double T = problem.spec.implementation->sample_time_s;
  const lti::DiscreteStateSpace plant_zoh = SampledPlant(problem, T);
  r->speed_meaning = "wc / wn (wc = speed x dominant wn, rad/s)";
  const double ratio0 = problem.spec.controller.observer_bandwidth_ratio;
  const Judge judge(problem, plant_zoh, r->reference_class);
  std::string notes;
  struct Closest {
    double ratio, speed;
  };
  std::optional<Closest> best;
  std::optional<DesignResult> kept;
  // The observer ratio is grown (kObserverRatioGrowth) only when the search at the given one
  // finds no design that meets the specs; the report says so.
  for (double ratio = ratio0; ratio <= kMaxObserverRatio; ratio *= kObserverRatioGrowth) {
    AdrcFamily family{problem, r->pair, T, ratio};
    r->observer_ratio = ratio;
    SpeedSearchOptions so;
    so.max = options.max_pole_times_sample / (T * ratio * r->pair.wn);
    so.initial = std::min(kInitialBandwidthScale, so.max);
    so.min = std::min(so.initial, kSlowestBandwidthScale);
    const SpeedSearchResult found = SearchFastestSpeed(
        [&](double s) {
          try {
            const AdrcDesign d = family.Build(s);
            return judge(d.controller);
          } catch (const NumericalError& e) {
            // DesignAdrc throws when the loop with the real plant is unstable:
            // for an unstable plant that happens when wc is too small.
            return SpeedCandidate{false, false, Constraint::kStability, ""};
          }
        },
        so);
    r->evaluations += found.evaluations;
    r->limiting_constraint = found.limiting.Describe();
    if (!found.found) {
      notes += fmt::format(
          "observer ratio {:.4g}: no wc meets every spec inside the limits (the constraint that "
          "binds: {}); ",
          ratio, found.limiting.Describe());
      // The closest design of the first ratio is the one reported when no ratio finds one.
      if (!best) best = Closest{ratio, found.closest};
      continue;
    }
    r->speed = found.speed;
    r->architecture_design = family.Build(found.speed);
    Finish(problem, r->adrc()->controller, plant_zoh, steps, r);
    if (!r->feasible) {
      const std::string missed = Failures(*r->verification);
      const std::optional<double> slower =
          SlowerSpeedMeetingSpecs(judge, found.speed, so.min, [&](double s) { return family.Build(s).controller; });
      if (slower) {
        r->reason.clear();
        r->speed = *slower;
        r->architecture_design = family.Build(*slower);
        Finish(problem, r->adrc()->controller, plant_zoh, steps, r);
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
    // The first ratio's design that misses is the one reported, with its
    // own ratio, speed and constraint (the later ratios overwrite them).
    if (!kept) kept = *r;
  }
  if (kept) {
    kept->evaluations = r->evaluations;
    *r = std::move(*kept);
  } else if (best) {
    // The closest design found, verified in full so that the report shows
    // its figures against the specs.
    try {
      AdrcFamily family{problem, r->pair, T, best->ratio};
      r->observer_ratio = best->ratio;
      r->speed = best->speed;
      r->architecture_design = family.Build(best->speed);
      Finish(problem, r->adrc()->controller, plant_zoh, steps, r);
      if (r->feasible) return;
    } catch (const NumericalError&) {
      DiscardDesign(r, "");
    }
  }
  r->feasible = false;
  r->reason = "no ADRC design meets the specs inside the limits: " + notes;
}

}  // namespace qlcc::design
