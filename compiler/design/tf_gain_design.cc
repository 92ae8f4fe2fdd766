#include "compiler/design/tf_gain_design.h"

#include "compiler/design/tf_gain_context.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <optional>

#include <fmt/format.h>

#include "compiler/design/sampled_closed_loop.h"
#include "compiler/lti/discretize.h"
#include "compiler/lti/eigenvalues.h"
#include "compiler/lti/non_finite.h"
#include "compiler/lti/numerical_error.h"
#include "compiler/lti/polynomial.h"
#include "compiler/lti/state_space.h"
#include "compiler/qlc/loop_stability.h"
#include "compiler/qlc/quasilinear_loop.h"
#include "compiler/qlc/root_locus.h"
#include "compiler/qlc/trackable_domain.h"

namespace qlcc::design {
namespace {

SLocusPoint LocusPoint(const TfGainContext& ctx, double K) {
  SLocusPoint p;
  p.K = K;
  p.stable = ContinuousStable(ctx, K);
  const std::vector<qlc::QuasilinearSolution> sols = Solve(ctx, K);
  for (const auto& s : sols) p.N.push_back(s.N);
  if (!sols.empty()) {
    const double n_max = *std::max_element(p.N.begin(), p.N.end());
    p.effective_gain = K * n_max;
    p.s_poles = SPoles(ctx, p.effective_gain);
    p.in_region = true;
    for (const auto& s : sols)
      if (!InRegion(ctx, SPoles(ctx, K * s.N))) p.in_region = false;
  }
  p.truncation_indicator = TruncationIndicator(ctx, K);
  p.static_error = StaticError(ctx, K);
  return p;
}

// The constraint sets and the admissible intersection on the grid.
void AnalyzeGrid(const TfGainContext& ctx, TfGainDesign* d) {
  const TfGainDesignOptions& o = ctx.options;
  std::vector<double> grid;
  const int decades_points =
      std::max(2, static_cast<int>(std::ceil(std::log10(d->k_max / d->k_min) * o.points_per_decade)));
  for (int i = 0; i <= decades_points; ++i) {
    grid.push_back(d->k_min * std::pow(d->k_max / d->k_min, static_cast<double>(i) / decades_points));
  }
  const size_t n = grid.size();
  std::vector<bool> stable(n), region(n), trunc(n), steady(n), effort(n), specs(n);
  for (size_t i = 0; i < n; ++i) {
    const double K = grid[i];
    d->locus.push_back(LocusPoint(ctx, K));
    stable[i] = Stable(ctx, K);
    region[i] = stable[i] && d->locus.back().in_region;
    trunc[i] = TruncationHolds(ctx, K);
    steady[i] = SteadyStateHolds(ctx, K);
    const Simulated s = stable[i] ? Simulate(ctx, K) : Simulated{};
    effort[i] = s.effort;
    specs[i] = s.specs;
    if (stable[i]) d->locus.back().spec_miss = s.miss.worst;
  }
  auto stable_pred = [&](double K) { return Stable(ctx, K); };
  auto region_pred = [&](double K) { return Stable(ctx, K) && RegionHolds(ctx, K); };
  auto trunc_pred = [&](double K) { return TruncationHolds(ctx, K); };
  auto steady_pred = [&](double K) { return SteadyStateHolds(ctx, K); };
  auto effort_pred = [&](double K) { return Simulate(ctx, K).effort; };
  auto specs_pred = [&](double K) { return Simulate(ctx, K).specs; };
  const int it = o.refine_iterations, its = o.refine_iterations_simulated;
  d->constraints.push_back(
      {Constraint::kStability,
       "the linear loop (N = 1) is Hurwitz and the sampled loop with the realized controller is Schur",
       IntervalsOf(grid, stable, stable_pred, it)});
  d->constraints.push_back(
      {Constraint::kAdmissibleRegion,
       fmt::format("every quasilinear solution exists and its S-poles have Re s <= {:.6g} and damping "
                   ">= {:.6g}",
                   ctx.region.max_real_part, ctx.region.min_damping),
       IntervalsOf(grid, region, region_pred, it)});
  d->constraints.push_back(
      {Constraint::kTruncation,
       fmt::format("I0(K) = sigma_r / (|1/(K C0) + P0| alpha) < {:.6g}", o.max_truncation_indicator),
       IntervalsOf(grid, trunc, trunc_pred, it)});
  d->constraints.push_back(
      {Constraint::kSteadyStateError,
       ctx.specs.steady_state_error
           ? fmt::format("|1/(1 + K C0 P0)| <= {:.6g} and every step's steady-state input inside "
                         "the limits",
                         *ctx.specs.steady_state_error)
           : std::string("every step's steady-state input inside the limits (no e_ss spec)"),
       IntervalsOf(grid, steady, steady_pred, it)});
  d->constraints.push_back(
      {Constraint::kEffort,
       ctx.search_verify.require_unsaturated
           ? fmt::format("in the simulated sampled loop u stays inside the limits with margin {:.6g}",
                         ctx.search_verify.effort_margin)
           : std::string("saturation accepted (intent boost): the simulated loop is stable"),
       IntervalsOf(grid, effort, effort_pred, its)});
  d->admissible = d->constraints.front().intervals;
  for (size_t i = 1; i < d->constraints.size(); ++i) {
    d->admissible = IntersectIntervals(d->admissible, d->constraints[i].intervals);
  }
  d->meets_specs = IntervalsOf(grid, specs, specs_pred, its);
}

// The failing reason: each constraint's set and where the intersection empties.
std::string NoAdmissibleReason(const TfGainDesign& d, std::optional<Constraint>* emptied_at) {
  std::string s = fmt::format("no K in [{}, {}] satisfies every constraint (", FormatK(d.k_min),
                              FormatK(d.k_max));
  std::vector<KInterval> acc = d.constraints.front().intervals;
  std::optional<Constraint> emptied;
  for (size_t i = 0; i < d.constraints.size(); ++i) {
    const TfGainConstraint& c = d.constraints[i];
    if (i > 0) {
      acc = IntersectIntervals(acc, c.intervals);
      s += "; ";
    }
    s += fmt::format("{}: {}", c.name(), FormatIntervals(c.intervals));
    if (acc.empty() && !emptied) emptied = c.constraint;
  }
  s += ")";
  if (emptied) {
    s += fmt::format("; the intersection becomes empty at the {} constraint", ConstraintKeyword(*emptied));
  }
  *emptied_at = emptied;
  return s;
}

// Range of K: given, or around the gain that makes |K G_C G_P| = 1 at wn_d.
void SetRange(const TfGainContext& ctx, TfGainDesign* d) {
  const std::complex<double> s(0.0, ctx.prefilter.wn);
  const double loop = std::abs(lti::Evaluate(ctx.structure, s) * lti::Evaluate(ctx.plant, s));
  const double k_ref = loop > 0.0 && std::isfinite(loop) ? 1.0 / loop : 1.0;
  d->k_min = ctx.options.k_min > 0.0 ? ctx.options.k_min : 1e-3 * k_ref;
  d->k_max = ctx.options.k_max > 0.0 ? ctx.options.k_max : 1e4 * k_ref;
  if (!(d->k_max > d->k_min)) {
    throw NumericalError(fmt::format("tf design: empty gain range [{}, {}]", d->k_min, d->k_max));
  }
}

std::string FormatPoles(const Eigen::VectorXcd& p) {
  std::string s;
  for (Eigen::Index i = 0; i < p.size(); ++i) s += (i ? ", " : "") + lti::FormatEigenvalue(p(i));
  return s;
}

// Termination gain of the symmetric zero-mean S-root locus (qlc/root_locus.h).
void Terminate(const TfGainContext& ctx, TfGainDesign* d) {
  d->termination_gain = kNaN;
  if (!ctx.saturation.symmetric()) return;
  try {
    const std::vector<double> roots =
        qlc::TerminationGains(ctx.loop, ctx.saturation, d->k_max);
    d->termination_gain =
        roots.empty() ? std::numeric_limits<double>::infinity() : roots.front();
    if (!roots.empty()) d->termination_poles = SPoles(ctx, roots.front());
  } catch (const NumericalError& e) {
    // Left NaN: the report says it was not computed, and why.
    d->notes.push_back(std::string("termination gain not computed: ") + e.what());
  }
}

}  // namespace

std::vector<KInterval> IntersectIntervals(const std::vector<KInterval>& a,
                                          const std::vector<KInterval>& b) {
  std::vector<KInterval> out;
  size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    const double lo = std::max(a[i].lower, b[j].lower);
    const double hi = std::min(a[i].upper, b[j].upper);
    if (lo <= hi) out.push_back({lo, hi});
    (a[i].upper < b[j].upper ? i : j)++;
  }
  return out;
}

