// The PID architecture's tuning (pid_design.h): kp, Ti, Td and the set-point
// weight b tuned on the simulated saturated sampled loop itself, the same
// runs the judge accepts a design by (architecture_search.h).
//
//   1. Starts by the frequency response: for both feedback signs, crossover
//      frequencies wc of 1/2, 1, 2 and 4 times the specs' wn and phase
//      margins of 60 and 45 degrees, the PID (Ti = 4 Td) or PI whose loop
//      C P crosses |L| = 1 at wc with that margin: the controller phase phi = -180 + PM - arg P(j wc)
//      must lie within (-80, 80) degrees; kp = cos(phi) / |P(j wc)|, and
//      w Td = x with x - 1/(4x) = tan(phi) (PID), or w Ti = -1/tan(phi) (PI,
//      phi < 0).
//   2. Each start scored by a continuous cost of its simulated loop: the
//      worst settling (or rise) time over the spec, plus penalties for the
//      overshoot, steady-state error and effort beyond their bounds (the
//      specs tightened by the judge's slack); a run that diverges costs more
//      than any stable loop, an unstable sampled loop more still.
//   3. Nelder-Mead in (log kp, log Ti, log Td, b) from the best starts, then
//      the judge's verdict on the best point.
#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>

#include <fmt/format.h>

#include "compiler/design/architecture_search.h"
#include "compiler/design/sampled_plant.h"
#include "compiler/design/pid_design.h"
#include "compiler/design/sampled_closed_loop.h"
#include "compiler/design/servo_design.h"
#include "compiler/lti/eigenvalues.h"
#include "compiler/lti/numerical_error.h"

namespace qlcc::design {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
// The controller phase a PID start may supply (degrees either side of 0).
constexpr double kMaxControllerPhaseDeg = 80.0;
// Crossover frequencies (times the specs' wn) and phase margins of the starts.
constexpr double kCrossoverFactors[] = {0.5, 1.0, 2.0, 4.0};
constexpr double kPhaseMarginsDeg[] = {60.0, 45.0};
// Nelder-Mead: from this many of the best starts, at most this many
// evaluations each, initial simplex steps in log kp, log Ti, log Td and b.
constexpr int kRefinedStarts = 2;
constexpr int kNelderMeadEvaluations = 80;
constexpr double kSimplexLogStep = 0.5;
constexpr double kSimplexWeightStep = 0.25;
// Costs: an unstable loop, a diverging or non-finite run; the weight of a
// penalty per unit of relative excess.
// In that order: an unstable loop costs more than a diverging run, which
// costs more than any stable loop (whose cost is capped below both).
constexpr double kUnstableCost = 1e9;
constexpr double kDivergedCost = 1e8;
constexpr double kMaxStableCost = 1e7;
constexpr double kPenaltyWeight = 10.0;
// The logarithms of kp, Ti and Td stay within +-kMaxLog (1e-30 to 1e30).
constexpr double kMaxLog = 69.0;

// The tuned parameters as the simplex sees them.
struct PidPoint {
  double log_kp, log_ti, log_td, b;
  double sign = 1.0;  // not tuned: fixed by the start
};

PidGains ToGains(const PidPoint& p, double T) {
  // The simplex moves freely in the logarithms: kept where exp() is a
  // positive finite number.
  const auto positive = [](double log_value) { return std::exp(std::clamp(log_value, -kMaxLog, kMaxLog)); };
  PidGains g;
  g.sign = p.sign;
  g.kp = positive(p.log_kp);
  g.ti = positive(p.log_ti);
  g.td = positive(p.log_td);
  g.b = std::clamp(p.b, 0.0, 1.0);
  g.tt = PidTrackingTime(g.ti, g.td, T);
  return g;
}

class PidTuning {
 public:
  // The judge's runs, options and specs: the cost is measured on what the
  // judge accepts by.
  PidTuning(const Problem& problem, const lti::DiscreteStateSpace& plant_zoh, const Judge& judge)
      : problem_(problem),
        plant_zoh_(plant_zoh),
        T_(problem.spec.implementation->sample_time_s),
        options_(judge.options()),
        ladder_(judge.steps()),
        specs_(judge.specs()) {
    try {
      rest_u_per_y_ = SampledRestPointPerUnitOutput(plant_zoh).u;
    } catch (const NumericalError&) {
      rest_u_per_y_ = 0.0;
    }
  }

  DiscreteController Build(const PidPoint& p) const {
    return RealizePid(ToGains(p, T_), T_, problem_.spec.saturation, rest_u_per_y_);
  }

