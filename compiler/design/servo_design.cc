#include "compiler/design/servo_design.h"

#include <algorithm>
#include <cmath>
#include <complex>

#include "compiler/lti/dense_decompositions.h"
#include "compiler/lti/eigenvalues.h"
#include "compiler/lti/numerical_error.h"
#include "compiler/lti/pole_placement.h"
#include "compiler/design/pole_selection.h"

namespace qlcc::design {

RestPoint SampledRestPointPerUnitOutput(const lti::DiscreteStateSpace& plant) {
  const int n = plant.order();
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n + 1, n + 1);
  M.topLeftCorner(n, n) = plant.A - Eigen::MatrixXd::Identity(n, n);
  M.topRightCorner(n, 1) = plant.B.col(0);
  M.bottomLeftCorner(1, n) = plant.C.row(0);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n + 1);
  rhs(n) = 1.0;
  if (!lti::FullPivLuInvertible(M)) {
    throw NumericalError("the plant has a zero at s = 0: no constant input holds a constant "
                         "non-zero output",
                         "a step reference cannot be tracked by this plant");
  }
  const Eigen::VectorXd sol = lti::FullPivLuSolve(M, rhs);
  RestPoint rest;
  rest.x = sol.head(n);
  rest.u = sol(n);
  return rest;
}

