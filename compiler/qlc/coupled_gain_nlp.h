#pragma once
// The coupled quasilinear gain equations (gain_equations.h) solved with
// Ipopt as a feasibility problem:
//
//   minimise 0  subject to  r1(N, mu_u) = 0, r2(N, mu_u) = 0,
//                           n_lower <= N <= n_upper  (a stable interval),
//
// with the analytic Jacobian (d sigma_u/dN from the differentiated Lyapunov
// equation, the stochastic-linearization partials) and a limited-memory
// Hessian. Ipopt's interior point stays strictly inside the bounds, so every
// evaluation is on a stable loop. Output silenced.
#include <optional>

#include "compiler/qlc/gain_equations.h"

namespace qlcc::qlc {

struct CoupledGainNlpOptions {
  int max_iterations = 200;
  double tolerance = 1e-12;  // Ipopt tol and constr_viol_tol
};

struct CoupledGainNlpResult {
  double N = 0.0, mu_u = 0.0;
  double residual = 0.0;  // max |r_i| at the returned point
  int iterations = 0;
  bool converged = false;  // Ipopt reported success (or an acceptable point)
};

// Returns nullopt when Ipopt fails outright (e.g. an evaluation error).
std::optional<CoupledGainNlpResult> SolveCoupledGainNlp(const GainEquations& equations, double N0,
                                                        double mu0, double n_lower, double n_upper,
                                                        const CoupledGainNlpOptions& options = {});

}  // namespace qlcc::qlc
