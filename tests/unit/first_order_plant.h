#pragma once
// The first-order plant b / (s + a) of the hand-checked loops, as a state
// space (x' = -a x + b u, y = x).
#include "compiler/lti/state_space.h"

namespace qlcc {

inline lti::StateSpace FirstOrderStateSpace(double a, double b) {
  lti::StateSpace p;
  p.A = Eigen::MatrixXd::Constant(1, 1, -a);
  p.B = Eigen::MatrixXd::Constant(1, 1, b);
  p.C = Eigen::MatrixXd::Constant(1, 1, 1.0);
  p.D = Eigen::MatrixXd::Zero(1, 1);
  return p;
}

}  // namespace qlcc
