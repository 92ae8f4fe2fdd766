#pragma once
// Monte Carlo check of the design's quasilinear prediction (qlc-theory.md
// section 9) on the loop the emitted C runs: the discrete two-degree-of-
// freedom controller (controller/discrete_controller.h, the same update as the
// verification) against the plant sampled exactly (ZOH), driven by the
// random reference class the design used in place of its steps,
//
//   r_k = mu_r + sigma_r (F_Omega w)(kT)      (exact sampling, verify/colored_noise.h)
//   (u_k, v_k) = ControllerUpdate(r_k, y_k),  y = G_P v  (ZOH)
//
// which is the loop design/sampled_quasilinear_gain.h linearizes, so its N,
// sigma_u, mu_u and sigma_e stand against the simulated E[sat'(u)] (the
// fraction of samples inside the limits), std(u), mean(u) and std(r - y).
// Deterministic: a fixed seed. Confidence half-widths from batch means (qlc::BatchMeansEstimate).
//
// (The analyze stage's qlc::SimulateSaturatedLoop is for a one-degree-of-
// freedom loop u = G_C (r - y) in continuous time; the servo and ADRC
// designs are neither, so the driver runs this one instead.)
#include <cstdint>

#include "compiler/controller/discrete_controller.h"
#include "compiler/lti/state_space.h"
#include "compiler/qlc/monte_carlo.h"
#include "compiler/spec/spec.h"

namespace qlcc::verify {

struct SampledMonteCarloOptions {
  std::uint64_t seed = 20261212;
  // Simulated time after burn-in, in units of `time_constant_s` (below).
  double horizon_time_constants = 4000.0;
  double burn_in_time_constants = 20.0;
  // Upper bound of the run (samples after burn-in), to keep compile fast.
  std::int64_t max_samples = 1000000;
  int batches = 20;
  int histogram_bins = 60;
  // 1: the command of sample k acts from t_{k+1} (implementation.computation_delay).
  int computation_delay = 0;
};

// time_constant_s: the slowest time constant of the loop and the reference
// filter (the caller's max(1/Omega, -T / ln max|closed-loop pole|)).
// Throws NumericalError when the simulated loop diverges.
qlc::MonteCarloResult SimulateSampledSaturatedLoop(const lti::StateSpace& plant,
                                                   const DiscreteController& controller,
                                                   const RandomSignal& reference,
                                                   double time_constant_s,
                                                   const SampledMonteCarloOptions& options = {});

}  // namespace qlcc::verify