  double Cost(const PidPoint& p) {
    ++evaluations_;
    const DiscreteController c = Build(p);
    const Eigen::VectorXcd poles = lti::Eigenvalues(SampledClosedLoop(plant_zoh_, c, 1.0).A);
    const double rho = poles.size() ? poles.cwiseAbs().maxCoeff() : 0.0;
    if (!(rho < 1.0)) return kUnstableCost + (std::isfinite(rho) ? rho : 0.0);
    verify::Verification v;
    try {
      v = verify::VerifyDesign(problem_.plant_ss, c, ladder_, specs_, options_);
    } catch (const NumericalError&) {
      return kDivergedCost;
    }
    const PerformanceSpecs& s = specs_;
    double time = 0.0, penalty = 0.0;
    for (const verify::StepRun& run : v.runs) {
      const verify::StepResponseMetrics& m = run.response;
      const double t = s.settling_time_s ? m.settling_time_s / *s.settling_time_s
                                         : (s.rise_time_s ? m.rise_time_s / *s.rise_time_s : 0.0);
      if (!std::isfinite(t)) return kDivergedCost;
      time = std::max(time, t);
      if (s.overshoot_pct)
        penalty += std::max(0.0, m.overshoot_pct - *s.overshoot_pct) / std::max(*s.overshoot_pct, 1.0);
      if (s.steady_state_error && *s.steady_state_error > 0.0)
        penalty += std::max(0.0, m.steady_state_error / *s.steady_state_error - 1.0);
      if (options_.require_unsaturated && run.kind == verify::StepRun::Kind::kStep) {
        penalty += std::max(0.0, run.effort.limit_usage - (1.0 - options_.effort_margin));
        penalty += run.effort.saturated_fraction;
      }
    }
    // The load step runs: each bound's excess, relative to the bound, and
    // their effort as the steps'.
    const DisturbanceSpecs& ds = s.disturbance;
    for (const verify::LoadStepRun& run : v.load_steps) {
      if (!std::isfinite(run.peak_deviation) || (ds.recovery_time_s && !std::isfinite(run.recovery_time_s)))
        return kDivergedCost;
      if (ds.peak_deviation) penalty += std::max(0.0, run.peak_deviation / *ds.peak_deviation - 1.0);
      if (ds.recovery_time_s) penalty += std::max(0.0, run.recovery_time_s / *ds.recovery_time_s - 1.0);
      if (options_.require_unsaturated) {
        penalty += std::max(0.0, run.effort.limit_usage - (1.0 - options_.effort_margin));
        penalty += run.effort.saturated_fraction;
      }
    }
    const double cost = time + kPenaltyWeight * penalty;
    return std::isfinite(cost) ? std::min(cost, kMaxStableCost) : kDivergedCost;
  }

  int evaluations() const { return evaluations_; }

