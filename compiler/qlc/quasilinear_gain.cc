#include "compiler/qlc/quasilinear_gain.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <fmt/format.h>

#include "compiler/lti/non_finite.h"
#include "compiler/lti/numerical_error.h"
#include "compiler/qlc/coupled_gain_nlp.h"
#include "compiler/qlc/gain_equations.h"
#include "compiler/qlc/scalar_root.h"
#include "compiler/qlc/stochastic_linearization.h"

namespace qlcc::qlc {
namespace {

void CheckSaturation(const Saturation& s) {
  if (!std::isfinite(s.min) || !std::isfinite(s.max) || !(s.min < 0.0) || !(s.max > 0.0)) {
    throw NumericalError(
        fmt::format("quasilinear gain: the saturation limits must satisfy lo < 0 < hi, got [{}, {}]", s.min,
                    s.max),
        "give finite limits around the operating point (u = 0)");
  }
}

struct Sample {
  double N = 0.0;
  double h = kNaN;  // N - F_N(sigma_u(N), mu_u(N)); NaN when the mean balance has no root
  double mu = 0.0;
  int branches = 0;
  std::vector<double> extra_mu;  // further roots of the mean balance (rare)
};

struct Bracket {
  Sample a, b;
};

class ReducedEquation {
 public:
  ReducedEquation(const GainEquations& eq, bool symmetric) : eq_(eq), symmetric_(symmetric) {}
  Sample operator()(double N) const {
    Sample s;
    s.N = N;
    const double K = eq_.controller_gain;
    double sigma_u = 0.0;
    try {
      sigma_u = K * EvaluateLoopVariance(*eq_.loop, K * N, false).sigma_u;
    } catch (const NumericalError&) {
      return s;  // so close to a critical N that the variance is lost in rounding
    }
    if (symmetric_) {
      s.mu = 0.0;
      s.branches = 1;
    } else {
      std::vector<double> mus = eq_.MeanFromBalance(sigma_u);
      s.branches = static_cast<int>(mus.size());
      if (mus.empty()) return s;
      s.mu = mus[0];
      s.extra_mu.assign(mus.begin() + 1, mus.end());
    }
    s.h = N - LinearizeSaturation(eq_.saturation.min, eq_.saturation.max, s.mu, sigma_u).N;
    return s;
  }

