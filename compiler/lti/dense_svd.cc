#include "compiler/lti/dense_decompositions.h"

#include "compiler/lti/numerical_error.h"

namespace qlcc::lti {

namespace {

// JacobiSVD stops at once on a non-finite entry and leaves its singular
// values unset (uninitialized memory, not NaN): refused here instead.
template <typename Matrix>
void RequireFinite(const Matrix& A, const char* what) {
  if (!A.allFinite())
    throw NumericalError(std::string(what) + " of a matrix with a non-finite entry",
                         "the model's coefficients overflow double arithmetic: rescale its units");
}

}  // namespace

Eigen::VectorXd SingularValues(const Eigen::MatrixXd& A) {
  RequireFinite(A, "singular values");
  return Eigen::JacobiSVD<Eigen::MatrixXd>(A).singularValues();
}

Eigen::VectorXd SingularValues(const Eigen::MatrixXcd& A) {
  RequireFinite(A, "singular values");
  return Eigen::JacobiSVD<Eigen::MatrixXcd>(A).singularValues();
}

SvdSolution SvdSolve(const Eigen::MatrixXd& A, const Eigen::VectorXd& b) {
  RequireFinite(A, "an SVD solve");
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeThinU | Eigen::ComputeThinV);
  return {svd.singularValues(), svd.solve(b)};
}

}  // namespace qlcc::lti
