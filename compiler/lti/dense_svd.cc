#include "compiler/lti/dense_decompositions.h"

namespace qlcc::lti {

Eigen::VectorXd SingularValues(const Eigen::MatrixXd& A) {
  return Eigen::JacobiSVD<Eigen::MatrixXd>(A).singularValues();
}

Eigen::VectorXd SingularValues(const Eigen::MatrixXcd& A) {
  return Eigen::JacobiSVD<Eigen::MatrixXcd>(A).singularValues();
}

SvdSolution SvdSolve(const Eigen::MatrixXd& A, const Eigen::VectorXd& b) {
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeThinU | Eigen::ComputeThinV);
  return {svd.singularValues(), svd.solve(b)};
}

}  // namespace qlcc::lti
