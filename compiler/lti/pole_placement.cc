#include "compiler/lti/pole_placement.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "compiler/lti/controllability.h"
#include "compiler/lti/eigenvalues.h"
#include "compiler/lti/numerical_error.h"
#include "compiler/lti/slicot.h"

namespace qlcc::lti {
namespace {

std::string JoinEigenvalues(const Eigen::VectorXcd& lambda) {
  std::string text;
  for (Eigen::Index i = 0; i < lambda.size(); ++i) {
    if (i > 0) text += ", ";
    text += FormatEigenvalue(lambda(i));
  }
  return text;
}

// Real parts and imaginary parts with every conjugate pair adjacent, as
// SB01BD requires (positive imaginary part first).
void PairPoles(const Eigen::Ref<const Eigen::VectorXcd>& poles, std::vector<double>& wr,
               std::vector<double>& wi) {
  const Eigen::Index n = poles.size();
  std::vector<bool> used(n, false);
  for (Eigen::Index i = 0; i < n; ++i) {
    if (used[i]) continue;
    const std::complex<double> p = poles(i);
    used[i] = true;
    if (p.imag() == 0.0) {
      wr.push_back(p.real());
      wi.push_back(0.0);
      continue;
    }
    // The conjugate partner: the unused pole nearest to conj(p), which must
    // agree to rounding (poles computed as roots of a real polynomial).
    Eigen::Index partner = -1;
    double best = std::abs(p) * 1e-10 + 1e-300;
    for (Eigen::Index j = 0; j < n; ++j) {
      if (used[j]) continue;
      const double gap = std::abs(poles(j) - std::conj(p));
      if (gap <= best) best = gap, partner = j;
    }
    if (partner < 0) {
      throw NumericalError(
          fmt::format("pole placement: the complex pole {} has no conjugate partner",
                      FormatEigenvalue(p)),
          "give complex closed-loop poles in conjugate pairs");
    }
    used[partner] = true;
    const double re = 0.5 * (p.real() + poles(partner).real());
    const double im = 0.5 * std::abs(p.imag() - poles(partner).imag());
    wr.push_back(re);
    wi.push_back(im);
    wr.push_back(re);
    wi.push_back(-im);
  }
}

}  // namespace

Eigen::MatrixXd PlacePoles(const Eigen::Ref<const Eigen::MatrixXd>& A,
                           const Eigen::Ref<const Eigen::MatrixXd>& B,
                           const Eigen::Ref<const Eigen::VectorXcd>& poles) {
  const int n = static_cast<int>(A.rows());
  const int m = static_cast<int>(B.cols());
  if (A.cols() != n || B.rows() != n)
    throw std::logic_error("PlacePoles: A must be n x n and B n x m");
  if (poles.size() != n)
    throw std::logic_error(
        fmt::format("PlacePoles: {} poles given for a system of order {}", poles.size(), n));
  if (n == 0) return Eigen::MatrixXd(m, 0);
  if (!A.allFinite() || !B.allFinite() || !poles.allFinite())
    throw NumericalError("pole placement with NaN or infinite data",
                         "check the model and the requested poles");

  const Eigen::VectorXcd uncontrollable = UncontrollableEigenvalues(A, B);
  if (uncontrollable.size() > 0) {
    throw NumericalError(
        fmt::format("(A, B) is not controllable: the pole at {} is uncontrollable",
                    JoinEigenvalues(uncontrollable)),
        "an uncontrollable pole cannot be moved by state feedback; change the actuator or the "
        "model, or keep that pole among the requested ones");
  }

  std::vector<double> wr, wi;
  PairPoles(poles, wr, wi);
  Eigen::MatrixXd a = A;  // overwritten by the closed-loop Schur form
  Eigen::MatrixXd b = B;
  Eigen::MatrixXd f = Eigen::MatrixXd::Zero(m, n);
  Eigen::MatrixXd z(n, n);
  // Eigenvalues of A with real part below alpha are kept; every eigenvalue
  // lies within ||A||_F of the origin, so this alpha moves them all.
  const double alpha = -(1.0 + 2.0 * A.norm());
  const double tol = 0.0;  // SB01BD default: n eps max(||A||_1, ||B||_1)
  const int ldf = std::max(1, m);
  const int ldwork = std::max({1, 5 * m, 5 * n, 2 * n + 4 * m}) * 4;
  std::vector<double> dwork(ldwork);
  int nfp = 0, nap = 0, nup = 0, iwarn = 0, info = 0;
  sb01bd_("C", &n, &m, &n, &alpha, a.data(), &n, b.data(), &n, wr.data(), wi.data(), &nfp, &nap,
          &nup, f.data(), &ldf, z.data(), &n, &tol, dwork.data(), &ldwork, &iwarn, &info, 1);
  if (info < 0) throw std::logic_error(fmt::format("SB01BD: illegal argument {}", -info));
  if (nup > 0) {
    // The trailing NUP x NUP block of the Schur form holds them.
    const Eigen::VectorXcd trailing = Eigenvalues(a.bottomRightCorner(nup, nup));
    throw NumericalError(
        fmt::format("(A, B) is not controllable: the pole at {} is uncontrollable",
                    JoinEigenvalues(trailing)),
        "an uncontrollable pole cannot be moved by state feedback; change the actuator or the "
        "model");
  }
  if (info != 0 || nap != n) {
    throw NumericalError(
        fmt::format("pole placement (SLICOT SB01BD) failed: info = {}, {} of {} poles assigned",
                    info, nap, n),
        info == 4 ? "with one input, a real open-loop pole cannot receive a complex pair: "
                    "change the requested poles"
                  : "the model may be nearly uncontrollable; try other poles or rescale the states");
  }
  return -f;  // SB01BD assigns eig(A + B F); the convention here is u = -K x
}

}  // namespace qlcc::lti
