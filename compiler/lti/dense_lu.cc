#include "compiler/lti/dense_decompositions.h"

namespace qlcc::lti {

Eigen::MatrixXd LuInverse(const Eigen::MatrixXd& A) { return A.inverse(); }

Eigen::MatrixXcd LuInverse(const Eigen::MatrixXcd& A) { return A.inverse(); }

double LuDeterminant(const Eigen::MatrixXd& A) { return Eigen::PartialPivLU<Eigen::MatrixXd>(A).determinant(); }

Eigen::VectorXd LuSolve(const Eigen::MatrixXd& A, const Eigen::VectorXd& b) { return A.partialPivLu().solve(b); }

Eigen::MatrixXd LuSolve(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) { return A.partialPivLu().solve(B); }

Eigen::VectorXcd LuSolve(const Eigen::MatrixXcd& A, const Eigen::VectorXcd& b) { return A.partialPivLu().solve(b); }

Eigen::MatrixXcd LuSolve(const Eigen::MatrixXcd& A, const Eigen::MatrixXcd& B) { return A.partialPivLu().solve(B); }

Eigen::VectorXd FullPivLuSolve(const Eigen::MatrixXd& A, const Eigen::VectorXd& b) { return A.fullPivLu().solve(b); }

Eigen::MatrixXd FullPivLuSolve(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) { return A.fullPivLu().solve(B); }

Eigen::VectorXcd FullPivLuSolve(const Eigen::MatrixXcd& A, const Eigen::VectorXcd& b) {
  return A.fullPivLu().solve(b);
}

bool FullPivLuInvertible(const Eigen::MatrixXd& A) { return Eigen::FullPivLU<Eigen::MatrixXd>(A).isInvertible(); }

Eigen::MatrixXd FullPivLuKernel(const Eigen::MatrixXd& A) { return Eigen::FullPivLU<Eigen::MatrixXd>(A).kernel(); }

}  // namespace qlcc::lti
