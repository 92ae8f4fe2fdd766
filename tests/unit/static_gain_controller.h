#pragma once
// The controllers of the hand-checked loops, as DiscreteControllers: the
// static gain u = k (r - y) without states, and a PI without anti-windup.
#include "compiler/controller/discrete_controller.h"

namespace qlcc {

inline DiscreteController StaticGain(double k, double T, Saturation limits) {
  DiscreteController c;
  c.sample_time = T;
  c.Ac.resize(0, 0);
  c.Br.resize(0);
  c.By.resize(0);
  c.Bv.resize(0);
  c.Cc.resize(0);
  c.Dr = k;
  c.Dy = -k;
  c.limits = limits;
  return c;
}

// u = kp (r - y) + ki x, x+ = x + T (r - y); the state starts at 0.
inline DiscreteController DiscretePi(double kp, double ki, double T, Saturation limits) {
  DiscreteController c;
  c.sample_time = T;
  c.Ac = Eigen::MatrixXd::Identity(1, 1);
  c.Br = Eigen::VectorXd::Constant(1, T);
  c.By = Eigen::VectorXd::Constant(1, -T);
  c.Bv = Eigen::VectorXd::Zero(1);
  c.Cc = Eigen::RowVectorXd::Constant(1, ki);
  c.Dr = kp;
  c.Dy = -kp;
  c.limits = limits;
  c.state_names = {"integral"};
  return c;
}

}  // namespace qlcc
