#include "compiler/lti/lqr.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "compiler/lti/controllability.h"
#include "compiler/lti/dense_decompositions.h"
#include "compiler/lti/eigenvalues.h"
#include "compiler/lti/numerical_error.h"
#include "compiler/lti/slicot.h"

namespace qlcc::lti {

LqrResult SolveLqr(const Eigen::Ref<const Eigen::MatrixXd>& A,
                   const Eigen::Ref<const Eigen::MatrixXd>& B,
                   const Eigen::Ref<const Eigen::MatrixXd>& Q,
                   const Eigen::Ref<const Eigen::MatrixXd>& R) {
  const int n = static_cast<int>(A.rows());
  const int m = static_cast<int>(B.cols());
  if (A.cols() != n || B.rows() != n || Q.rows() != n || Q.cols() != n || R.rows() != m ||
      R.cols() != m)
    throw std::logic_error("SolveLqr: A n x n, B n x m, Q n x n and R m x m required");
  if (!A.allFinite() || !B.allFinite() || !Q.allFinite() || !R.allFinite())
    throw NumericalError("LQR with NaN or infinite data", "check the model and the weights");

  const Eigen::MatrixXd r = 0.5 * (R + R.transpose());
  const Eigen::LLT<Eigen::MatrixXd> r_chol(r);
  if (m > 0 && r_chol.info() != Eigen::Success)
    throw NumericalError("LQR: the input weight R is not positive definite",
                         "give every input a positive weight");
  const Eigen::MatrixXd q = 0.5 * (Q + Q.transpose());
  if (n > 0) {
    const double q_min = SymmetricEigenvalues(q)(0);
    if (q_min < -1e-12 * std::max(1.0, q.norm()))
      throw NumericalError(
          fmt::format("LQR: the state weight Q is not positive semidefinite (eigenvalue {:.6g})",
                      q_min),
          "use a state weight such as C'C or a diagonal with non-negative entries");
  }
  LqrResult result;
  if (n == 0) {
    result.K = Eigen::MatrixXd(m, 0);
    result.P = Eigen::MatrixXd(0, 0);
    return result;
  }

  // Stabilizability: every mode with Re >= 0 must be controllable.
  const Eigen::VectorXcd uncontrollable = UncontrollableEigenvalues(A, B);
  for (Eigen::Index i = 0; i < uncontrollable.size(); ++i) {
    if (uncontrollable(i).real() >= 0.0) {
      throw NumericalError(
          fmt::format("(A, B) is not stabilizable: the unstable pole at {} is uncontrollable",
                      FormatEigenvalue(uncontrollable(i))),
          "no state feedback can stabilize that mode; change the actuator or the model");
    }
  }

  // A'X + XA + Q - X G X = 0 with G = B R^-1 B' (SB02MD, Laub's Schur method).
  Eigen::MatrixXd a = A;
  Eigen::MatrixXd g = B * r_chol.solve(B.transpose());
  g = 0.5 * (g + g.transpose());
  Eigen::MatrixXd x = q;
  double rcond = 0.0;
  const int n2 = 2 * n;
  std::vector<double> wr(n2), wi(n2);
  Eigen::MatrixXd s(n2, n2), u(n2, n2);
  std::vector<int> iwork(n2), bwork(n2);
  const int ldwork = std::max(2, 6 * n) * 4 + n2 * n2;
  std::vector<double> dwork(ldwork);
  int info = 0;
  sb02md_("C", "D", "U", "G", "S", &n, a.data(), &n, g.data(), &n, x.data(), &n, &rcond, wr.data(),
          wi.data(), s.data(), &n2, u.data(), &n2, iwork.data(), dwork.data(), &ldwork,
          bwork.data(), &info, 1, 1, 1, 1, 1);
  if (info < 0) throw std::logic_error(fmt::format("SB02MD: illegal argument {}", -info));
  if (info == 4) {
    throw NumericalError(
        "LQR: the Hamiltonian matrix has eigenvalues on the imaginary axis (a mode on the "
        "imaginary axis is not seen by the state weight Q)",
        "make (Q, A) detectable: weight every marginally stable mode in Q");
  }
  if (info != 0) {
    throw NumericalError(
        fmt::format("LQR: the Riccati solver (SLICOT SB02MD) failed, info = {} (rcond = {:.3g})",
                    info, rcond),
        "the problem is badly scaled or nearly unstabilizable; rescale states and weights");
  }
  result.P = 0.5 * (x + x.transpose());
  result.K = r_chol.solve(B.transpose() * result.P);
  const Eigen::MatrixXd residual = A.transpose() * result.P + result.P * A -
                                   result.P * B * result.K + q;
  const double q_norm = q.norm();
  result.riccati_residual = residual.norm() / (q_norm > 0.0 ? q_norm : 1.0);

  const Eigen::VectorXcd closed = Eigenvalues(A - B * result.K);
  for (Eigen::Index i = 0; i < closed.size(); ++i) {
    if (!(closed(i).real() < 0.0)) {
      throw NumericalError(
          fmt::format("LQR: the Riccati solution does not stabilize the loop (closed-loop pole at "
                      "{})",
                      FormatEigenvalue(closed(i))),
          "make (Q, A) detectable: weight every unstable mode in Q");
    }
  }
  return result;
}

}  // namespace qlcc::lti
