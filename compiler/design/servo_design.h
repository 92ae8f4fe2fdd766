#pragma once
// Quasilinear servo loop designed directly in discrete time (qlc-theory.md
// section 6): state feedback with integral action on the ZOH-sampled plant,
//
//   plant     x_{k+1} = Ad x_k + Bd v_k,  y_k = C x_k        (Ad = e^{A T}, exact ZOH)
//   integral  eta_{k+1} = eta_k + T (r_k - y_k) + k_aw (v_k - u_k)
//   law       u_k = -K xbar_k + k_i eta_k,  v_k = sat(u_k)
//
// K and k_i by pole placement (lti::PlacePoles, SB01BD) on the augmented pair
//
//   A_aug = [Ad, 0; -T C, 1],  B_aug = [Bd; 0],  F = [K, -k_i],
//   eig(A_aug - B_aug F) = exp(s_i T)            (s_i the continuous target poles),
//
// and the unmeasured plant state from a CURRENT-form Luenberger observer
// (uses y_k in u_k: one sample less delay than the predictor form):
//
//   xbar_k    = xhat_k + L (y_k - C xhat_k)          (measurement update)
//   xhat_{k+1} = Ad xbar_k + Bd v_k                  (time update, driven by the
//                                                     SATURATED v: no observer windup)
//
// with L^T = PlacePoles(Ad^T, (C Ad)^T, exp(o_i T)), since the estimation error
// obeys e_{k+1} = (Ad - Ad L C) e_k = Ad (I - L C) e_k, whose eigenvalues are
// those of Ad - L C Ad.
//
// Integrator anti-windup by back-calculation, k_aw = (1 - exp(-T / T_t)) / k_i
// with tracking time constant T_t: while saturated the integrator is pulled
// towards the value that makes u = v, at rate 1/T_t. Unsaturated, v = u and the
// term vanishes, so the linear design is untouched.
//
// As a DiscreteController (x = [xhat; eta], n + 1 states, Dr = 0):
//
//   u  = [-K (I - L C), k_i] x - K L y
//   x+ = [Ad (I - L C), 0; -k_aw Cc(row)] x + [0; T] r + [Ad L; -T - k_aw Dy] y + [Bd; k_aw] v
//
// where the last row of Ac is e_eta^T - k_aw Cc. Bumpless start: at rest at y0
// (r = y0) the plant sits at its equilibrium x0 with input u0, solved from
// [Ad - I, Bd; C, 0] [x0; u0] = [0; y0]; xhat = x0 and eta0 = (u0 + K x0)/k_i.
#include <string>

#include <Eigen/Dense>

#include "compiler/controller/discrete_controller.h"
#include "compiler/lti/discretize.h"
#include "compiler/lti/state_space.h"
#include "compiler/spec/spec.h"

namespace qlcc::design {

struct ServoOptions {
  // Anti-windup tracking time constant T_t = 1/(ratio * |slowest target pole|):
  // the integrator is reset about as fast as the loop moves.
  double anti_windup_ratio = 1.0;
  // Intent "boost" (section 6): K and k_i multiplied by 1/N after placement,
  // so that the QUASILINEAR loop (v = N u) has the requested poles.
  double gain_boost = 1.0;
  // A computation delay of one sample (implementation.computation_delay): the
  // plant receives v_{k-1} over [t_k, t_{k+1}). The controller then keeps that
  // command as a state w (it knows it exactly), predicts the plant with it,
  // and feeds it back: u = -K xhat - k_w w + k_i eta, placed on the plant
  // augmented by w with one more pole, at z = 0 (the delay's own).
  bool computation_delay = false;
};

struct ServoDesign {
  Eigen::RowVectorXd K;  // 1 x n, on the plant's realization
  double k_i = 0.0;      // integral gain (u = -K x + k_i eta)
  Eigen::VectorXd L;     // n, current-observer gain
  double k_aw = 0.0;     // back-calculation gain
  double k_w = 0.0;      // with a computation delay: the gain on the command being applied
  Eigen::VectorXcd poles_s;           // requested continuous poles (n + 1)
  Eigen::VectorXcd poles_z;           // requested discrete poles exp(s T)
  Eigen::VectorXcd achieved_poles_z;  // eig(A_aug - B_aug F)
  Eigen::VectorXcd observer_poles_s;  // requested (n)
  Eigen::VectorXcd observer_poles_z;
  Eigen::VectorXcd achieved_observer_poles_z;  // eig(Ad - L C Ad)
  lti::DiscreteStateSpace plant_zoh;
  DiscreteController controller;
};

// plant: continuous SISO, strictly proper, order n; poles: n + 1 continuous
// target poles (conjugate pairs adjacent); observer_poles: n. Throws
// NumericalError when the sampled pair is not controllable / observable (with
// the offending pole), when the plant has a zero at s = 0 (no step can be
// held), or for a non-strictly-proper plant.
ServoDesign DesignServo(const lti::StateSpace& plant, double sample_time,
                        const Saturation& limits, const Eigen::Ref<const Eigen::VectorXcd>& poles,
                        const Eigen::Ref<const Eigen::VectorXcd>& observer_poles,
                        const ServoOptions& options = {});

// The equilibrium of the sampled plant holding y = 1: [x0; u0] solving
// [Ad - I, Bd; C, 0] [x0; u0] = [0; 1]. Throws NumericalError when the system
// is singular (a transmission zero at z = 1, i.e. at s = 0).
struct RestPoint {
  Eigen::VectorXd x;
  double u = 0.0;
};
RestPoint SampledRestPointPerUnitOutput(const lti::DiscreteStateSpace& plant);

}  // namespace qlcc::design
