#include "compiler/design/integrator_rest_state.h"

#include <cmath>

#include "compiler/lti/dense_decompositions.h"

namespace qlcc::design {

Eigen::VectorXd IntegratorRestState(const Eigen::MatrixXd& A, const Eigen::RowVectorXd& C, double u) {
  const Eigen::Index n = A.rows();
  if (n == 0 || u == 0.0) return Eigen::VectorXd::Zero(n);
  const Eigen::MatrixXd null = lti::FullPivLuKernel(Eigen::MatrixXd(Eigen::MatrixXd::Identity(n, n) - A));
  if (null.cols() < 1) return Eigen::VectorXd::Zero(n);
  const double seen = C.dot(null.col(0));
  if (!(std::abs(seen) > 1e-12 * C.norm() * null.col(0).norm())) return Eigen::VectorXd::Zero(n);
  return null.col(0) * (u / seen);
}

}  // namespace qlcc::design
