#include "compiler/design/sampled_quasilinear_gain.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "compiler/design/sampled_closed_loop.h"
#include "compiler/lti/lyapunov.h"
#include "compiler/lti/non_finite.h"
#include "compiler/qlc/coloring_filter.h"
#include "compiler/qlc/stochastic_linearization.h"

namespace qlcc::design {
namespace {

// mu_u with F_M(sigma, mu_u) = target, by bisection (F_M increases with mu).
double MeanInput(const Saturation& s, double sigma, double target) {
  if (!(target > s.min && target < s.max)) return target > 0 ? kInf : -kInf;
  double a = s.min - 10.0 * sigma - 1.0, b = s.max + 10.0 * sigma + 1.0;
  while (qlc::LinearizeSaturation(s.min, s.max, a, sigma).M > target) a = 2.0 * a - b;
  while (qlc::LinearizeSaturation(s.min, s.max, b, sigma).M < target) b = 2.0 * b - a;
  for (int i = 0; i < 200 && b - a > 1e-14 * (1.0 + std::abs(a) + std::abs(b)); ++i) {
    const double c = 0.5 * (a + b);
    if (qlc::LinearizeSaturation(s.min, s.max, c, sigma).M < target) a = c; else b = c;
  }
  return 0.5 * (a + b);
}

}  // namespace

SampledQuasilinearSolution SampledLoopStatistics(const lti::DiscreteStateSpace& plant_zoh,
                                                 const DiscreteController& controller,
                                                 const RandomSignal& reference, double N) {
  SampledQuasilinearSolution out;
  out.N = N;
  const lti::DiscreteStateSpace loop = SampledClosedLoop(plant_zoh, controller, N);
  if (!lti::IsSchur(loop.A, 1e-12)) {
    out.sigma_u = out.sigma_e = kInf;
    return out;
  }
  const lti::StateSpace filter = qlc::ColoringFilterStateSpace(reference.bandwidth);
  const lti::StochasticDiscretization fd =
      lti::DiscretizeWhiteNoise(filter.A, filter.B, controller.sample_time);
  const Eigen::Index nf = filter.order(), nl = loop.order(), n = nf + nl;
  const Eigen::RowVectorXd Cr = reference.sigma * filter.C.row(0);
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
  A.topLeftCorner(nf, nf) = fd.Ad;
  A.bottomLeftCorner(nl, nf) = loop.B * Cr;
  A.bottomRightCorner(nl, nl) = loop.A;
  Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(n, n);
  Q.topLeftCorner(nf, nf) = fd.Qd;
  const Eigen::MatrixXd P = lti::SolveDiscreteLyapunov(A, Q);
  Eigen::RowVectorXd cu(n), ce(n);
  cu << loop.D(1) * Cr, loop.C.row(1);
  ce << Cr, -loop.C.row(0);  // e = r - y
  out.sigma_u = std::sqrt(std::max(0.0, (cu * P * cu.transpose())(0)));
  out.sigma_e = std::sqrt(std::max(0.0, (ce * P * ce.transpose())(0)));
  return out;
}

SampledQuasilinearResult SolveSampledQuasilinearGain(const lti::DiscreteStateSpace& plant_zoh,
                                                     const DiscreteController& controller,
                                                     const RandomSignal& reference,
                                                     const lti::DcGain& plant_dc,
                                                     const SampledQuasilinearOptions& options) {
  const Saturation& s = controller.limits;
  SampledQuasilinearResult result;
  const SampledQuasilinearSolution lin = SampledLoopStatistics(plant_zoh, controller, reference, 1.0);
  result.sigma_u_linear = lin.sigma_u;
  result.sigma_e_linear = lin.sigma_e;
  result.sigma_u_bound = std::sqrt(2.0 / std::numbers::pi) * std::min(-s.min, s.max);
  // Mean balance with integral action: E[sat(u)] = mu_r / P0.
  const double target = (plant_dc.infinite || plant_dc.value == 0.0)
                            ? 0.0
                            : reference.mean / plant_dc.value;

  auto evaluate = [&](double N, SampledQuasilinearSolution* sol) {
    *sol = SampledLoopStatistics(plant_zoh, controller, reference, N);
    if (!std::isfinite(sol->sigma_u)) return -N;
    sol->mu_u = MeanInput(s, sol->sigma_u, target);
    if (!std::isfinite(sol->mu_u)) return -N;
    return qlc::LinearizeSaturation(s.min, s.max, sol->mu_u, sol->sigma_u).N - N;
  };

  SampledQuasilinearSolution sol_hi, sol_lo, sol_mid;
  double N_hi = 1.0;
  double g_hi = evaluate(N_hi, &sol_hi);
  for (int j = options.grid - 1; j >= 1; --j) {
    const double N_lo = static_cast<double>(j) / options.grid;
    const double g_lo = evaluate(N_lo, &sol_lo);
    if (g_hi == 0.0) {
      result.solutions.push_back(sol_hi);
    } else if ((g_lo > 0.0) != (g_hi > 0.0)) {
      double a = N_lo, b = N_hi, ga = g_lo;
      for (int i = 0; i < options.bisection_steps; ++i) {
        const double c = 0.5 * (a + b);
        const double gc = evaluate(c, &sol_mid);
        if ((gc > 0.0) == (ga > 0.0)) { a = c; ga = gc; } else { b = c; }
      }
      evaluate(0.5 * (a + b), &sol_mid);
      result.solutions.push_back(sol_mid);
    }
    N_hi = N_lo;
    g_hi = g_lo;
  }
  if (!result.solutions.empty()) {
    result.principal = result.solutions.front();
  } else {
    result.principal.N = 0.0;
    result.principal.sigma_u = kInf;
  }
  return result;
}

}  // namespace qlcc::design
