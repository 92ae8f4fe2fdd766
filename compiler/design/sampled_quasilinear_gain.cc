#include "compiler/design/sampled_quasilinear_gain.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "compiler/design/quasilinear_gain_roots.h"
#include "compiler/design/sampled_closed_loop.h"
#include "compiler/lti/non_finite.h"
#include "compiler/lti/stationary_variance.h"
#include "compiler/qlc/coloring_filter.h"
#include "compiler/qlc/stochastic_linearization.h"

namespace qlcc::design {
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
  Eigen::MatrixXd C(2, n);
  C.row(0) << loop.D(1) * Cr, loop.C.row(1);  // u
  C.row(1) << Cr, -loop.C.row(0);             // e = r - y
  const Eigen::VectorXd var = lti::StationaryOutputVariances(A, Q, C);
  out.sigma_u = std::sqrt(var(0));
  out.sigma_e = std::sqrt(var(1));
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
    sol->mu_u = qlc::MeanForSaturatedMean(s.min, s.max, sol->sigma_u, target);
    if (!std::isfinite(sol->mu_u)) return -N;
    return qlc::LinearizeSaturation(s.min, s.max, sol->mu_u, sol->sigma_u).N - N;
  };

  SampledQuasilinearSolution sol;
  const auto g = [&](double N) { return evaluate(N, &sol); };
  for (double N : QuasilinearGainRoots(g, options.grid, options.bisection_steps)) {
    evaluate(N, &sol);
    result.solutions.push_back(sol);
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