std::string FormatIntervals(const std::vector<KInterval>& intervals) {
  if (intervals.empty()) return "none";
  std::string s;
  for (const KInterval& i : intervals) {
    s += fmt::format("{}[{}, {}]", s.empty() ? "" : " U ", FormatK(i.lower), FormatK(i.upper));
  }
  return s;
}

TfGainDesign DesignTfGain(const lti::TransferFunction& plant, const lti::TransferFunction& structure,
                          const Saturation& saturation, const std::vector<double>& steps,
                          const PerformanceSpecs& specs, double sample_time,
                          const TfGainDesignOptions& options) {
  const TfGainContext ctx =
      MakeTfGainContext(plant, structure, saturation, steps, specs, sample_time, options);
  TfGainDesign d;
  d.prefilter = ctx.prefilter;
  d.prototype = ctx.prototype;
  d.region = ctx.region;
  d.reference_class = ctx.reference_class;
  SetRange(ctx, &d);
  AnalyzeGrid(ctx, &d);
  Terminate(ctx, &d);
  if (d.admissible.empty()) {
    d.feasible = false;
    std::optional<Constraint> emptied;
    d.reason = NoAdmissibleReason(d, &emptied);
    if (std::isfinite(d.termination_gain) && d.termination_poles.size() > 0 &&
        !InRegion(ctx, d.termination_poles)) {
      d.reason += fmt::format(
          "; the S-root locus terminates at the effective gain K_e* = {} with S-poles {} outside the "
          "admissible region (Re s <= {:.6g}, damping >= {:.6g})",
          FormatK(d.termination_gain), FormatPoles(d.termination_poles), ctx.region.max_real_part,
          ctx.region.min_damping);
    }
    const std::string no_admissible = d.reason;
    if (ChooseClosest(ctx, &d)) {
      const TfClosestGain& c = *d.closest;
      std::string violated;
      for (Constraint v : c.violated) violated += (violated.empty() ? "" : ", ") + std::string(ConstraintKeyword(v));
      d.reason = fmt::format(
          "{}. The closest gain K = {} (violating {}) was simulated in the saturated sampled loop: {}{}",
          no_admissible, FormatK(c.K), violated.empty() ? "none" : violated,
          FormatMiss(c.miss),
          c.simulation_meets_specs
              ? " in this simulation, but it is not admissible, so no design is claimed"
              : "");
      if (d.verification && !d.verification->failures.empty()) {
        std::string f;
        for (const std::string& line : d.verification->failures) f += (f.empty() ? "" : "; ") + line;
        d.reason += " (" + f + ")";
      }
    }
    // What to change, by the constraint that emptied the intersection.
    if (emptied == Constraint::kSteadyStateError) {
      d.reason += ". The structure's gains that meet the static error are not stable: give G_C more "
                  "low-frequency gain or integral action";
    } else if (emptied == Constraint::kAdmissibleRegion) {
      d.reason += ". The S-poles never enter the region of the transient specs with this structure: relax "
                  "those specs, widen the limits, or change G_C's zeros and poles";
    }
    d.feasible = false;
    return d;
  }
  // Prefer admissible gains where the simulation meets every spec.
  const std::vector<KInterval> passing = IntersectIntervals(d.admissible, d.meets_specs);
  const std::vector<KInterval>& pool = passing.empty() ? d.admissible : passing;
  const KInterval best = *std::max_element(
      pool.begin(), pool.end(), [](const KInterval& a, const KInterval& b) { return a.upper < b.upper; });
  // upper / margin, unless that is within the margin of the lower end: then
  // the geometric middle (equal margins to both ends).
  const double m = options.choice_margin;
  double K = best.upper / m;
  if (K < best.lower * m) K = std::sqrt(best.lower * best.upper);
  // Every constraint must hold at the chosen K itself (the sets were refined
  // one by one); otherwise the geometric middle of the interval.
  auto all_hold = [&](double k) {
    return Stable(ctx, k) && RegionHolds(ctx, k) && TruncationHolds(ctx, k) &&
           SteadyStateHolds(ctx, k) && Simulate(ctx, k).effort;
  };
  std::string rule = fmt::format(
      "the largest admissible K{} divided by the margin {:.6g} (the interval's geometric middle "
      "when that comes within the margin of its lower end {}): the pre-filter shapes the response, so the fastest loop the constraints allow tracks "
      "r_f with the least lag and the smallest static error; the margin keeps K away from the "
      "constraint that bounds it",
      passing.empty() ? "" : " whose simulated loop meets every spec", options.choice_margin,
      FormatK(best.lower));
  if (!all_hold(K)) {
    K = std::sqrt(best.lower * best.upper);
    rule += "; the constraints did not all hold there, so the interval's geometric middle is used";
  }
  if (best.upper >= d.k_max) {
    rule += fmt::format(" (the admissible interval reaches the end of the searched range {})",
                        FormatK(d.k_max));
  }
  d.choice = rule;
  FinishAt(ctx, K, &d);
  if (!passing.empty() || d.feasible) return d;
  d.reason += " (no admissible K met every spec in simulation)";
  return d;
}

