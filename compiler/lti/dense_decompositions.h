#pragma once
// Eigen's dense decompositions behind plain functions, each family compiled
// once in its own translation unit (dense_eigensolvers.cc, dense_svd.cc,
// dense_lu.cc, matrix_exponential.cc). Instantiating one of them costs 3 to
// 25 s of compile time in every translation unit that does it (EigenSolver
// the most); the rest of the code base and the tests call these instead.
//
// Each function is exactly the Eigen call named in its comment, on dynamic
// sizes, so its results are bit for bit those of writing that call inline.
// Sizes are the caller's to get right (Eigen asserts them in debug builds).
#include <Eigen/Dense>

namespace qlcc::lti {

// Eigen::EigenSolver<MatrixXd>(A, false).eigenvalues(): the real Schur form
// of A as given, without balancing (for badly scaled matrices prefer
// Eigenvalues() of eigenvalues.h, LAPACK's balanced DGEEV).
Eigen::VectorXcd SchurEigenvalues(const Eigen::MatrixXd& A);

// Eigen::EigenSolver<MatrixXd>(A): eigenvalues and eigenvectors (columns).
struct EigenPairs {
  Eigen::VectorXcd values;
  Eigen::MatrixXcd vectors;
};
EigenPairs EigenDecomposition(const Eigen::MatrixXd& A);

// Eigen::SelfAdjointEigenSolver<MatrixXd>(A): eigenvalues in ascending order
// and orthonormal eigenvectors, of the lower triangle of the symmetric A.
struct SymmetricEigenPairs {
  Eigen::VectorXd values;
  Eigen::MatrixXd vectors;
};
SymmetricEigenPairs SymmetricEigenDecomposition(const Eigen::MatrixXd& A);
// The values alone (computed as above, so they equal .values).
Eigen::VectorXd SymmetricEigenvalues(const Eigen::MatrixXd& A);

// Eigen::JacobiSVD<...>(A).singularValues(), descending.
Eigen::VectorXd SingularValues(const Eigen::MatrixXd& A);
Eigen::VectorXd SingularValues(const Eigen::MatrixXcd& A);
// Eigen::JacobiSVD<MatrixXd>(A, ComputeThinU | ComputeThinV): the singular
// values and the least-squares solution svd.solve(b).
struct SvdSolution {
  Eigen::VectorXd singular_values;
  Eigen::VectorXd x;
};
SvdSolution SvdSolve(const Eigen::MatrixXd& A, const Eigen::VectorXd& b);

// A.exp() of unsupported/Eigen/MatrixFunctions (scaling and squaring with a
// Pade approximant).
Eigen::MatrixXd MatrixExponential(const Eigen::MatrixXd& A);

// Partial pivoting LU (Eigen::PartialPivLU): A.inverse(), A.determinant()
// through the factorization, and A.partialPivLu().solve(b).
Eigen::MatrixXd LuInverse(const Eigen::MatrixXd& A);
Eigen::MatrixXcd LuInverse(const Eigen::MatrixXcd& A);
double LuDeterminant(const Eigen::MatrixXd& A);
Eigen::VectorXd LuSolve(const Eigen::MatrixXd& A, const Eigen::VectorXd& b);
Eigen::MatrixXd LuSolve(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B);
Eigen::VectorXcd LuSolve(const Eigen::MatrixXcd& A, const Eigen::VectorXcd& b);
Eigen::MatrixXcd LuSolve(const Eigen::MatrixXcd& A, const Eigen::MatrixXcd& B);

// Full pivoting LU (Eigen::FullPivLU): A.fullPivLu().solve(b), whether A is
// invertible (at Eigen's default threshold), and a basis of the null space
// (lu.kernel(), one column per dimension; a single zero column when A is
// invertible, as Eigen returns it).
Eigen::VectorXd FullPivLuSolve(const Eigen::MatrixXd& A, const Eigen::VectorXd& b);
Eigen::MatrixXd FullPivLuSolve(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B);
Eigen::VectorXcd FullPivLuSolve(const Eigen::MatrixXcd& A, const Eigen::VectorXcd& b);
bool FullPivLuInvertible(const Eigen::MatrixXd& A);
Eigen::MatrixXd FullPivLuKernel(const Eigen::MatrixXd& A);

}  // namespace qlcc::lti
