#pragma once
// Quasilinear gain of a sampled two-degree-of-freedom loop for the random
// reference class that stands in for steps (qlc-theory.md sections 2, 4, 6):
//
//   r = mu_r + sigma_r F_Omega w,   v = N u + m,
//   sigma_u(N)^2 = [sigma_r Du Cf, Cu] P [.]^T,  P = Acl_big P Acl_big^T + Q
//
// where the coloring filter F_Omega (qlc/coloring_filter.h) is sampled EXACTLY
// with its noise (lti::DiscretizeWhiteNoise, Van Loan), so r_k is the true
// sample of the continuous reference, and the loop is SampledClosedLoop(N);
// the stationary variances come from the output's observability Gramian on
// the balanced loop (lti::StationaryOutputVariances). Then
//
//   N = F_N(sigma_u(N), mu_u),   F_M(sigma_u(N), mu_u) = mu_r / P0
//
// (section 2; for a loop with integral action the mean balance reads
// F_M = mu_r / P0, with P0 = inf giving 0). Roots are searched on a grid of N
// in (0, 1] and refined by bisection; every root is returned (the
// "jumping" phenomenon). A loop that is unstable at some N gives sigma_u = inf
// there (N = F_N -> 0).
#include <vector>

#include "compiler/controller/discrete_controller.h"
#include "compiler/lti/discretize.h"
#include "compiler/lti/transfer_function.h"
#include "compiler/spec/spec.h"

namespace qlcc::design {

struct SampledQuasilinearOptions {
  int grid = 400;           // grid points of N in (0, 1]
  int bisection_steps = 60;
};

struct SampledQuasilinearSolution {
  double N = 1.0;
  double mu_u = 0.0;
  double sigma_u = 0.0;
  double sigma_e = 0.0;
};

struct SampledQuasilinearResult {
  double sigma_u_linear = 0.0;  // N = 1 (the unsaturated loop)
  double sigma_e_linear = 0.0;
  // sqrt(2/pi) * min(|lo|, hi): the section-6 bound below which a non-zero
  // root exists for the symmetric case.
  double sigma_u_bound = 0.0;
  std::vector<SampledQuasilinearSolution> solutions;  // descending N
  // The solution continued from the linear design (largest N); N = 0 when
  // there is none.
  SampledQuasilinearSolution principal;
};

// The loop SampledLoopStatistics solves at one N: the sampled reference
// filter in front of SampledClosedLoop(N), x+ = A x + w with E[w w'] = Q,
// C's rows u and e = r - y. The caller checks stability.
struct SampledReferenceLoop {
  Eigen::MatrixXd A, Q, C;
};
SampledReferenceLoop BuildSampledReferenceLoop(const lti::DiscreteStateSpace& plant_zoh,
                                               const DiscreteController& controller, const RandomSignal& reference,
                                               double N);

// sigma_u and sigma_e of the sampled loop at one N (infinite when unstable).
SampledQuasilinearSolution SampledLoopStatistics(const lti::DiscreteStateSpace& plant_zoh,
                                                 const DiscreteController& controller,
                                                 const RandomSignal& reference, double N);

SampledQuasilinearResult SolveSampledQuasilinearGain(const lti::DiscreteStateSpace& plant_zoh,
                                                     const DiscreteController& controller,
                                                     const RandomSignal& reference,
                                                     const lti::DcGain& plant_dc,
                                                     const SampledQuasilinearOptions& options = {});

}  // namespace qlcc::design
