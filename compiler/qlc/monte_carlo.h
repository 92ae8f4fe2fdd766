#pragma once
// Monte Carlo check of the quasilinear prediction (qlc-theory.md section 9):
// simulate the real saturated loop
//
//   r = mu_r + sigma_r (F_Omega w_r),  u = G_C (r - y),  v = sat(u),
//   y = G_P (v + d),                   d = mu_d + sigma_d (F_Omega_d w_d)
//
// with w unit white noise, every linear block discretized exactly (zero-order
// hold for the signals between blocks, Van Loan for the noise), at a step much
// shorter than the fastest closed-loop time constant, and estimate the
// statistics of u and e = r - y after a burn-in. Deterministic: fixed seed,
// own Gaussian generator.
#include <cstdint>
#include <optional>

#include "compiler/lti/transfer_function.h"
#include "compiler/spec/spec.h"

namespace qlcc::qlc {

struct MonteCarloOptions {
  std::uint64_t seed = 20261212;
  // Simulated time after burn-in, in units of the slowest of the coloring
  // filter's and the closed loop's time constants.
  double horizon_time_constants = 20000.0;
  double burn_in_time_constants = 50.0;
  // Integration step as a fraction of the fastest time constant of the loop.
  double step_fraction = 0.02;
  int batches = 20;  // batch means give the confidence interval
};

struct MonteCarloEstimate {
  double mean = 0.0;
  double half_width_95 = 0.0;  // 95 % confidence half-width from batch means
};

// The estimate of a statistic from batches of one run: `overall` over the
// whole run, and the 95 % half-width from the spread of the per-batch values
// (batch means: the batches are long against the correlation time, so they
// are close to independent; Student's t with batches - 1 degrees of freedom).
// Fewer than two batches give an infinite half-width.
MonteCarloEstimate BatchMeansEstimate(const std::vector<double>& per_batch, double overall);

struct MonteCarloResult {
  MonteCarloEstimate sigma_u, mu_u, sigma_e, mu_e;
  double saturated_fraction = 0.0;  // fraction of samples with u outside [lo, hi]
  double N_effective = 0.0;         // fraction of samples with lo < u < hi (E[sat'(u)])
  std::int64_t samples = 0;
  double step = 0.0;
  std::uint64_t seed = 0;
  // Histogram of u (for the report's plot): bin edges and counts.
  std::vector<double> u_histogram_edges;
  std::vector<std::int64_t> u_histogram_counts;
};

// reference and/or disturbance may be absent (nullopt = zero signal).
// Throws NumericalError if the linear loop (N = 1) is unstable and the
// simulation diverges (non-finite state).
MonteCarloResult SimulateSaturatedLoop(const lti::TransferFunction& plant,
                                       const lti::TransferFunction& controller,
                                       const Saturation& saturation,
                                       const std::optional<RandomSignal>& reference,
                                       const std::optional<RandomSignal>& disturbance,
                                       const MonteCarloOptions& options = {});

}  // namespace qlcc::qlc
