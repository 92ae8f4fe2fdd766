// S-root locus of K / (s (s + 1)), Omega = 1, alpha = sigma_r = 1, against an
// independent computation done here: S(g) = ||F G_C/(1 + g G_C G_P)||_2 by
// numerical integration of the frequency response (the product code uses
// Lyapunov equations), and bisection.
#include "compiler/qlc/root_locus.h"

#include <chrono>
#include <cmath>
#include <complex>
#include <numbers>

#include <gtest/gtest.h>

#include "compiler/lti/numerical_error.h"

namespace qlcc::qlc {
namespace {

using Complex = std::complex<double>;

// sigma_r ||F_1(s) s(s+1) / (s(s+1) + g)||_2, with w = tan(theta), Simpson.
double SByQuadrature(double g) {
  const int n = 40000;
  const double h = (std::numbers::pi / 2) / n;
  double sum = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double th = std::min(i * h, std::numbers::pi / 2 - 1e-9);
    const double w = std::tan(th), dw = 1.0 / (std::cos(th) * std::cos(th));
    const Complex s(0.0, w);
    const Complex F = std::sqrt(3.0) / (s * s * s + 2.0 * s * s + 2.0 * s + 1.0);
    const Complex T = F * s * (s + 1.0) / (s * (s + 1.0) + g);
    sum += (i == 0 || i == n ? 1.0 : (i % 2 ? 4.0 : 2.0)) * std::norm(T) * dw;
  }
  return std::sqrt(sum * h / 3.0 / std::numbers::pi);
}

double Bisect(const std::function<double(double)>& f, double a, double b) {
  double fa = f(a);
  for (int i = 0; i < 60; ++i) {
    const double m = 0.5 * (a + b), fm = f(m);
    if ((fm > 0) == (fa > 0)) a = m, fa = fm;
    else b = m;
  }
  return 0.5 * (a + b);
}

lti::TransferFunction Plant() {
  lti::TransferFunction g;
  g.num = Eigen::VectorXd::Constant(1, 1.0);
  g.den = Eigen::Vector3d(1.0, 1.0, 0.0);
  return g;
}
lti::TransferFunction UnitController() {
  lti::TransferFunction g;
  g.num = Eigen::VectorXd::Constant(1, 1.0);
  g.den = Eigen::VectorXd::Constant(1, 1.0);
  return g;
}

Saturation Sat1() {
  Saturation s;
  s.min = -1.0;
  s.max = 1.0;
  return s;
}
RandomSignal Ref() {
  RandomSignal r;
  r.sigma = 1.0;
  r.bandwidth = 1.0;
  return r;
}

TEST(RootLocus, TerminationGainAndNOfKMatchQuadrature) {
  RootLocusOptions o;
  o.gain_min = 0.01;
  o.gain_max = 1000.0;
  o.gains = 200;
  const auto t0 = std::chrono::steady_clock::now();
  const RootLocus locus = ComputeRootLocus(Plant(), UnitController(), Sat1(), Ref(), o);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::printf("200-gain S-root locus: %.1f ms\n", ms);
  // K_e* = sqrt(2/pi) / S(K_e*), by bisection on quadrature values.
  const double ke_star =
      Bisect([](double g) { return g * SByQuadrature(g) - std::sqrt(2.0 / std::numbers::pi); }, 1e-3, 1e3);
  ASSERT_EQ(locus.termination_gains.size(), 1u);
  EXPECT_NEAR(locus.termination_gain, ke_star, 1e-6 * ke_star);
  ASSERT_EQ(locus.points.size(), 200u);
  for (std::size_t i = 0; i < locus.points.size(); i += 37) {
    const RootLocusPoint& p = locus.points[i];
    const double K = p.K;
    const double N = Bisect(
        [&](double n) { return n - std::erf(1.0 / (std::numbers::sqrt2 * K * SByQuadrature(K * n))); }, 1e-9, 1.0);
    ASSERT_EQ(p.N.size(), 1u) << "K " << K;
    EXPECT_NEAR(p.N[0], N, 1e-6 * N) << "K " << K;
    // S-poles are the roots of s^2 + s + K N.
    const double ke = K * p.N[0];
    for (Eigen::Index j = 0; j < p.poles[0].size(); ++j) {
      const Complex s = p.poles[0](j);
      EXPECT_NEAR(std::abs(s * s + s + ke), 0.0, 1e-9 * (1.0 + ke));
    }
    EXPECT_EQ(p.mu_e[0], 0.0);  // symmetric, zero mean
  }
  // K N(K) increases towards K_e*.
  EXPECT_LT(locus.points.back().effective_gain[0], ke_star);
  EXPECT_GT(locus.points.back().effective_gain[0], 0.99 * ke_star);
  // The plant has an integrator: I0 = 0, no truncation point.
  EXPECT_FALSE(locus.truncation.has_value());
}

TEST(RootLocus, GainCalibrationInvertsTheLocus) {
  const QuasilinearLoop loop = BuildQuasilinearLoop(Plant(), UnitController(), Ref(), std::nullopt);
  const GainCalibration c = CalibrateGain(loop, Sat1(), 0.3);
  // The calibrated K solves the gain equation with N = K_e / K.
  const QuasilinearGainResult r = SolveQuasilinearGain(loop, Sat1(), c.K);
  ASSERT_EQ(r.solutions.size(), 1u);
  EXPECT_NEAR(r.solutions[0].N, c.N, 1e-9);
  EXPECT_NEAR(c.K * c.N, 0.3, 1e-12);
  // A pole of s^2 + s + 0.3: (-1 + sqrt(1 - 1.2) j)/2 -> K_e = 0.3.
  const GainCalibration p = CalibrateGainForPole(loop, Sat1(), Complex(-0.5, std::sqrt(0.2) / 2));
  EXPECT_NEAR(p.effective_gain, 0.3, 1e-12);
  // Beyond the termination gain there is no K.
  EXPECT_THROW(CalibrateGain(loop, Sat1(), 10.0), NumericalError);
  EXPECT_THROW(CalibrateGainForPole(loop, Sat1(), Complex(1.0, 1.0)), NumericalError);
}

TEST(RootLocus, TruncationPointFromClosedForm) {
  // G_P = 1/(s+1) (P0 = 1), G_C = (s+2)/(s+3) (C0 = 2/3): I0(K) = 1/|1.5/K + 1|
  // < 1 < 2.5, never 0.4 for sigma_r = 1; with sigma_r = 4: 1.5/K + 1 = 10 ->
  // K0 = 1/6.
  lti::TransferFunction P, C;
  P.num = Eigen::VectorXd::Constant(1, 1.0);
  P.den = Eigen::Vector2d(1.0, 1.0);
  C.num = Eigen::Vector2d(1.0, 2.0);
  C.den = Eigen::Vector2d(1.0, 3.0);
  RandomSignal r = Ref();
  r.sigma = 4.0;
  RootLocusOptions o;
  o.gains = 10;
  o.gain_min = 0.01;
  o.gain_max = 10.0;
  const RootLocus locus = ComputeRootLocus(P, C, Sat1(), r, o);
  ASSERT_TRUE(locus.truncation.has_value());
  EXPECT_NEAR(locus.truncation->K0, 1.0 / 6.0, 1e-12);
  EXPECT_NEAR(locus.truncation->I0, 0.4, 1e-12);
}

}  // namespace
}  // namespace qlcc::qlc