TfGainDesign AnalyzeFixedController(const lti::TransferFunction& plant,
                                    const lti::TransferFunction& controller,
                                    const Saturation& saturation, const std::vector<double>& steps,
                                    const PerformanceSpecs& specs, double sample_time,
                                    const TfGainDesignOptions& options) {
  const TfGainContext ctx =
      MakeTfGainContext(plant, controller, saturation, steps, specs, sample_time, options);
  TfGainDesign d;
  d.gain_designed = false;
  d.prefilter = ctx.prefilter;
  d.prototype = ctx.prototype;
  d.region = ctx.region;
  d.reference_class = ctx.reference_class;
  SetRange(ctx, &d);
  // The given controller is K = 1: keep it inside the analysed range.
  d.k_min = std::min(d.k_min, 0.1);
  d.k_max = std::max(d.k_max, 10.0);
  AnalyzeGrid(ctx, &d);
  Terminate(ctx, &d);
  d.choice = "fixed: the given controller (K = 1), no gain design";
  for (const TfGainConstraint& c : d.constraints) {
    if (!c.holds_at(1.0)) {
      d.notes.push_back(fmt::format("the {} constraint does not hold at K = 1 ({}; it holds for K in {})",
                                    c.name(), c.meaning, FormatIntervals(c.intervals)));
    }
  }
  FinishAt(ctx, 1.0, &d);
  return d;
}

}  // namespace qlcc::design
