// The maglev (qlc-theory.md section 8) with the seed's loop-shaping
// controller: stability against N, several solutions of the gain equation
// (the jumping phenomenon), timing. Independent checks: closed-loop roots by
// the eigenvalues of a companion matrix built here; sigma_u by lti::H2Norm
// of the closed-loop transfer function (a different realization and solver).
#include <chrono>
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "compiler/lti/dense_decompositions.h"
#include "compiler/lti/h2_norm.h"
#include "compiler/lti/numerical_error.h"
#include "compiler/qlc/coloring_filter.h"
#include "compiler/qlc/quasilinear_gain.h"

namespace qlcc::qlc {
namespace {

lti::TransferFunction MaglevPlant() {
  lti::TransferFunction g;
  g.num = Eigen::VectorXd::Constant(1, -3473.12);
  g.den = Eigen::Vector4d(1.0, 212.615, -980.0, -208362.7);
  return g;
}
// G_C = -1.086e5 (s + 1.705)(s + 5.15) / (s (s + 7821)), expanded here.
lti::TransferFunction SeedController() {
  lti::TransferFunction g;
  g.num = -1.086e5 * Eigen::Vector3d(1.0, 1.705 + 5.15, 1.705 * 5.15);
  g.den = Eigen::Vector3d(1.0, 7821.0, 0.0);
  return g;
}

// Characteristic polynomial den_C den_P + N num_C num_P, by hand.
Eigen::VectorXd Characteristic(double N) {
  const Eigen::VectorXd dc = SeedController().den, dp = MaglevPlant().den;
  Eigen::VectorXd den = Eigen::VectorXd::Zero(6);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 4; ++j) den(i + j) += dc(i) * dp(j);
  const Eigen::VectorXd nc = SeedController().num;
  for (int i = 0; i < 3; ++i) den(3 + i) += N * nc(i) * -3473.12;
  return den;
}
double MaxRealRoot(double N) {
  const Eigen::VectorXd p = Characteristic(N);
  const int n = 5;
  Eigen::MatrixXd comp = Eigen::MatrixXd::Zero(n, n);
  for (int j = 0; j < n; ++j) comp(0, j) = -p(j + 1) / p(0);
  for (int i = 1; i < n; ++i) comp(i, i - 1) = 1.0;
  return lti::SchurEigenvalues(comp).real().maxCoeff();
}

Saturation Limits(double a) {
  Saturation s;
  s.min = -a;
  s.max = a;
  return s;
}
RandomSignal Ref(double sigma, double omega) {
  RandomSignal r;
  r.sigma = sigma;
  r.bandwidth = omega;
  return r;
}

TEST(MaglevQuasilinear, StableAtOneUnstableBelowCriticalN) {
  const auto r = SolveQuasilinearGain(MaglevPlant(), SeedController(), Limits(18.0), Ref(0.06, 5.0), std::nullopt);
  ASSERT_EQ(r.stability.critical_gains.size(), 1u);
  const double nc = r.stability.critical_gains[0];
  std::printf("maglev critical N = %.12g\n", nc);
  ASSERT_EQ(r.stability.stable_intervals.size(), 1u);
  EXPECT_EQ(r.stability.stable_intervals[0].lower, nc);
  EXPECT_EQ(r.stability.stable_intervals[0].upper, 1.0);
  EXPECT_LT(MaxRealRoot(1.0), 0.0);
  EXPECT_LT(MaxRealRoot(nc * (1 + 1e-6)), 0.0);
  EXPECT_GT(MaxRealRoot(nc * (1 - 1e-6)), 0.0);
  EXPECT_GT(MaxRealRoot(0.5 * nc), 0.0);
  // On the axis at N = nc (a crossing, to rounding).
  EXPECT_NEAR(MaxRealRoot(nc), 0.0, 1e-6);
}

// Found with a scratch scan of sigma_r in [1e-3, 0.15] at Omega = 5 rad/s,
// |u| <= 18: two solutions for sigma_r up to about 0.07, none above (a fold:
// the jump). sigma_r = 0.06 gives N ~ 0.767 and N ~ 0.982.
TEST(MaglevQuasilinear, TwoSolutionsBothReportedAndVerified) {
  const RandomSignal ref = Ref(0.06, 5.0);
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = SolveQuasilinearGain(MaglevPlant(), SeedController(), Limits(18.0), ref, std::nullopt);
  const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  std::printf("maglev quasilinear solve (order 8): %.0f us\n", us);
  ASSERT_EQ(r.solutions.size(), 2u) << r.note;
  const lti::TransferFunction F = ColoringFilter(ref.bandwidth);
  for (const QuasilinearSolution& s : r.solutions) {
    EXPECT_LE(s.residual, 1e-10);
    EXPECT_GT(s.N, r.stability.critical_gains[0]);
    EXPECT_LT(MaxRealRoot(s.N), 0.0);
    // sigma_u = sigma_r ||F G_C / (1 + N G_C G_P)||_2 by the LTI library.
    const lti::TransferFunction T =
        lti::Series(F, lti::Feedback(SeedController(), lti::Scale(MaglevPlant(), s.N)));
    const double sigma_u = ref.sigma * lti::H2Norm(T);
    EXPECT_NEAR(s.sigma_u, sigma_u, 1e-7 * sigma_u);
    EXPECT_NEAR(s.N, std::erf(18.0 / (std::numbers::sqrt2 * sigma_u)), 1e-7);
  }
  EXPECT_GT(r.solutions[1].N - r.solutions[0].N, 0.1);
}

TEST(MaglevQuasilinear, SmallReferenceKeepsSaturationInactive) {
  const auto r = SolveQuasilinearGain(MaglevPlant(), SeedController(), Limits(18.0), Ref(1e-3, 5.0), std::nullopt);
  ASSERT_FALSE(r.solutions.empty());
  EXPECT_NEAR(r.solutions.back().N, 1.0, 1e-12);
}

TEST(QuasilinearGainErrors, BadInputsThrowWithMessage) {
  lti::TransferFunction P = MaglevPlant();
  lti::TransferFunction C;  // a plain gain cannot stabilize the maglev for any N
  C.num = Eigen::VectorXd::Constant(1, 1.0);
  C.den = Eigen::VectorXd::Constant(1, 1.0);
  try {
    SolveQuasilinearGain(P, C, Limits(18.0), Ref(0.01, 5.0), std::nullopt);
    FAIL() << "no throw";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("unstable for every N"), std::string::npos) << e.what();
  }
  try {
    SolveQuasilinearGain(P, SeedController(), Limits(18.0), Ref(0.0, 5.0), std::nullopt);
    FAIL() << "no throw";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("standard deviation must be positive"), std::string::npos) << e.what();
  }
  try {
    SolveQuasilinearGain(P, SeedController(), Limits(18.0), Ref(0.01, -2.0), std::nullopt);
    FAIL() << "no throw";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("bandwidth must be positive"), std::string::npos) << e.what();
  }
  Saturation bad;
  bad.min = 1.0;
  bad.max = 2.0;
  EXPECT_THROW(SolveQuasilinearGain(P, SeedController(), bad, Ref(0.01, 5.0), std::nullopt), NumericalError);
  EXPECT_THROW(SolveQuasilinearGain(P, SeedController(), Limits(18.0), std::nullopt, std::nullopt), NumericalError);
}

}  // namespace
}  // namespace qlcc::qlc
