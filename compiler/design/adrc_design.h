#pragma once
// Linear ADRC (qlc-theory.md section 7) for a plant of relative degree n,
// written y^(n) = f + b0 u with f the "total disturbance":
//
//   ESO (order n + 1, chain of integrators, z_{n+1} estimates f):
//     z' = A_e z + B_e (b0 v) + L_c (y - z_1),   A_e = shift, B_e = e_n
//   law:  u = (u0 - z_{n+1}) / b0,   u0 = k_1 (r - z_1) - k_2 z_2 - ... - k_n z_n
//
// Bandwidth parameterization: s^n + k_n s^{n-1} + ... + k_1 = (s + wc)^n
// (k_j = C(n, j-1) wc^{n-j+1}) and det(sI - A_e + L_c C_e) = (s + wo)^{n+1}
// (l_i = C(n+1, i) wo^i), wo = ratio * wc. b0 defaults to the plant's
// high-frequency gain (for the maglev in metres -3473.12, NOT 1 as in the seed).
//
// Discrete implementation: the ESO model (A_e, B_e b0) sampled EXACTLY by
// zero-order hold, Phi = e^{A_e T}, Gamma = int_0^T e^{A_e s} ds B_e b0, in the
// CURRENT form that uses the newest measurement:
//
//   zbar_k = z_k + L (y_k - z_{1,k}),       z_{k+1} = Phi zbar_k + Gamma v_k,
//
// driven by the saturated v (anti-windup: the ESO's estimate of f then absorbs
// what the actuator could not deliver, and nothing winds up). L places
// eig(Phi - L C Phi) at exp(-wo T) (n + 1 times). The controller gains k are the
// continuous ones applied to zbar (the controller poles are then close to
// exp(-wc T); the design reports the exact closed-loop eigenvalues with the
// real plant). As a DiscreteController (x = z, n + 1 states, Br = 0):
//
//   u  = -(Kz/b0)(I - L C) x + (k_1/b0) r - (Kz L / b0) y,   Kz = [k_1 .. k_n, 1]
//   x+ = Phi (I - L C) x + Phi L y + Gamma v
//
// Bumpless start at y0: z = [y0, 0, .., 0, -b0 u0] with u0 the plant's rest
// input for y0 (then y^(n) = f + b0 u0 = 0 and u = u0).
#include <optional>

#include <Eigen/Dense>

#include "compiler/controller/discrete_controller.h"
#include "compiler/lti/discretize.h"
#include "compiler/lti/state_space.h"
#include "compiler/lti/transfer_function.h"
#include "compiler/spec/spec.h"

namespace qlcc::design {

struct AdrcOptions {
  std::optional<double> b0;             // default: HighFrequencyGain(plant)
  double observer_bandwidth_ratio = 5.0;  // wo = ratio * wc
  // When the loop with the real plant is unstable at the given ratio, the
  // ratio is multiplied by ratio_growth up to max_observer_bandwidth_ratio.
  double ratio_growth = 1.5;
  double max_observer_bandwidth_ratio = 60.0;
  // The loop's stability is judged with the command acting one sample late
  // (implementation.computation_delay = 1).
  bool computation_delay = false;
};

struct AdrcDesign {
  int relative_degree = 0;  // n
  double b0 = 0.0;
  double wc = 0.0, wo = 0.0;
  double observer_bandwidth_ratio = 0.0;  // the one finally used
  Eigen::VectorXd k;        // k_1 .. k_n
  Eigen::VectorXd l_continuous;  // l_1 .. l_{n+1}
  Eigen::VectorXd L;        // discrete current-observer gain
  Eigen::VectorXcd achieved_observer_poles_z;  // eig(Phi - L C Phi)
  // The loop with the REAL plant (N = 1): eigenvalues of the continuous loop
  // (continuous ESO) and of the sampled loop (the DiscreteController).
  Eigen::VectorXcd closed_loop_poles_s;
  Eigen::VectorXcd closed_loop_poles_z;
  bool stable = false;  // both loops
  // The continuous controller (continuous ESO and law) as a state space with
  // inputs [r, y, v] and output u, the same structure as DiscreteController
  // (sampled_closed_loop.h), for the QLC engine and the report.
  lti::StateSpace continuous_controller;
  DiscreteController controller;
};

// plant_tf: the plant (relative degree n >= 1); plant_ss: its realization (for
// the closed-loop check). Throws NumericalError for b0 = 0, an improper plant,
// or when no ratio up to max_observer_bandwidth_ratio stabilizes the loop
// with the real plant (then the message gives the unstable eigenvalue).
AdrcDesign DesignAdrc(const lti::TransferFunction& plant_tf, const lti::StateSpace& plant_ss,
                      double sample_time, const Saturation& limits, double wc,
                      const AdrcOptions& options = {});

}  // namespace qlcc::design