namespace {

// What both servos share once K and k_i are placed (d.k_i checked non-zero):
// the current observer, eig(Ad - L (C Ad)) = exp(observer_poles T) by
// duality on d.plant_zoh, and the back-calculation gain from the tracking
// time T_t = 1 / (anti_windup_ratio |slowest target pole|).
void PlaceObserverAndAntiWindup(double T, const Eigen::Ref<const Eigen::VectorXcd>& poles,
                                const Eigen::Ref<const Eigen::VectorXcd>& observer_poles, const ServoOptions& options,
                                ServoDesign& d) {
  if (d.k_i == 0.0) {
    throw NumericalError("the integral gain is zero: the integrator is not controllable",
                         "the plant has a zero at s = 0");
  }
  const Eigen::MatrixXd& Ad = d.plant_zoh.A;
  const Eigen::MatrixXd CAd = d.plant_zoh.C.row(0) * Ad;
  d.observer_poles_s = observer_poles;
  d.observer_poles_z = MapPolesToDiscrete(observer_poles, T);
  const Eigen::MatrixXd Lt = lti::PlacePoles(Ad.transpose(), CAd.transpose(), d.observer_poles_z);
  d.L = Lt.transpose().col(0);
  d.achieved_observer_poles_z = lti::Eigenvalues(Ad - d.L * CAd);
  double slowest = std::abs(poles(0));
  for (Eigen::Index i = 0; i < poles.size(); ++i) slowest = std::min(slowest, std::abs(poles(i)));
  const double tracking_time = 1.0 / (options.anti_windup_ratio * slowest);
  d.k_aw = (1.0 - std::exp(-T / tracking_time)) / d.k_i;
}

// The servo of a loop whose command acts one sample late (ServoOptions::
// computation_delay). Plant x_{k+1} = Ad x_k + Bd w_k, w_{k+1} = v_k. The
// controller's states are the predicted estimate xbar (n), w (the command
// being applied) and the integrator eta:
//   xhat_k   = (I - L C) xbar_k + L y_k                  (current observer)
//   u_k      = -K xhat_k - k_w w_k + k_i eta_k
//   xbar_k+1 = Ad xhat_k + Bd w_k,  w_k+1 = v_k,  eta_k+1 = eta_k + T (r_k - y_k) + k_aw (v_k - u_k)
// [K, k_w, -k_i] places [[Ad, Bd, 0], [0, 0, 0], [-T C, 0, 1]] with input
// [0; 1; 0] at exp(poles T) and z = 0; the estimation error obeys
// e+ = Ad (I - L C) e as without the delay, so L is placed the same way.
ServoDesign DelayedServo(ServoDesign d, double T, const Saturation& limits,
                         const Eigen::Ref<const Eigen::VectorXcd>& poles,
                         const Eigen::Ref<const Eigen::VectorXcd>& observer_poles, const ServoOptions& options) {
  const int n = d.plant_zoh.order();
  const Eigen::MatrixXd& Ad = d.plant_zoh.A;
  const Eigen::VectorXd Bd = d.plant_zoh.B.col(0);
  const Eigen::RowVectorXd C = d.plant_zoh.C.row(0);
  Eigen::MatrixXd A_aug = Eigen::MatrixXd::Zero(n + 2, n + 2);
  A_aug.topLeftCorner(n, n) = Ad;
  A_aug.block(0, n, n, 1) = Bd;
  A_aug.block(n + 1, 0, 1, n) = -T * C;
  A_aug(n + 1, n + 1) = 1.0;
  Eigen::MatrixXd B_aug = Eigen::MatrixXd::Zero(n + 2, 1);
  B_aug(n, 0) = 1.0;
  d.poles_s = poles;
  d.poles_z = Eigen::VectorXcd::Zero(n + 2);
  d.poles_z.head(n + 1) = MapPolesToDiscrete(poles, T);
  const Eigen::MatrixXd F = lti::PlacePoles(A_aug, B_aug, d.poles_z);
  d.achieved_poles_z = lti::Eigenvalues(A_aug - B_aug * F);
  d.K = options.gain_boost * F.block(0, 0, 1, n);
  d.k_w = options.gain_boost * F(0, n);
  d.k_i = -options.gain_boost * F(0, n + 1);
  PlaceObserverAndAntiWindup(T, poles, observer_poles, options, d);

  const Eigen::MatrixXd I_LC = Eigen::MatrixXd::Identity(n, n) - d.L * C;
  DiscreteController& c = d.controller;
  c.architecture = Architecture::kServo;
  c.sample_time = T;
  c.limits = limits;
  const int w = n, eta = n + 1;
  c.Cc = Eigen::RowVectorXd::Zero(n + 2);
  c.Cc.head(n) = -d.K * I_LC;
  c.Cc(w) = -d.k_w;
  c.Cc(eta) = d.k_i;
  c.Dr = 0.0;
  c.Dy = -(d.K * d.L)(0);
  c.Ac = Eigen::MatrixXd::Zero(n + 2, n + 2);
  c.Ac.topLeftCorner(n, n) = Ad * I_LC;
  c.Ac.block(0, w, n, 1) = Bd;
  c.Ac.row(eta) = -d.k_aw * c.Cc;
  c.Ac(eta, eta) += 1.0;
  c.Br = Eigen::VectorXd::Zero(n + 2);
  c.Br(eta) = T;
  c.By = Eigen::VectorXd::Zero(n + 2);
  c.By.head(n) = Ad * d.L;
  c.By(eta) = -T - d.k_aw * c.Dy;
  c.Bv = Eigen::VectorXd::Zero(n + 2);
  c.Bv(w) = 1.0;
  c.Bv(eta) = d.k_aw;

  // At rest at y = 1: the plant at its rest state, w = its rest input.
  const RestPoint rest = SampledRestPointPerUnitOutput(d.plant_zoh);
  c.init_per_y = Eigen::VectorXd::Zero(n + 2);
  c.init_per_y.head(n) = rest.x;
  c.init_per_y(w) = rest.u;
  c.init_per_y(eta) = (rest.u + (d.K * rest.x)(0) + d.k_w * rest.u) / d.k_i;
  c.state_names.clear();
  for (int i = 0; i < n; ++i) c.state_names.push_back("xhat" + std::to_string(i + 1));
  c.state_names.push_back("u_prev");
  c.state_names.push_back("eta");
  return d;
}

}  // namespace

