#include "compiler/lti/lyapunov.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

#include "compiler/lti/eigenvalues.h"
#include "compiler/lti/numerical_error.h"
#include "compiler/lti/slicot.h"

namespace qlcc::lti {
namespace {

enum class Time { kContinuous, kDiscrete };

// The pair of eigenvalues closest to violating uniqueness: lambda_i + lambda_j
// = 0 (continuous) or lambda_i lambda_j = 1 (discrete), for the message.
std::string ClosestResonance(const Eigen::VectorXcd& lambda, Time time) {
  double best = std::numeric_limits<double>::infinity();
  Eigen::Index bi = 0, bj = 0;
  for (Eigen::Index i = 0; i < lambda.size(); ++i) {
    for (Eigen::Index j = i; j < lambda.size(); ++j) {
      const double gap = time == Time::kContinuous ? std::abs(lambda(i) + lambda(j))
                                                   : std::abs(lambda(i) * lambda(j) - 1.0);
      if (gap < best) best = gap, bi = i, bj = j;
    }
  }
  if (lambda.size() == 0) return "";
  return fmt::format("{} and {}", FormatEigenvalue(lambda(bi)), FormatEigenvalue(lambda(bj)));
}

Eigen::MatrixXd SolveLyapunov(const Eigen::Ref<const Eigen::MatrixXd>& A,
                              const Eigen::Ref<const Eigen::MatrixXd>& Q, Time time) {
  const int n = static_cast<int>(A.rows());
  if (A.cols() != n || Q.rows() != n || Q.cols() != n)
    throw std::logic_error("Lyapunov: A and Q must be square of the same order");
  if (n == 0) return Eigen::MatrixXd(0, 0);
  if (!A.allFinite() || !Q.allFinite())
    throw NumericalError("Lyapunov equation with NaN or infinite coefficients",
                         "check the model the equation was built from");
  Eigen::MatrixXd a = A;  // overwritten by its Schur form
  Eigen::MatrixXd u(n, n);
  // SB03MD with TRANA = 'T' solves A X + X A' = scale C (continuous) or
  // A X A' - X = scale C (discrete); C = -Q gives the equations in the header.
  Eigen::MatrixXd x = -0.5 * (Q + Q.transpose());
  double scale = 1.0, sep = 0.0, ferr = 0.0;
  std::vector<double> wr(n), wi(n);
  std::vector<int> iwork(static_cast<std::size_t>(n) * n);
  const int ldwork = 3 * n * n + 8 * n + 16;
  std::vector<double> dwork(ldwork);
  int info = 0;
  const char* dico = time == Time::kContinuous ? "C" : "D";
  sb03md_(dico, "X", "N", "T", &n, a.data(), &n, u.data(), &n, x.data(), &n, &scale, &sep, &ferr,
          wr.data(), wi.data(), iwork.data(), dwork.data(), &ldwork, &info, 1, 1, 1, 1);
  if (info > 0 && info <= n) {
    throw NumericalError(
        fmt::format("Lyapunov equation: the Schur form of A could not be computed (SLICOT SB03MD "
                    "info = {})",
                    info),
        "check the model for NaN or huge coefficients");
  }
  if (info == n + 1 || scale == 0.0) {
    Eigen::VectorXcd lambda(n);
    for (int i = 0; i < n; ++i) lambda(i) = {wr[i], wi[i]};
    throw NumericalError(
        fmt::format("Lyapunov equation has no unique solution: the eigenvalues {} of A are (nearly) "
                    "{}",
                    ClosestResonance(lambda, time),
                    time == Time::kContinuous ? "opposite (lambda_i + lambda_j = 0)"
                                              : "reciprocal (lambda_i lambda_j = 1)"),
        time == Time::kContinuous ? "the system must be asymptotically stable (no pole on or "
                                    "mirrored across the imaginary axis)"
                                  : "the system must have no poles on or mirrored across the unit "
                                    "circle");
  }
  if (info != 0) throw std::logic_error(fmt::format("SB03MD: illegal argument, info = {}", info));
  x /= scale;
  return 0.5 * (x + x.transpose());  // symmetric by construction; remove rounding asymmetry
}

}  // namespace

Eigen::MatrixXd SolveContinuousLyapunov(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                        const Eigen::Ref<const Eigen::MatrixXd>& Q) {
  return SolveLyapunov(A, Q, Time::kContinuous);
}

Eigen::MatrixXd SolveDiscreteLyapunov(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                      const Eigen::Ref<const Eigen::MatrixXd>& Q) {
  return SolveLyapunov(A, Q, Time::kDiscrete);
}

}  // namespace qlcc::lti
