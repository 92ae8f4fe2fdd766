#pragma once
// Lyapunov equations (SLICOT SB03MD).
#include <Eigen/Dense>

namespace qlcc::lti {

// Solves A X + X A^T + Q = 0 for symmetric Q (n x n). Throws NumericalError
// when A has eigenvalues with lambda_i + lambda_j = 0 (no unique solution).
Eigen::MatrixXd SolveContinuousLyapunov(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                        const Eigen::Ref<const Eigen::MatrixXd>& Q);
// Solves A X A^T - X + Q = 0. Throws NumericalError when lambda_i lambda_j = 1.
Eigen::MatrixXd SolveDiscreteLyapunov(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                      const Eigen::Ref<const Eigen::MatrixXd>& Q);

}  // namespace qlcc::lti