 private:
  const GainEquations& eq_;
  bool symmetric_;
};

bool SignChange(const Sample& x, const Sample& y) {
  // A zero at either end counts (h(1) = 0 exactly when sigma_u is so small
  // that erf rounds to 1); the duplicate of an interior zero is merged later.
  return std::isfinite(x.h) && std::isfinite(y.h) && ((x.h > 0) != (y.h > 0) || x.h == 0.0 || y.h == 0.0);
}

// Brackets of sign changes of h, refining around local minima of |h| that
// do not change sign (where two close roots could hide in one cell).
void Scan(const ReducedEquation& h, const std::vector<Sample>& s, int depth, const QuasilinearGainOptions& o,
          std::vector<Bracket>* out) {
  for (std::size_t i = 0; i + 1 < s.size(); ++i) {
    if (SignChange(s[i], s[i + 1])) out->push_back({s[i], s[i + 1]});
  }
  if (depth <= 0) return;
  for (std::size_t i = 1; i + 1 < s.size(); ++i) {
    const Sample &l = s[i - 1], &c = s[i], &r = s[i + 1];
    if (!std::isfinite(l.h) || !std::isfinite(c.h) || !std::isfinite(r.h)) continue;
    if ((l.h > 0) != (c.h > 0) || (r.h > 0) != (c.h > 0) || c.h == 0.0) continue;
    if (!(std::abs(c.h) < std::abs(l.h) && std::abs(c.h) < std::abs(r.h))) continue;
    std::vector<Sample> sub;
    sub.push_back(l);
    for (int k = 1; k < o.refine_points; ++k) {
      const double N = l.N + (c.N - l.N) * k / o.refine_points;
      sub.push_back(h(N));
    }
    sub.push_back(c);
    for (int k = 1; k < o.refine_points; ++k) {
      const double N = c.N + (r.N - c.N) * k / o.refine_points;
      sub.push_back(h(N));
    }
    sub.push_back(r);
    Scan(h, sub, depth - 1, o, out);
  }
}

std::vector<double> GridNodes(const GainInterval& iv, bool upper_included, int n) {
  std::vector<double> nodes;
  const double w = iv.upper - iv.lower;
  // Log-spaced nodes at an end that is N = 0 or a critical N: near a critical
  // N sigma_u blows up and a root sits very close to it (the closer, the
  // smaller sigma_r); near 0 the gain is tiny.
  for (int k = 10; k >= 4; --k) nodes.push_back(iv.lower + w * std::pow(10.0, -k));
  for (int i = 0; i < n; ++i) {
    const double t = 0.5 * (1.0 - std::cos(std::numbers::pi * (i + 0.5) / n));
    nodes.push_back(iv.lower + w * t);
  }
  if (upper_included) {
    nodes.push_back(iv.upper);
  } else {
    for (int k = 4; k <= 10; ++k) nodes.push_back(iv.upper - w * std::pow(10.0, -k));
  }
  return nodes;
}

// Newton on (r1, r2) from (N, mu), staying inside the stable interval;
// returns the best point seen.
void PolishNewton(const GainEquations& eq, const GainInterval& iv, double* N, double* mu) {
  double best = eq.Evaluate(*N, *mu, false).residual.cwiseAbs().maxCoeff();
  double n = *N, m = *mu;
  for (int it = 0; it < 8 && best > 1e-15; ++it) {
    const GainEquationValue v = eq.Evaluate(n, m, true);
    const Eigen::Vector2d dx = v.jacobian.fullPivLu().solve(v.residual);
    if (!dx.allFinite()) break;
    n -= dx(0), m -= dx(1);
    if (!iv.contains(n)) break;
    const double r = eq.Evaluate(n, m, false).residual.cwiseAbs().maxCoeff();
    if (!(r < best)) break;
    best = r, *N = n, *mu = m;
  }
}

std::string FormatIntervals(const GainStability& st) {
  std::string s;
  for (const auto& i : st.stable_intervals) {
    if (!s.empty()) s += ", ";
    s += fmt::format("({:.6g}, {:.6g}]", i.lower, i.upper);
  }
  return s.empty() ? "none" : s;
}

}  // namespace

double AmplitudeTruncationIndicator(const QuasilinearLoop& loop, const Saturation& sat, double K) {
  if (!loop.reference) return kNaN;
  if (loop.plant_dc.infinite) return 0.0;
  const double inv_c0 = loop.controller_dc.infinite ? 0.0 : 1.0 / (K * loop.controller_dc.value);
  const double g = std::abs(inv_c0 + loop.plant_dc.value);
  const double sr = loop.reference->sigma, mr = loop.reference->mean;
  const double up = g * sat.max - mr, down = g * (-sat.min) + mr;
  auto side = [&](double d) { return d > 0.0 ? sr / d : std::numeric_limits<double>::infinity(); };
  return std::max(side(up), side(down));
}

QuasilinearGainResult SolveQuasilinearGain(const lti::TransferFunction& plant,
                                           const lti::TransferFunction& controller,
                                           const Saturation& saturation,
                                           const std::optional<RandomSignal>& reference,
                                           const std::optional<RandomSignal>& disturbance,
                                           const QuasilinearGainOptions& options) {
  CheckSaturation(saturation);
  const QuasilinearLoop loop = BuildQuasilinearLoop(plant, controller, reference, disturbance);
  return SolveQuasilinearGain(loop, saturation, 1.0, options);
}

QuasilinearGainResult SolveQuasilinearGain(const QuasilinearLoop& loop, const Saturation& saturation,
                                           double K, const QuasilinearGainOptions& options) {
  CheckSaturation(saturation);
  if (!(K > 0.0) || !std::isfinite(K)) {
    throw NumericalError(fmt::format("quasilinear gain: the controller gain must be positive, got {}", K));
  }
  QuasilinearGainResult result;
  result.stability = AnalyzeGainStability(loop.char_den, lti::PolyScale(loop.char_num, K), 1.0);
  if (result.stability.stable_intervals.empty()) {
    std::string crit;
    for (double c : result.stability.critical_gains) crit += fmt::format(" {:.6g}", c);
    throw NumericalError(
        fmt::format("quasilinear gain: the loop is unstable for every N in (0, 1] (max real part of the "
                    "closed-loop poles at N = 1: {:.6g}; critical N:{})",
                    MaxRealPart(loop.char_den, lti::PolyScale(loop.char_num, K), 1.0),
                    crit.empty() ? " none" : crit),
        "the controller does not stabilize the plant even without saturation; redesign it");
  }
  const double mu_r = loop.reference ? loop.reference->mean : 0.0;
  const double mu_d = loop.disturbance ? loop.disturbance->mean : 0.0;
  result.symmetric_zero_mean = saturation.symmetric() && mu_r == 0.0 && mu_d == 0.0;

  GainEquations eq;
  eq.loop = &loop;
  eq.saturation = saturation;
  eq.controller_gain = K;
  if (!result.symmetric_zero_mean) eq.mean = MakeMeanBalance(loop, K);
  const ReducedEquation h(eq, result.symmetric_zero_mean);

  struct Candidate {
    double N, mu;
    std::string method;
    GainInterval interval;
  };
  std::vector<Candidate> candidates;
  int rejected = 0;
  bool mean_unreachable = true;
  for (const GainInterval& iv : result.stability.stable_intervals) {
    const bool upper_included = iv.upper == 1.0;
    std::vector<Sample> samples;
    for (double N : GridNodes(iv, upper_included, options.grid_points)) samples.push_back(h(N));
    for (const Sample& s : samples) mean_unreachable &= !std::isfinite(s.h);
    std::vector<Bracket> brackets;
    Scan(h, samples, options.refine_levels, options, &brackets);
    // Further branches of the mean balance (kappa < 0): starts for Ipopt.
    std::vector<Sample> extra_starts;
    for (std::size_t i = 0; i < samples.size(); i += 8)
      for (double mu : samples[i].extra_mu) extra_starts.push_back({samples[i].N, 0.0, mu, 1, {}});

    auto brent = [&](const Bracket& br) {
      const double N = FindRootBrent([&](double x) { return h(x).h; }, br.a.N, br.b.N, br.a.h, br.b.h,
                                     options.root_tolerance);
      return Candidate{N, h(N).mu, "brent", iv};
    };
    const double n_lo = iv.lower + 1e-12 * (iv.upper - iv.lower);
    const double n_hi = upper_included ? iv.upper : iv.upper - 1e-12 * (iv.upper - iv.lower);
    for (const Bracket& br : brackets) {
      if (result.symmetric_zero_mean || !options.use_ipopt) {
        candidates.push_back(brent(br));
        continue;
      }
      const double t = br.a.h / (br.a.h - br.b.h);
      const double N0 = br.a.N + (br.b.N - br.a.N) * (std::isfinite(t) ? t : 0.5);
      const Sample s0 = h(N0);
      const auto r = SolveCoupledGainNlp(eq, N0, std::isfinite(s0.h) ? s0.mu : br.a.mu, n_lo, n_hi);
      const bool in_bracket = r && r->N >= std::min(br.a.N, br.b.N) && r->N <= std::max(br.a.N, br.b.N);
      if (r && r->converged && iv.contains(r->N)) candidates.push_back({r->N, r->mu_u, "ipopt", iv});
      if (!(r && r->converged && in_bracket)) candidates.push_back(brent(br));
    }
    if (!result.symmetric_zero_mean && options.use_ipopt) {
      for (const Sample& s : extra_starts) {
        const auto r = SolveCoupledGainNlp(eq, s.N, s.mu, n_lo, n_hi);
        if (r && r->converged && iv.contains(r->N)) candidates.push_back({r->N, r->mu_u, "ipopt", iv});
      }
    }
  }

  std::vector<QuasilinearSolution> sols;
  for (Candidate c : candidates) {
    try {
    // Brent stops at a bracket of root_tolerance; where h is steep (sigma_u
    // blowing up near a critical N) Newton brings the residual down further.
    PolishNewton(eq, c.interval, &c.N, &c.mu);
    const GainEquationValue v = eq.Evaluate(c.N, c.mu, true);
    QuasilinearSolution s;
    s.N = c.N;
    s.mu_u = c.mu;
    s.sigma_u = v.variance.sigma_u;
    s.dsigma_u_dN = v.variance.dsigma_u_dgain;
    s.m = v.sl.m;
    s.asymmetry = v.sl.asymmetry;
    s.sigma_e = v.variance.sigma_e;
    s.mu_e = loop.controller_dc.infinite ? 0.0 : c.mu / (K * loop.controller_dc.value);
    s.srs = loop.reference ? s.sigma_e / loop.reference->sigma : kNaN;
    s.i0 = AmplitudeTruncationIndicator(loop, saturation, K);
    s.residual = result.symmetric_zero_mean ? std::abs(v.residual(0)) : v.residual.cwiseAbs().maxCoeff();
    s.method = c.method;
    // Defensive: by construction N lies in a stable interval.
    if (!(MaxRealPart(loop.char_den, lti::PolyScale(loop.char_num, K), c.N) < 0.0)) continue;
    if (!(s.residual <= options.residual_tolerance)) {
      ++rejected;
      continue;
    }
    sols.push_back(s);
    } catch (const NumericalError&) {
      ++rejected;  // a root lost in rounding next to a critical N
    }
  }
  std::sort(sols.begin(), sols.end(), [](const auto& a, const auto& b) { return a.N < b.N; });
  for (const QuasilinearSolution& s : sols) {
    if (!result.solutions.empty()) {
      QuasilinearSolution& last = result.solutions.back();
      if (std::abs(s.N - last.N) <= options.merge_tolerance * std::max(s.N, last.N) &&
          std::abs(s.mu_u - last.mu_u) <= options.merge_tolerance * (1.0 + std::abs(s.mu_u))) {
        if (s.residual < last.residual) last = s;
        continue;
      }
    }
    result.solutions.push_back(s);
  }
  if (result.solutions.empty()) {
    std::string why;
    if (!result.symmetric_zero_mean && mean_unreachable) {
      why = fmt::format("the mean balance has no solution: the saturation [{}, {}] cannot deliver the mean "
                        "actuator output {:.6g} the means ask for",
                        saturation.min, saturation.max, eq.mean.target);
    } else {
      why = "the gain equations have no root";
    }
    const bool unstable_part = !result.stability.critical_gains.empty() ||
                               result.stability.stable_intervals.front().lower > 0.0;
    result.note = fmt::format("no quasilinear solution in the stable interval(s) {} of N: {}", FormatIntervals(result.stability), why);
    if (unstable_part) {
      result.note += "; the loop is unstable for the other N in (0, 1], where the equations have no meaning "
                     "(any candidate solution lies there)";
    }
  }
  if (rejected > 0) {
    result.note += fmt::format("{}{} root(s) rejected: residual above {:g}", result.note.empty() ? "" : "; ",
                               rejected, options.residual_tolerance);
  }
  return result;
}

}  // namespace qlcc::qlc
