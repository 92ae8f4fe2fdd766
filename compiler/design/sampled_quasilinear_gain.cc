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
SampledReferenceLoop BuildSampledReferenceLoop(const lti::DiscreteStateSpace& plant_zoh,
                                               const DiscreteController& controller, const RandomSignal& reference,
                                               double N) {
  const lti::DiscreteStateSpace loop = SampledClosedLoop(plant_zoh, controller, N);
  const lti::StateSpace filter = qlc::ColoringFilterStateSpace(reference.bandwidth);
  const lti::StochasticDiscretization fd = lti::DiscretizeWhiteNoise(filter.A, filter.B, controller.sample_time);
  const Eigen::Index nf = filter.order(), nl = loop.order(), n = nf + nl;
  const Eigen::RowVectorXd Cr = reference.sigma * filter.C.row(0);
  SampledReferenceLoop out;
  out.A = Eigen::MatrixXd::Zero(n, n);
  out.A.topLeftCorner(nf, nf) = fd.Ad;
  out.A.bottomLeftCorner(nl, nf) = loop.B * Cr;
  out.A.bottomRightCorner(nl, nl) = loop.A;
  out.Q = Eigen::MatrixXd::Zero(n, n);
  out.Q.topLeftCorner(nf, nf) = fd.Qd;
  out.C.resize(2, n);
  out.C.row(0) << loop.D(1) * Cr, loop.C.row(1);  // u
  out.C.row(1) << Cr, -loop.C.row(0);             // e = r - y
  return out;
}

SampledQuasilinearSolution SampledLoopStatistics(const lti::DiscreteStateSpace& plant_zoh,
                                                 const DiscreteController& controller,
                                                 const RandomSignal& reference, double N) {
  SampledQuasilinearSolution out;
  out.N = N;
  const SampledReferenceLoop loop = BuildSampledReferenceLoop(plant_zoh, controller, reference, N);
  // Block triangular: the eigenvalues are the filter's, exp(-Omega T) well
  // inside the circle, and the closed loop's.
  if (!lti::IsSchur(loop.A, 1e-12)) {
    out.sigma_u = out.sigma_e = kInf;
    return out;
  }
  const Eigen::VectorXd var = lti::StationaryOutputVariances(loop.A, loop.Q, loop.C);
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
