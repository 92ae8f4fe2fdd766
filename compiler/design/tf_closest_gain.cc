#include "compiler/design/tf_gain_context.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace qlcc::design {
namespace {

// The names of the constraints that do not hold at K.
std::vector<Constraint> ViolatedAt(const TfGainContext& ctx, double K) {
  std::vector<Constraint> v;
  const bool stable = Stable(ctx, K);
  if (!stable) v.push_back(Constraint::kStability);
  if (!(stable && RegionHolds(ctx, K))) v.push_back(Constraint::kAdmissibleRegion);
  if (!TruncationHolds(ctx, K)) v.push_back(Constraint::kTruncation);
  if (!SteadyStateHolds(ctx, K)) v.push_back(Constraint::kSteadyStateError);
  if (!Simulate(ctx, K).effort) v.push_back(Constraint::kEffort);
  return v;
}


}  // namespace

// Step 6: the stable K whose simulated loop misses the specs least, kept off
// the stability boundary by the choice margin (as the design's own choice:
// next to it the sampled loop is barely damped and the figures fragile).
// Returns false when no K is stable (nothing to simulate).
bool ChooseClosest(const TfGainContext& ctx, TfGainDesign* d) {
  const double m = ctx.options.choice_margin;
  // The stability set shrunk by the margin at each end that is a real
  // boundary (not the end of the searched range); an interval narrower than
  // the margins shrinks to its geometric middle.
  std::vector<KInterval> allowed;
  for (const KInterval& iv : d->constraints.front().intervals) {
    KInterval a{iv.lower > d->k_min ? iv.lower * m : iv.lower, iv.upper < d->k_max ? iv.upper / m : iv.upper};
    if (a.lower > a.upper) a.lower = a.upper = std::sqrt(iv.lower * iv.upper);
    allowed.push_back(a);
  }
  if (allowed.empty()) return false;
  const auto within = [&](double k) -> const KInterval* {
    for (const KInterval& a : allowed)
      if (a.contains(k)) return &a;
    return nullptr;
  };
  // Candidates: the simulated grid points inside, and every allowed end.
  std::vector<double> candidates;
  for (const SLocusPoint& p : d->locus)
    if (!std::isnan(p.spec_miss) && within(p.K)) candidates.push_back(p.K);
  for (const KInterval& a : allowed) {
    candidates.push_back(a.lower);
    candidates.push_back(a.upper);
  }
  std::sort(candidates.begin(), candidates.end());
  candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
  double best_k = 0.0;
  verify::SpecMiss best_miss = verify::UnsimulatedSpecMiss("none");
  size_t best_i = 0;
  for (size_t i = 0; i < candidates.size(); ++i) {
    const verify::SpecMiss miss = Simulate(ctx, candidates[i]).miss;
    if (best_k == 0.0 || verify::Less(miss, best_miss)) {
      best_k = candidates[i];
      best_miss = miss;
      best_i = i;
    }
  }
  // Golden-section search in log K between the best candidate's neighbours
  // (inside its allowed interval); the best evaluated point is kept (the
  // miss need not be unimodal: the settling time jumps where a peak leaves
  // the 2 % band).
  const KInterval& home = *within(best_k);
  const double lo_k = std::max(home.lower, best_i > 0 ? candidates[best_i - 1] : best_k);
  const double hi_k = std::min(home.upper, best_i + 1 < candidates.size() ? candidates[best_i + 1] : best_k);
  double a = std::log(lo_k), b = std::log(hi_k);
  const double g = (std::sqrt(5.0) - 1.0) / 2.0;
  auto eval = [&](double log_k) {
    const double k = std::exp(log_k);
    const verify::SpecMiss miss = Simulate(ctx, k).miss;
    if (verify::Less(miss, best_miss)) {
      best_miss = miss;
      best_k = k;
    }
    return miss;
  };
  if (b > a) {
    double x1 = b - g * (b - a), x2 = a + g * (b - a);
    verify::SpecMiss f1 = eval(x1), f2 = eval(x2);
    for (int it = 2; it < ctx.options.closest_refine_evaluations; ++it) {
      if (verify::Less(f1, f2)) {
        b = x2;
        x2 = x1;
        f2 = f1;
        x1 = b - g * (b - a);
        f1 = eval(x1);
      } else {
        a = x1;
        x1 = x2;
        f1 = f2;
        x2 = a + g * (b - a);
        f2 = eval(x2);
      }
    }
  }
  std::string allowed_text = FormatIntervals(allowed);
  std::string rule = fmt::format(
      "no K is admissible, so the closest gain is reported: the stable K whose simulated saturated "
      "sampled loop misses the specs least (the smallest worst relative miss (value - spec) / spec over "
      "every check of every step, ties by the sum), among K in {} (the stability set {} kept off its "
      "boundaries by the choice margin {:.6g}), from the simulated grid points and those ends, refined "
      "by golden-section search in log K on [{}, {}]",
      allowed_text, FormatIntervals(d->constraints.front().intervals), m, FormatK(lo_k), FormatK(hi_k));
  FinishAt(ctx, best_k, d);
  TfClosestGain c;
  c.K = best_k;
  c.miss = d->verification ? verify::MeasureSpecMiss(*d->verification)
                           : verify::UnsimulatedSpecMiss("simulation failed");
  c.simulation_meets_specs = d->verification && d->verification->meets_specs;
  c.search_miss = best_miss;
  c.violated = ViolatedAt(ctx, best_k);
  c.rule = std::move(rule);
  d->choice = c.rule;
  d->closest = std::move(c);
  return true;
}

std::string FormatMiss(const verify::SpecMiss& m) {
  if (m.worst == 0.0) return "meets every spec";
  if (!std::isfinite(m.worst)) return fmt::format("{} undefined (infinite miss)", verify::WorstMissName(m));
  return fmt::format("worst miss {} ({:.3g} % beyond its spec, step {:g}; {} check(s) failed)", verify::WorstMissName(m),
                     100.0 * m.worst, m.step, m.failed_checks);
}

}  // namespace qlcc::design
