#include "compiler/lti/stationary_variance.h"

#include <algorithm>

#include "compiler/lti/balance_realization.h"
#include "compiler/lti/lyapunov.h"

namespace qlcc::lti {

Eigen::VectorXd StationaryOutputVariances(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q,
                                          const Eigen::MatrixXd& C) {
  // The noise's size per state, as the input column the balancing weighs.
  const Eigen::VectorXd noise = Q.diagonal().cwiseAbs().cwiseSqrt();
  const Eigen::VectorXd d = BalancingScale({A, noise, C, Eigen::MatrixXd::Zero(C.rows(), 1)});
  const Eigen::VectorXd inv = d.cwiseInverse();
  const Eigen::MatrixXd At = (inv.asDiagonal() * A * d.asDiagonal()).transpose();
  const Eigen::MatrixXd Qb = inv.asDiagonal() * Q * inv.asDiagonal();
  Eigen::VectorXd var(C.rows());
  for (Eigen::Index i = 0; i < C.rows(); ++i) {
    const Eigen::RowVectorXd c = C.row(i) * d.asDiagonal();
    // A_b' W A_b - W + c' c = 0: the discrete equation in A_b'.
    const Eigen::MatrixXd W = SolveDiscreteLyapunov(At, c.transpose() * c);
    var(i) = std::max(0.0, Qb.cwiseProduct(W).sum());
  }
  return var;
}

}  // namespace qlcc::lti
