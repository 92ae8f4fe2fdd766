#pragma once
// Exact discretization of continuous-time models (matrix exponential).
#include <Eigen/Dense>

#include "compiler/lti/state_space.h"

namespace qlcc::lti {

struct DiscreteStateSpace {
  Eigen::MatrixXd A, B, C, D;
  double sample_time = 0.0;
  int order() const { return static_cast<int>(A.rows()); }
};

// Zero-order hold: Ad = e^{A T}, Bd = int_0^T e^{A s} ds B, from the
// exponential of [[A, B], [0, 0]] T. Exact for piecewise-constant inputs.
DiscreteStateSpace DiscretizeZoh(const StateSpace& sys, double sample_time);

// The sampled plant whose input is applied one sample late (a computation
// delay: the command computed from y_k is held from t_{k+1}): the state
// [x; w] with w_k = u_{k-1},
//   [x; w]_{k+1} = [[A, B], [0, 0]] [x; w]_k + [0; 1] u_k,  y_k = [C, D] [x; w]_k.
// SISO (asserted).
DiscreteStateSpace WithOneSampleInputDelay(const DiscreteStateSpace& sys);
// Bilinear (Tustin) transform, s = (2/T)(z-1)/(z+1).
DiscreteStateSpace DiscretizeTustin(const StateSpace& sys, double sample_time);

// Exact sampling of x' = A x + B w with w unit-intensity white noise:
// x_{k+1} = Ad x_k + v_k, v_k ~ N(0, Qd), Qd = int_0^T e^{A s} B B^T e^{A^T s} ds
// (Van Loan's method).
struct StochasticDiscretization {
  Eigen::MatrixXd Ad;
  Eigen::MatrixXd Qd;
};
StochasticDiscretization DiscretizeWhiteNoise(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                              const Eigen::Ref<const Eigen::MatrixXd>& B,
                                              double sample_time);

}  // namespace qlcc::lti