 private:
  const Problem& problem_;
  const lti::DiscreteStateSpace& plant_zoh_;
  double T_;
  verify::VerifyOptions options_;
  std::vector<double> ladder_;
  PerformanceSpecs specs_;
  double rest_u_per_y_ = 0.0;
  int evaluations_ = 0;
};

// Step 1's starts.
std::vector<PidPoint> FrequencyResponseStarts(const Problem& problem, double wn) {
  std::vector<PidPoint> starts;
  for (double sign : {1.0, -1.0})
    for (double factor : kCrossoverFactors) {
      const double w = factor * wn;
      const std::complex<double> p = sign * lti::Evaluate(problem.plant_tf, {0.0, w});
      if (!(std::abs(p) > 0.0) || !std::isfinite(std::abs(p))) continue;
      for (double pm : kPhaseMarginsDeg) {
        double phi = (-180.0 + pm) * kDeg - std::arg(p);
        phi = std::remainder(phi, 2.0 * std::numbers::pi);
        if (std::abs(phi) >= kMaxControllerPhaseDeg * kDeg) continue;
        const double kp = std::cos(phi) / std::abs(p);
        const double t = std::tan(phi);
        const double x = 0.5 * (t + std::sqrt(t * t + 1.0));  // x - 1/(4x) = t
        const double td = x / w;
        starts.push_back({std::log(kp), std::log(4.0 * td), std::log(td), 1.0, sign});
        if (phi < 0.0) {
          // The PI with the same crossover: Td negligible (a hundredth of Ti).
          const double ti = -1.0 / (w * t);
          starts.push_back({std::log(kp), std::log(ti), std::log(1e-2 * ti), 1.0, sign});
        }
      }
    }
  return starts;
}

// Nelder-Mead (reflection 1, expansion 2, contraction 1/2, shrink 1/2) from
// `start`, at most `budget` evaluations.
std::pair<PidPoint, double> NelderMead(PidTuning& tuning, const PidPoint& start, double start_cost, int budget) {
  using V = std::array<double, 4>;
  const auto to_v = [](const PidPoint& p) { return V{p.log_kp, p.log_ti, p.log_td, p.b}; };
  const auto to_p = [&](const V& v) { return PidPoint{v[0], v[1], v[2], v[3], start.sign}; };
  std::vector<std::pair<V, double>> simplex = {{to_v(start), start_cost}};
  const double steps[4] = {kSimplexLogStep, kSimplexLogStep, kSimplexLogStep, -kSimplexWeightStep};
  int used = 0;
  const auto cost = [&](const V& v) {
    ++used;
    return tuning.Cost(to_p(v));
  };
  for (int i = 0; i < 4; ++i) {
    V v = to_v(start);
    v[i] += steps[i];
    simplex.emplace_back(v, cost(v));
  }
  const auto order = [&] {
    std::stable_sort(simplex.begin(), simplex.end(), [](const auto& a, const auto& b) { return a.second < b.second; });
  };
  while (used < budget) {
    order();
    V centroid{};
    for (int i = 0; i < 4; ++i)
      for (int k = 0; k < 4; ++k) centroid[k] += simplex[i].first[k] / 4.0;
    const V& worst = simplex[4].first;
    const auto along = [&](double t) {
      V v;
      for (int k = 0; k < 4; ++k) v[k] = centroid[k] + t * (worst[k] - centroid[k]);
      return v;
    };
    const V reflected = along(-1.0);
    const double fr = cost(reflected);
    if (fr < simplex[0].second) {
      const V expanded = along(-2.0);
      const double fe = cost(expanded);
      simplex[4] = fe < fr ? std::make_pair(expanded, fe) : std::make_pair(reflected, fr);
    } else if (fr < simplex[3].second) {
      simplex[4] = {reflected, fr};
    } else {
      const V contracted = along(0.5);
      const double fc = cost(contracted);
      if (fc < simplex[4].second) {
        simplex[4] = {contracted, fc};
      } else {
        for (int i = 1; i < 5; ++i) {
          for (int k = 0; k < 4; ++k) simplex[i].first[k] = 0.5 * (simplex[0].first[k] + simplex[i].first[k]);
          simplex[i].second = cost(simplex[i].first);
        }
      }
    }
  }
  order();
  return {to_p(simplex[0].first), simplex[0].second};
}

}  // namespace

void DesignPidArchitecture(const Problem& problem, const DesignOptions& /*options*/, const std::vector<double>& steps,
                           DesignResult* r) {
  const double T = problem.spec.implementation->sample_time_s;
  const lti::DiscreteStateSpace plant_zoh = SampledPlant(problem, T);
  r->speed_meaning = "PID tuned on the simulated loop (speed: kp)";
  const Judge judge(problem, plant_zoh, r->reference_class);
  PidTuning tuning(problem, plant_zoh, judge);
  std::vector<std::pair<PidPoint, double>> scored;
  for (const PidPoint& p : FrequencyResponseStarts(problem, r->pair.wn)) scored.emplace_back(p, tuning.Cost(p));
  if (scored.empty()) {
    r->reason = "no PID start: the plant's phase near the specs' bandwidth is beyond what a PID supplies";
    return;
  }
  std::stable_sort(scored.begin(), scored.end(), [](const auto& a, const auto& b) { return a.second < b.second; });
  std::pair<PidPoint, double> best = scored.front();
  for (int i = 0; i < kRefinedStarts && i < static_cast<int>(scored.size()); ++i) {
    const auto refined = NelderMead(tuning, scored[i].first, scored[i].second, kNelderMeadEvaluations);
    if (refined.second < best.second) best = refined;
  }
  const PidGains gains = ToGains(best.first, T);
  const DiscreteController c = tuning.Build(best.first);
  const SpeedCandidate verdict = judge(c);
  r->evaluations = tuning.evaluations() + 1;
  r->speed = gains.kp;
  r->limiting_constraint =
      verdict.admissible ? "the tuning's optimum (shortest settling time inside the specs)" : verdict.Describe();
  r->architecture_design = PidDesign{gains, c};
  Finish(problem, c, plant_zoh, steps, r);
  if (r->feasible) return;
  const std::string missed = Failures(*r->verification);
  if (missed.empty()) {
    // The simulated loop meets the specs; Finish rejected it for n_min.
    r->reason = "no PID tuning meets every spec inside the limits: " + r->reason;
  } else if (verdict.admissible) {
    r->reason = fmt::format("no PID tuning meets every spec inside the limits (the best found misses: {})", missed);
  } else {
    r->reason = fmt::format("no PID tuning meets every spec inside the limits (the best found misses: {}; {})",
                            verdict.Describe(), missed);
  }
}

}  // namespace qlcc::design
