#include "compiler/lti/eigenvalues.h"

#include <algorithm>
#include <vector>

#include <fmt/format.h>

#include "compiler/lti/numerical_error.h"
#include "compiler/lti/slicot.h"

namespace qlcc::lti {

Eigen::VectorXcd Eigenvalues(const Eigen::Ref<const Eigen::MatrixXd>& A) {
  const int n = static_cast<int>(A.rows());
  Eigen::VectorXcd lambda(n);
  if (n == 0) return lambda;
  Eigen::MatrixXd a = A;  // DGEEV overwrites its input
  std::vector<double> wr(n), wi(n);
  const int one = 1;
  double dummy = 0.0;
  int lwork = -1;
  int info = 0;
  double optimal = 0.0;
  dgeev_("N", "N", &n, a.data(), &n, wr.data(), wi.data(), &dummy, &one, &dummy, &one, &optimal,
         &lwork, &info, 1, 1);
  lwork = std::max(4 * n, static_cast<int>(optimal));
  std::vector<double> work(lwork);
  dgeev_("N", "N", &n, a.data(), &n, wr.data(), wi.data(), &dummy, &one, &dummy, &one,
         work.data(), &lwork, &info, 1, 1);
  if (info != 0) {
    throw NumericalError(
        fmt::format("eigenvalue computation (LAPACK DGEEV) failed to converge, info = {}", info),
        "check the model for NaN or infinite coefficients, or rescale its states");
  }
  for (int i = 0; i < n; ++i) lambda(i) = {wr[i], wi[i]};
  return lambda;
}

std::string FormatEigenvalue(std::complex<double> lambda) {
  if (lambda.imag() == 0.0) return fmt::format("{:.6g}", lambda.real());
  return fmt::format("{:.6g}{:+.6g}i", lambda.real(), lambda.imag());
}

}  // namespace qlcc::lti
