#include "compiler/design/tf_gain_design.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>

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
std::string NoAdmissibleReason(const TfGainDesign& d) {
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
    d.reason = NoAdmissibleReason(d);
    if (std::isfinite(d.termination_gain) && d.termination_poles.size() > 0 &&
        !InRegion(ctx, d.termination_poles)) {
      d.reason += fmt::format(
          "; the S-root locus terminates at the effective gain K_e* = {} with S-poles {} outside the "
          "admissible region (Re s <= {:.6g}, damping >= {:.6g})",
          FormatK(d.termination_gain), FormatPoles(d.termination_poles), ctx.region.max_real_part,
          ctx.region.min_damping);
    }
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

namespace {

nlohmann::json Num(double x) {
  if (!std::isfinite(x)) return nullptr;
  return x;
}

nlohmann::json ComplexList(const Eigen::VectorXcd& v) {
  nlohmann::json a = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back({Num(v(i).real()), Num(v(i).imag())});
  return a;
}

nlohmann::json RealList(const Eigen::VectorXd& v) {
  nlohmann::json a = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(Num(v(i)));
  return a;
}

nlohmann::json IntervalList(const std::vector<KInterval>& v) {
  nlohmann::json a = nlohmann::json::array();
  for (const KInterval& i : v) a.push_back({Num(i.lower), Num(i.upper)});
  return a;
}

nlohmann::json SosJson(const SosCascade& sos) {
  nlohmann::json sections = nlohmann::json::array();
  for (const SecondOrderSection& s : sos.sections) {
    sections.push_back({Num(s.b0), Num(s.b1), Num(s.b2), Num(s.a1), Num(s.a2)});
  }
  return {{"gain", Num(sos.gain)}, {"sections", sections}, {"layout", "b0 b1 b2 a1 a2"}};
}

}  // namespace

nlohmann::json ToJson(const TfGainDesign& d) {
  nlohmann::json j;
  j["feasible"] = d.feasible;
  j["reason"] = d.reason;
  j["notes"] = d.notes;
  j["gain_designed"] = d.gain_designed;
  j["K"] = Num(d.K);
  j["choice"] = d.choice;
  j["prototype"] = {{"zeta", Num(d.prototype.zeta)},
                    {"wn", Num(d.prototype.wn)},
                    {"omega_a", Num(d.prototype.omega_a)},
                    {"binding", d.prototype.binding}};
  j["prefilter"] = {{"zeta", Num(d.prefilter.zeta)},
                    {"wn", Num(d.prefilter.wn)},
                    {"num", RealList(d.prefilter.tf.num)},
                    {"den", RealList(d.prefilter.tf.den)},
                    {"omega_a", Num(d.prefilter.omega_a)},
                    {"overshoot_pct", Num(d.prefilter.overshoot_pct)},
                    {"settling_time_s", Num(d.prefilter.settling_time_s)},
                    {"rise_time_s", Num(d.prefilter.rise_time_s)},
                    {"binding", d.prefilter.binding}};
  j["region"] = {{"max_real_part", Num(d.region.max_real_part)},
                 {"min_damping", Num(d.region.min_damping)}};
  j["reference_class"] = {{"sigma_r", Num(d.reference_class.sigma)},
                          {"bandwidth", Num(d.reference_class.bandwidth)},
                          {"mean", Num(d.reference_class.mean)}};
  j["k_range"] = {Num(d.k_min), Num(d.k_max)};
  nlohmann::json constraints = nlohmann::json::array();
  for (const TfGainConstraint& c : d.constraints) {
    constraints.push_back({{"name", c.name}, {"meaning", c.meaning}, {"intervals", IntervalList(c.intervals)}});
  }
  j["constraints"] = constraints;
  j["admissible"] = IntervalList(d.admissible);
  j["meets_specs"] = IntervalList(d.meets_specs);
  nlohmann::json sols = nlohmann::json::array();
  for (const auto& s : d.solutions) {
    sols.push_back({{"N", Num(s.N)}, {"sigma_u", Num(s.sigma_u)}, {"sigma_e", Num(s.sigma_e)},
                    {"residual", Num(s.residual)}});
  }
  j["at_K"] = {{"N", Num(d.N)},
               {"solutions", sols},
               {"effective_gain", Num(d.effective_gain)},
               {"s_poles", ComplexList(d.s_poles)},
               {"truncation_indicator", Num(d.truncation_indicator)},
               {"static_error", Num(d.static_error)},
               {"crossover_frequency", Num(d.crossover_frequency)},
               {"closed_loop_poles_z", ComplexList(d.closed_loop_poles_z)},
               {"max_pole_modulus", Num(d.max_pole_modulus)}};
  j["termination"] = {{"effective_gain", std::isinf(d.termination_gain) ? nlohmann::json("inf")
                                                                        : Num(d.termination_gain)},
                      {"s_poles", ComplexList(d.termination_poles)}};
  if (d.realization) {
    const TfRealization& r = *d.realization;
    j["realization"] = {{"controller_method", r.controller_method},
                        {"prewarp_frequency", Num(r.prewarp_frequency)},
                        {"prefilter_method", r.prefilter_method},
                        {"anti_windup", r.anti_windup},
                        {"anti_windup_gain", RealList(r.anti_windup_gain)},
                        {"anti_windup_poles_z", ComplexList(r.anti_windup_poles_z)},
                        {"controller_poles_z", ComplexList(r.controller_poles_z)}};
    const TfControllerSections sos = SecondOrderSectionsOf(r);
    j["sos"] = {{"controller", SosJson(sos.controller)}, {"prefilter", SosJson(sos.prefilter)}};
  }
  nlohmann::json locus = nlohmann::json::array();
  for (const SLocusPoint& p : d.locus) {
    locus.push_back({{"K", Num(p.K)},
                     {"N", p.N},
                     {"effective_gain", Num(p.effective_gain)},
                     {"s_poles", ComplexList(p.s_poles)},
                     {"in_region", p.in_region},
                     {"truncation_indicator", Num(p.truncation_indicator)},
                     {"static_error", Num(p.static_error)}});
  }
  j["locus"] = locus;
  return j;
}

}  // namespace qlcc::design
