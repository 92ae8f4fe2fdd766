#pragma once
// Continuous-time LQR: minimise int x'Qx + u'Ru, from the stabilizing
// solution P of A'P + PA - P B R^-1 B' P + Q = 0 (SLICOT SB02MD).
#include <Eigen/Dense>

namespace qlcc::lti {

struct LqrResult {
  Eigen::MatrixXd K;  // R^-1 B' P, u = -K x
  Eigen::MatrixXd P;
  double riccati_residual = 0.0;  // ||A'P + PA - PBR^-1B'P + Q||_F / ||Q||_F
};
// Throws NumericalError when (A, B) is not stabilizable (the message names the
// uncontrollable unstable pole), when R is not positive definite or Q not
// positive semidefinite, or when the solution does not stabilize A - B K
// ((Q, A) not detectable). Throws std::logic_error on mismatched sizes.
LqrResult SolveLqr(const Eigen::Ref<const Eigen::MatrixXd>& A,
                   const Eigen::Ref<const Eigen::MatrixXd>& B,
                   const Eigen::Ref<const Eigen::MatrixXd>& Q,
                   const Eigen::Ref<const Eigen::MatrixXd>& R);

}  // namespace qlcc::lti