ServoDesign DesignServo(const lti::StateSpace& plant, double sample_time,
                        const Saturation& limits, const Eigen::Ref<const Eigen::VectorXcd>& poles,
                        const Eigen::Ref<const Eigen::VectorXcd>& observer_poles,
                        const ServoOptions& options) {
  const int n = plant.order();
  if (plant.B.cols() != 1 || plant.C.rows() != 1) {
    throw NumericalError("the servo design needs a single-input single-output plant");
  }
  if (plant.D.size() != 0 && plant.D.norm() != 0.0) {
    throw NumericalError("the plant has a direct feedthrough D != 0",
                         "the servo design needs a strictly proper plant");
  }
  if (poles.size() != n + 1 || observer_poles.size() != n) {
    throw NumericalError("DesignServo: expected n + 1 closed-loop and n observer poles");
  }
  if (!(sample_time > 0.0)) throw NumericalError("DesignServo: sample time must be > 0");
  const double T = sample_time;

  ServoDesign d;
  d.plant_zoh = lti::DiscretizeZoh(plant, T);
  const Eigen::MatrixXd& Ad = d.plant_zoh.A;
  const Eigen::VectorXd Bd = d.plant_zoh.B.col(0);
  const Eigen::RowVectorXd C = d.plant_zoh.C.row(0);
  if (options.computation_delay) return DelayedServo(d, T, limits, poles, observer_poles, options);

  // State feedback with the discrete integrator.
  Eigen::MatrixXd A_aug = Eigen::MatrixXd::Zero(n + 1, n + 1);
  A_aug.topLeftCorner(n, n) = Ad;
  A_aug.block(n, 0, 1, n) = -T * C;
  A_aug(n, n) = 1.0;
  Eigen::MatrixXd B_aug = Eigen::MatrixXd::Zero(n + 1, 1);
  B_aug.topRows(n) = Bd;
  d.poles_s = poles;
  d.poles_z = MapPolesToDiscrete(poles, T);
  const Eigen::MatrixXd F = lti::PlacePoles(A_aug, B_aug, d.poles_z);
  d.achieved_poles_z = lti::Eigenvalues(A_aug - B_aug * F);
  d.K = options.gain_boost * F.block(0, 0, 1, n);
  d.k_i = -options.gain_boost * F(0, n);
  PlaceObserverAndAntiWindup(T, poles, observer_poles, options, d);

  // The realization (header comment).
  const Eigen::MatrixXd I_LC = Eigen::MatrixXd::Identity(n, n) - d.L * C;
  DiscreteController& c = d.controller;
  c.architecture = Architecture::kServo;
  c.sample_time = T;
  c.limits = limits;
  c.Cc = Eigen::RowVectorXd::Zero(n + 1);
  c.Cc.head(n) = -d.K * I_LC;
  c.Cc(n) = d.k_i;
  c.Dr = 0.0;
  c.Dy = -(d.K * d.L)(0);
  c.Ac = Eigen::MatrixXd::Zero(n + 1, n + 1);
  c.Ac.topLeftCorner(n, n) = Ad * I_LC;
  c.Ac.row(n) = -d.k_aw * c.Cc;
  c.Ac(n, n) += 1.0;
  c.Br = Eigen::VectorXd::Zero(n + 1);
  c.Br(n) = T;
  c.By = Eigen::VectorXd::Zero(n + 1);
  c.By.head(n) = Ad * d.L;
  c.By(n) = -T - d.k_aw * c.Dy;
  c.Bv = Eigen::VectorXd::Zero(n + 1);
  c.Bv.head(n) = Bd;
  c.Bv(n) = d.k_aw;

  const RestPoint rest = SampledRestPointPerUnitOutput(d.plant_zoh);
  c.init_per_y = Eigen::VectorXd::Zero(n + 1);
  c.init_per_y.head(n) = rest.x;
  c.init_per_y(n) = (rest.u + (d.K * rest.x)(0)) / d.k_i;
  c.state_names.clear();
  for (int i = 0; i < n; ++i) c.state_names.push_back("xhat" + std::to_string(i + 1));
  c.state_names.push_back("eta");
  return d;
}

}  // namespace qlcc::design
