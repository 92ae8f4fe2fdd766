#include "compiler/qlc/coloring_filter.h"

#include <cmath>
#include <complex>
#include <numbers>

#include <gtest/gtest.h>

#include "compiler/lti/dense_decompositions.h"
#include "compiler/lti/numerical_error.h"

namespace qlcc::qlc {
namespace {

std::complex<double> EvalPoly(const Eigen::VectorXd& p, std::complex<double> s) {
  std::complex<double> v = 0.0;
  for (int i = 0; i < p.size(); ++i) v = v * s + p[i];
  return v;
}

std::complex<double> EvalSs(const lti::StateSpace& g, std::complex<double> s) {
  const Eigen::MatrixXcd M = s * Eigen::MatrixXcd::Identity(g.order(), g.order()) - g.A.cast<std::complex<double>>();
  const Eigen::VectorXcd x = lti::LuSolve(M, Eigen::VectorXcd(g.B.col(0).cast<std::complex<double>>()));
  return (g.C.cast<std::complex<double>>() * x)(0, 0) + g.D(0, 0);
}

TEST(ColoringFilter, UnitH2NormByFrequencyIntegration) {
  // ||F||_2^2 = (1/pi) int_0^inf |F(jw)|^2 dw, with w = Omega tan(theta) and
  // composite Simpson in theta: an independent check of the normalisation.
  for (double omega : {0.01, 1.0, 2.0, 350.0}) {
    const auto f = ColoringFilter(omega);
    const int n = 20000;
    const double h = (std::numbers::pi / 2) / n;
    double s = 0.0;
    for (int i = 0; i <= n; ++i) {
      const double th = std::min(i * h, std::numbers::pi / 2 - 1e-12);
      const double w = omega * std::tan(th);
      const double dw = omega / (std::cos(th) * std::cos(th));
      const double g = std::norm(EvalPoly(f.num, {0, w}) / EvalPoly(f.den, {0, w})) * dw;
      s += (i == 0 || i == n ? 1.0 : (i % 2 ? 4.0 : 2.0)) * g;
    }
    EXPECT_NEAR(s * h / 3.0 / std::numbers::pi, 1.0, 1e-9) << "Omega " << omega;
  }
}

TEST(ColoringFilter, RealizationMatchesTransferFunction) {
  for (double omega : {0.3, 1.0, 1000.0}) {
    const auto f = ColoringFilter(omega);
    const auto ss = ColoringFilterStateSpace(omega);
    for (std::complex<double> s : {std::complex<double>(0, 0), {0, omega}, {-omega, 3 * omega}, {0.1, -0.2}}) {
      const auto ref = EvalPoly(f.num, s) / EvalPoly(f.den, s);
      EXPECT_NEAR(std::abs(EvalSs(ss, s) - ref), 0.0, 1e-12 * std::abs(ref));
    }
  }
}

TEST(ColoringFilter, RejectsBadBandwidth) {
  EXPECT_THROW(ColoringFilter(0.0), NumericalError);
  EXPECT_THROW(ColoringFilterStateSpace(-1.0), NumericalError);
  EXPECT_THROW(ColoringFilter(INFINITY), NumericalError);
}

}  // namespace
}  // namespace qlcc::qlc
