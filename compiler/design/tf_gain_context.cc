#include "compiler/design/tf_gain_context.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <numbers>

#include <fmt/format.h>

#include "compiler/design/sampled_closed_loop.h"
#include "compiler/lti/eigenvalues.h"
#include "compiler/lti/non_finite.h"
#include "compiler/lti/numerical_error.h"
#include "compiler/lti/polynomial.h"
#include "compiler/qlc/loop_stability.h"
#include "compiler/qlc/root_locus.h"
#include "compiler/qlc/trackable_domain.h"

namespace qlcc::design {
namespace {

double MaxAbs(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

double Crossover(const TfGainContext& ctx, double K) {
  const double nyquist = std::numbers::pi / ctx.T;
  const double w = GainCrossoverFrequency(ctx.plant, lti::Scale(ctx.structure, K),
                                          1e-4 * ctx.prefilter.wn, 0.5 * nyquist);
  return std::min(w, 0.5 * nyquist);
}

}  // namespace

TfRealization RealizeAt(const TfGainContext& ctx, double K, double* crossover) {
  TfRealizationOptions ro = ctx.options.realization;
  const double wc = Crossover(ctx, K);
  if (crossover != nullptr) *crossover = wc;
  if (ro.prewarp_frequency == 0.0) ro.prewarp_frequency = wc;
  ro.rest_u_per_y = ctx.rest_u_per_y;
  return RealizeTfController(lti::Scale(ctx.structure, K), ctx.prefilter.tf, ctx.T, ctx.saturation,
                             ro);
}

bool ContinuousStable(const TfGainContext& ctx, double K) {
  return qlc::MaxRealPart(ctx.loop.char_den, ctx.loop.char_num, K) < 0.0;
}

namespace {

bool StableUncached(const TfGainContext& ctx, double K) {
  if (!ContinuousStable(ctx, K)) return false;
  try {
    const TfRealization r = RealizeAt(ctx, K);
    return lti::IsSchur(SampledClosedLoop(ctx.plant_zoh, r.controller, 1.0).A);
  } catch (const NumericalError&) {
    return false;
  }
}

}  // namespace

bool Stable(const TfGainContext& ctx, double K) {
  if (const auto it = ctx.stable_at.find(K); it != ctx.stable_at.end()) return it->second;
  return ctx.stable_at[K] = StableUncached(ctx, K);
}

Eigen::VectorXcd SPoles(const TfGainContext& ctx, double effective_gain) {
  return lti::PolyRoots(
      lti::PolyAdd(ctx.loop.char_den, lti::PolyScale(ctx.loop.char_num, effective_gain)));
}

bool InRegion(const TfGainContext& ctx, const Eigen::VectorXcd& poles) {
  const double tol = ctx.options.region_tolerance;
  SPoleRegion slack = ctx.region;
  slack.max_real_part *= (1.0 - tol);
  slack.min_damping *= (1.0 - tol);
  for (Eigen::Index i = 0; i < poles.size(); ++i)
    if (!slack.contains(poles(i))) return false;
  return true;
}

std::vector<qlc::QuasilinearSolution> Solve(const TfGainContext& ctx, double K) {
  if (const auto it = ctx.solutions_at.find(K); it != ctx.solutions_at.end()) return it->second;
  std::vector<qlc::QuasilinearSolution> solutions;
  if (ContinuousStable(ctx, K)) {
    try {
      solutions = qlc::SolveQuasilinearGain(ctx.loop, ctx.saturation, K, ctx.options.quasilinear).solutions;
    } catch (const NumericalError&) {
      solutions.clear();
    }
  }
  return ctx.solutions_at[K] = solutions;
}

bool RegionHolds(const TfGainContext& ctx, double K) {
  const std::vector<qlc::QuasilinearSolution> sols = Solve(ctx, K);
  if (sols.empty()) return false;
  for (const auto& s : sols)
    if (!InRegion(ctx, SPoles(ctx, K * s.N))) return false;
  return true;
}

double TruncationIndicator(const TfGainContext& ctx, double K) {
  return qlc::AmplitudeTruncationIndicator(ctx.loop, ctx.saturation, K);
}

bool TruncationHolds(const TfGainContext& ctx, double K) {
  return TruncationIndicator(ctx, K) < ctx.options.max_truncation_indicator;
}

// |1 / (1 + K C0 P0)|, 0 with a free integrator in the loop.
double StaticError(const TfGainContext& ctx, double K) {
  const double loop_dc = K * ctx.C0 * ctx.P0;
  if (std::isinf(loop_dc)) return 0.0;
  return std::abs(1.0 / (1.0 + loop_dc));
}

bool SteadyStateHolds(const TfGainContext& ctx, double K) {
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

Simulated Simulate(const TfGainContext& ctx, double K) {
  if (const auto it = ctx.simulated_at.find(K); it != ctx.simulated_at.end()) return it->second;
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
  return ctx.simulated_at[K] = s;
}

std::string FormatK(double k) { return fmt::format("{:.6g}", k); }

TfGainContext MakeTfGainContext(const lti::TransferFunction& plant, const lti::TransferFunction& structure,
                               const Saturation& saturation, const std::vector<double>& steps,
                               const PerformanceSpecs& specs, double sample_time, const TfGainDesignOptions& options) {
  assert(!steps.empty());
  if (!(sample_time > 0.0)) {
    throw NumericalError(fmt::format("tf design: the sample time must be positive, got {}", sample_time),
                         "set implementation.sample_time_s");
  }
  TfGainContext ctx{plant, structure, saturation, steps, specs, sample_time, options};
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
  ctx.rest_u_per_y = std::isfinite(ctx.P0) && ctx.P0 != 0.0 ? 1.0 / ctx.P0 : 0.0;
  ctx.C0 = qlc::DcGainValue(lti::ComputeDcGain(structure));
  ctx.search_verify = options.verify;
  ctx.search_verify.keep_trajectories = false;
  // The long random runs judge the final design, not every K probed.
  ctx.search_verify.random_inputs = {};
  ctx.search_verify.random_levels.clear();
  ctx.search_verify.simulation.sub_steps = 2;
  ctx.search_verify.sampled_loop.frequency_points = 200;
  return ctx;
}

// Figures at the chosen K, the realization and the full verification.
void FinishAt(const TfGainContext& ctx, double K, TfGainDesign* d) {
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

bool SPoleRegion::contains(std::complex<double> s) const {
  const double r = std::abs(s);
  if (!(r > 0.0)) return false;
  return s.real() <= max_real_part && -s.real() / r >= min_damping;
}

}  // namespace qlcc::design
