#include "compiler/design/tf_gain_design.h"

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
#include "compiler/lti/numerical_error.h"
#include "compiler/lti/polynomial.h"
#include "compiler/lti/state_space.h"
#include "compiler/qlc/loop_stability.h"
#include "compiler/qlc/quasilinear_loop.h"
#include "compiler/qlc/root_locus.h"
#include "compiler/qlc/trackable_domain.h"

namespace qlcc::design {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Everything the constraint predicates share, built once.
struct Context {
  const lti::TransferFunction& plant;
  const lti::TransferFunction& structure;
  const Saturation& saturation;
  const std::vector<double>& steps;
  const PerformanceSpecs& specs;
  double T;
  const TfGainDesignOptions& options;
  lti::StateSpace plant_ss{};
  lti::DiscreteStateSpace plant_zoh{};
  Prefilter prefilter{};
  qlc::AdjointBandwidth prototype{};
  SPoleRegion region{};
  RandomSignal reference_class{};
  qlc::QuasilinearLoop loop{};
  double P0 = 0.0, C0 = 0.0;  // +-inf for free integrators
  verify::VerifyOptions search_verify{};
};

double MaxAbs(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

double Crossover(const Context& ctx, double K) {
  const double nyquist = std::numbers::pi / ctx.T;
  const double w = GainCrossoverFrequency(ctx.plant, lti::Scale(ctx.structure, K),
                                          1e-4 * ctx.prefilter.wn, 0.5 * nyquist);
  return std::min(w, 0.5 * nyquist);
}

TfRealization RealizeAt(const Context& ctx, double K, double* crossover = nullptr) {
  TfRealizationOptions ro = ctx.options.realization;
  const double wc = Crossover(ctx, K);
  if (crossover != nullptr) *crossover = wc;
  if (ro.prewarp_frequency == 0.0) ro.prewarp_frequency = wc;
  return RealizeTfController(lti::Scale(ctx.structure, K), ctx.prefilter.tf, ctx.T, ctx.saturation,
                             ro);
}

bool ContinuousStable(const Context& ctx, double K) {
  return qlc::MaxRealPart(ctx.loop.char_den, ctx.loop.char_num, K) < 0.0;
}

bool Stable(const Context& ctx, double K) {
  if (!ContinuousStable(ctx, K)) return false;
  try {
    const TfRealization r = RealizeAt(ctx, K);
    return lti::IsSchur(SampledClosedLoop(ctx.plant_zoh, r.controller, 1.0).A);
  } catch (const NumericalError&) {
    return false;
  }
}

Eigen::VectorXcd SPoles(const Context& ctx, double effective_gain) {
  return lti::PolyRoots(
      lti::PolyAdd(ctx.loop.char_den, lti::PolyScale(ctx.loop.char_num, effective_gain)));
}

bool InRegion(const Context& ctx, const Eigen::VectorXcd& poles) {
  const double tol = ctx.options.region_tolerance;
  SPoleRegion slack = ctx.region;
  slack.max_real_part *= (1.0 - tol);
  slack.min_damping *= (1.0 - tol);
  for (Eigen::Index i = 0; i < poles.size(); ++i)
    if (!slack.contains(poles(i))) return false;
  return true;
}

std::vector<qlc::QuasilinearSolution> Solve(const Context& ctx, double K) {
  if (!ContinuousStable(ctx, K)) return {};
  try {
    return qlc::SolveQuasilinearGain(ctx.loop, ctx.saturation, K, ctx.options.quasilinear).solutions;
  } catch (const NumericalError&) {
    return {};
  }
}

bool RegionHolds(const Context& ctx, double K) {
  const std::vector<qlc::QuasilinearSolution> sols = Solve(ctx, K);
  if (sols.empty()) return false;
  for (const auto& s : sols)
    if (!InRegion(ctx, SPoles(ctx, K * s.N))) return false;
  return true;
}

double TruncationIndicator(const Context& ctx, double K) {
  return qlc::AmplitudeTruncationIndicator(ctx.loop, ctx.saturation, K);
}

bool TruncationHolds(const Context& ctx, double K) {
  return TruncationIndicator(ctx, K) < ctx.options.max_truncation_indicator;
}

// |1 / (1 + K C0 P0)|, 0 with a free integrator in the loop.
double StaticError(const Context& ctx, double K) {
  const double loop_dc = K * ctx.C0 * ctx.P0;
  if (std::isinf(loop_dc)) return 0.0;
  return std::abs(1.0 / (1.0 + loop_dc));
}

bool SteadyStateHolds(const Context& ctx, double K) {
  if (ctx.specs.steady_state_error && StaticError(ctx, K) > *ctx.specs.steady_state_error) {
    return false;
  }
  const double steady_gain = 1.0 / (K * ctx.C0) + ctx.P0;  // 1/(K C0) + P0
  for (double r0 : ctx.steps) {
    const double u_ss = std::isinf(steady_gain) ? 0.0 : r0 / steady_gain;
    if (!(u_ss > ctx.saturation.min && u_ss < ctx.saturation.max)) return false;
  }
  return true;
}

struct Simulated {
  bool effort = false;
  bool specs = false;
  verify::SpecMiss miss = verify::UnsimulatedSpecMiss("unstable");
};

Simulated Simulate(const Context& ctx, double K) {
  Simulated s;
  if (!Stable(ctx, K)) return s;
  try {
    const TfRealization r = RealizeAt(ctx, K);
    const verify::Verification v =
        verify::VerifyDesign(ctx.plant_ss, r.controller, ctx.steps, ctx.specs, ctx.search_verify);
    s.effort = true;
    if (ctx.search_verify.require_unsaturated) {
      for (const verify::StepRun& run : v.runs) {
        if (run.effort.saturated_fraction > 0.0 ||
            run.effort.limit_usage > 1.0 - ctx.search_verify.effort_margin) {
          s.effort = false;
        }
      }
    }
    s.specs = v.meets_specs;
    s.miss = verify::MeasureSpecMiss(v);
  } catch (const NumericalError&) {
    // A diverging simulation meets nothing.
  }
  return s;
}

// Sets of K where `holds` is true: runs of true grid points, each end refined
// by bisection in log K between the last false and the first true point.
std::vector<KInterval> IntervalsOf(const std::vector<double>& grid, const std::vector<bool>& flags,
                                   const std::function<bool(double)>& holds, int iterations) {
  auto boundary = [&](double false_k, double true_k) {
    for (int i = 0; i < iterations; ++i) {
      const double mid = std::sqrt(false_k * true_k);
      (holds(mid) ? true_k : false_k) = mid;
    }
    return true_k;
  };
  std::vector<KInterval> out;
  const size_t n = grid.size();
  for (size_t i = 0; i < n; ++i) {
    if (!flags[i] || (i > 0 && flags[i - 1])) continue;
    KInterval iv;
    iv.lower = i == 0 ? grid[0] : boundary(grid[i - 1], grid[i]);
    size_t j = i;
    while (j + 1 < n && flags[j + 1]) ++j;
    iv.upper = j + 1 == n ? grid[n - 1] : boundary(grid[j + 1], grid[j]);
    out.push_back(iv);
  }
  return out;
}

SLocusPoint LocusPoint(const Context& ctx, double K) {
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

std::string FormatK(double k) { return fmt::format("{:.6g}", k); }

// The constraint sets and the admissible intersection on the grid.
void AnalyzeGrid(const Context& ctx, TfGainDesign* d) {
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
      {"stability",
       "the linear loop (N = 1) is Hurwitz and the sampled loop with the realized controller is Schur",
       IntervalsOf(grid, stable, stable_pred, it)});
  d->constraints.push_back(
      {"admissible_region",
       fmt::format("every quasilinear solution exists and its S-poles have Re s <= {:.6g} and damping "
                   ">= {:.6g}",
                   ctx.region.max_real_part, ctx.region.min_damping),
       IntervalsOf(grid, region, region_pred, it)});
  d->constraints.push_back(
      {"truncation",
       fmt::format("I0(K) = sigma_r / (|1/(K C0) + P0| alpha) < {:.6g}", o.max_truncation_indicator),
       IntervalsOf(grid, trunc, trunc_pred, it)});
  d->constraints.push_back(
      {"steady_state_error",
       ctx.specs.steady_state_error
           ? fmt::format("|1/(1 + K C0 P0)| <= {:.6g} and every step's steady-state input inside "
                         "the limits",
                         *ctx.specs.steady_state_error)
           : std::string("every step's steady-state input inside the limits (no e_ss spec)"),
       IntervalsOf(grid, steady, steady_pred, it)});
  d->constraints.push_back(
      {"effort",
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
std::string NoAdmissibleReason(const TfGainDesign& d, std::string* emptied_at) {
  std::string s = fmt::format("no K in [{}, {}] satisfies every constraint (", FormatK(d.k_min),
                              FormatK(d.k_max));
  std::vector<KInterval> acc = d.constraints.front().intervals;
  std::string emptied;
  for (size_t i = 0; i < d.constraints.size(); ++i) {
    const TfGainConstraint& c = d.constraints[i];
    if (i > 0) {
      acc = IntersectIntervals(acc, c.intervals);
      s += "; ";
    }
    s += fmt::format("{}: {}", c.name, FormatIntervals(c.intervals));
    if (acc.empty() && emptied.empty()) emptied = c.name;
  }
  s += ")";
  if (!emptied.empty()) {
    s += fmt::format("; the intersection becomes empty at the {} constraint", emptied);
  }
  *emptied_at = emptied;
  return s;
}

Context MakeContext(const lti::TransferFunction& plant, const lti::TransferFunction& structure,
                    const Saturation& saturation, const std::vector<double>& steps,
                    const PerformanceSpecs& specs, double sample_time,
                    const TfGainDesignOptions& options) {
  assert(!steps.empty());
  if (!(sample_time > 0.0)) {
    throw NumericalError(fmt::format("tf design: the sample time must be positive, got {}", sample_time),
                         "set implementation.sample_time_s");
  }
  Context ctx{plant, structure, saturation, steps, specs, sample_time, options};
  ctx.plant_ss = lti::ToStateSpace(plant);
  ctx.plant_zoh = lti::DiscretizeZoh(ctx.plant_ss, sample_time);
  ctx.prefilter = DesignPrefilter(specs, options.prefilter);
  ctx.prototype = qlc::ComputeAdjointBandwidth(specs.overshoot_pct, specs.settling_time_s,
                                               specs.rise_time_s);
  ctx.region.max_real_part = -ctx.prototype.zeta * ctx.prototype.wn;
  ctx.region.min_damping = ctx.prototype.zeta;
  ctx.reference_class.sigma = MaxAbs(steps);
  ctx.reference_class.mean = 0.0;
  ctx.reference_class.bandwidth = ctx.prototype.omega_a;
  ctx.loop = qlc::BuildQuasilinearLoop(plant, structure, ctx.reference_class, std::nullopt);
  ctx.P0 = qlc::DcGainValue(lti::ComputeDcGain(plant));
  ctx.C0 = qlc::DcGainValue(lti::ComputeDcGain(structure));
  ctx.search_verify = options.verify;
  ctx.search_verify.keep_trajectories = false;
  ctx.search_verify.simulation.sub_steps = 2;
  ctx.search_verify.sampled_loop.frequency_points = 200;
  return ctx;
}

// Range of K: given, or around the gain that makes |K G_C G_P| = 1 at wn_d.
void SetRange(const Context& ctx, TfGainDesign* d) {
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
void Terminate(const Context& ctx, TfGainDesign* d) {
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

// Figures at the chosen K, the realization and the full verification.
void Finish(const Context& ctx, double K, TfGainDesign* d) {
  d->K = K;
  d->solutions = Solve(ctx, K);
  d->N = kNaN;
  if (!d->solutions.empty()) {
    d->N = 0.0;
    for (const auto& s : d->solutions) d->N = std::max(d->N, s.N);
    d->effective_gain = K * d->N;
    d->s_poles = SPoles(ctx, d->effective_gain);
  }
  d->truncation_indicator = TruncationIndicator(ctx, K);
  d->static_error = StaticError(ctx, K);
  d->realization = RealizeAt(ctx, K, &d->crossover_frequency);
  const lti::DiscreteStateSpace cl = SampledClosedLoop(ctx.plant_zoh, d->realization->controller, 1.0);
  d->closed_loop_poles_z = lti::Eigenvalues(cl.A);
  d->max_pole_modulus = 0.0;
  for (Eigen::Index i = 0; i < d->closed_loop_poles_z.size(); ++i) {
    d->max_pole_modulus = std::max(d->max_pole_modulus, std::abs(d->closed_loop_poles_z(i)));
  }
  try {
    d->verification = verify::VerifyDesign(ctx.plant_ss, d->realization->controller, ctx.steps,
                                           ctx.specs, ctx.options.verify);
  } catch (const NumericalError& e) {
    d->feasible = false;
    d->reason = fmt::format("the simulation of the sampled loop at K = {} failed: {}", FormatK(K),
                            e.what());
    return;
  }
  d->feasible = d->verification->meets_specs;
  if (!d->feasible) {
    std::string f;
    for (const std::string& line : d->verification->failures) f += (f.empty() ? "" : "; ") + line;
    d->reason = fmt::format("the simulated sampled loop at K = {} misses the specs: {}", FormatK(K), f);
  }
}

// The names of the constraints that do not hold at K.
std::vector<std::string> ViolatedAt(const Context& ctx, double K) {
  std::vector<std::string> v;
  const bool stable = Stable(ctx, K);
  if (!stable) v.push_back("stability");
  if (!(stable && RegionHolds(ctx, K))) v.push_back("admissible_region");
  if (!TruncationHolds(ctx, K)) v.push_back("truncation");
  if (!SteadyStateHolds(ctx, K)) v.push_back("steady_state_error");
  if (!Simulate(ctx, K).effort) v.push_back("effort");
  return v;
}

std::string FormatMiss(const verify::SpecMiss& m) {
  if (m.worst == 0.0) return "meets every spec";
  if (!std::isfinite(m.worst)) return fmt::format("{} undefined (infinite miss)", m.metric);
  return fmt::format("worst miss {} ({:.3g} % beyond its spec, step {:g}; {} check(s) failed)", m.metric,
                     100.0 * m.worst, m.step, m.failed_checks);
}

// Step 6: the stable K whose simulated loop misses the specs least, kept off
// the stability boundary by the choice margin (as the design's own choice:
// next to it the sampled loop is barely damped and the figures fragile).
// Returns false when no K is stable (nothing to simulate).
bool ChooseClosest(const Context& ctx, TfGainDesign* d) {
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
  Finish(ctx, best_k, d);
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

}  // namespace

bool SPoleRegion::contains(std::complex<double> s) const {
  const double r = std::abs(s);
  if (!(r > 0.0)) return false;
  return s.real() <= max_real_part && -s.real() / r >= min_damping;
}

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
  const Context ctx =
      MakeContext(plant, structure, saturation, steps, specs, sample_time, options);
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
    std::string emptied;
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
      for (const std::string& v : c.violated) violated += (violated.empty() ? "" : ", ") + v;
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
    if (emptied == "steady_state_error") {
      d.reason += ". The structure's gains that meet the static error are not stable: give G_C more "
                  "low-frequency gain or integral action";
    } else if (emptied == "admissible_region") {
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
  Finish(ctx, K, &d);
  if (!passing.empty() || d.feasible) return d;
  d.reason += " (no admissible K met every spec in simulation)";
  return d;
}

TfGainDesign AnalyzeFixedController(const lti::TransferFunction& plant,
                                    const lti::TransferFunction& controller,
                                    const Saturation& saturation, const std::vector<double>& steps,
                                    const PerformanceSpecs& specs, double sample_time,
                                    const TfGainDesignOptions& options) {
  const Context ctx =
      MakeContext(plant, controller, saturation, steps, specs, sample_time, options);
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
                                    c.name, c.meaning, FormatIntervals(c.intervals)));
    }
  }
  Finish(ctx, 1.0, &d);
  return d;
}

}  // namespace qlcc::design
