#include "compiler/codegen/peak_gain.h"

#include <cmath>

#include <gtest/gtest.h>

#include "tests/unit/codegen/test_controllers.h"

namespace qlcc::codegen {
namespace {

// x+ = a x + w: the impulse response is a^k, so G = sum |a|^k = 1 / (1 - |a|).
TEST(PeakGain, ScalarClosedForm) {
  for (double a : {0.5, -0.5, 0.9, 0.999, -0.98, 0.0}) {
    const PeakGainResult g = ComputePeakToPeakGains(Eigen::MatrixXd::Constant(1, 1, a),
                                                    Eigen::MatrixXd::Constant(1, 1, 2.0));
    ASSERT_TRUE(g.row_converged(0));
    EXPECT_NEAR(g.gains(0, 0), 2.0 / (1.0 - std::abs(a)), 1e-9 * g.gains(0, 0)) << a;
    EXPECT_NEAR(g.spectral_radius, std::abs(a), 1e-15);
  }
}

// Lightly damped rotation: compare with a brute-force sum of 200000 samples
// in long double (the tail after that is below 1e-40).
TEST(PeakGain, OscillatoryMatchesBruteForce) {
  const double rho = 0.995, theta = 0.3;
  Eigen::MatrixXd A(2, 2);
  A << rho * std::cos(theta), -rho * std::sin(theta), rho * std::sin(theta), rho * std::cos(theta);
  Eigen::MatrixXd B(2, 2);
  B << 1.0, 0.5, -0.25, 2.0;
  const PeakGainResult g = ComputePeakToPeakGains(A, B);
  long double sum[2][2] = {{0, 0}, {0, 0}};
  Eigen::MatrixXd M = B;
  for (int k = 0; k < 200000; ++k) {
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j) sum[i][j] += std::abs(static_cast<long double>(M(i, j)));
    M = A * M;
  }
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) EXPECT_NEAR(g.gains(i, j), static_cast<double>(sum[i][j]), 1e-9 * g.gains(i, j));
}

// The observer-servo's integrator has eigenvalue 1: its row diverges, the
// observer row (which the integrator does not reach) converges to the closed
// form of its scalar block: |By0| / (1 - (a - L)) for y, |Bv0| / (...) for v.
TEST(PeakGain, MarginalIntegratorRowIsReported) {
  const auto c = testing::ObserverServoMarginal();
  Eigen::MatrixXd B(2, 3);
  B << c.Br, c.By, c.Bv;
  const PeakGainResult g = ComputePeakToPeakGains(c.Ac, B);
  EXPECT_TRUE(g.row_converged(0));
  EXPECT_FALSE(g.row_converged(1));
  EXPECT_TRUE(std::isinf(g.gains(1, 0)));
  const double pole = c.Ac(0, 0);
  EXPECT_NEAR(g.gains(0, 1), c.By(0) / (1.0 - pole), 1e-12);
  EXPECT_NEAR(g.gains(0, 2), c.Bv(0) / (1.0 - pole), 1e-12);
  EXPECT_NEAR(g.spectral_radius, 1.0, 1e-15);
}

TEST(PeakGain, FreeResponsePeak) {
  // x+ = -0.5 x from x0 = 3: peak |x| is the start, 3.
  const Eigen::VectorXd peak = PeakFreeResponse(Eigen::MatrixXd::Constant(1, 1, -0.5),
                                                Eigen::VectorXd::Constant(1, 3.0));
  EXPECT_DOUBLE_EQ(peak(0), 3.0);
  // A rotation-contraction from (1, 0): peak of |x_2| = max_k rho^k |sin(k theta)|, by enumeration.
  const double rho = 0.9, theta = 0.5;
  Eigen::MatrixXd A(2, 2);
  A << rho * std::cos(theta), -rho * std::sin(theta), rho * std::sin(theta), rho * std::cos(theta);
  const Eigen::VectorXd p2 = PeakFreeResponse(A, Eigen::Vector2d(1.0, 0.0));
  double expect = 0.0;
  for (int k = 0; k < 400; ++k) expect = std::max(expect, std::pow(rho, k) * std::abs(std::sin(k * theta)));
  EXPECT_NEAR(p2(1), expect, 1e-12);
}

}  // namespace
}  // namespace qlcc::codegen
