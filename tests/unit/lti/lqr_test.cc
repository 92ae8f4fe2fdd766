#include "compiler/lti/lqr.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "compiler/lti/dense_decompositions.h"
#include "compiler/lti/numerical_error.h"
#include "compiler/lti/state_space.h"
#include "tests/unit/lti/maglev_fixture.h"

namespace qlcc::lti {
namespace {

TEST(LqrTest, ScalarClosedForm) {
  // x' = a x + b u, cost q x^2 + r u^2: 2 a p - p^2 b^2 / r + q = 0, stabilizing
  // root p = r (a + sqrt(a^2 + b^2 q / r)) / b^2, K = b p / r.
  const double a = 1.0, b = 2.0, q = 3.0, r = 0.5;
  const LqrResult lqr = SolveLqr(Eigen::MatrixXd{{a}}, Eigen::MatrixXd{{b}}, Eigen::MatrixXd{{q}},
                                 Eigen::MatrixXd{{r}});
  const double p = r * (a + std::sqrt(a * a + b * b * q / r)) / (b * b);
  EXPECT_NEAR(lqr.P(0, 0), p, 1e-14 * p);
  EXPECT_NEAR(lqr.K(0, 0), b * p / r, 1e-14 * b * p / r);
  EXPECT_LT(lqr.riccati_residual, 1e-14);
}

TEST(LqrTest, DoubleIntegratorClosedForm) {
  // A = [0 1; 0 0], B = [0; 1], Q = I, R = 1: P = [sqrt3 1; 1 sqrt3], K = [1 sqrt3]
  // (solve the three scalar Riccati equations by hand).
  const LqrResult lqr = SolveLqr(Eigen::MatrixXd{{0.0, 1.0}, {0.0, 0.0}},
                                 Eigen::MatrixXd{{0.0}, {1.0}}, Eigen::MatrixXd::Identity(2, 2),
                                 Eigen::MatrixXd::Identity(1, 1));
  const double s3 = std::sqrt(3.0);
  EXPECT_NEAR(lqr.P(0, 0), s3, 1e-13);
  EXPECT_NEAR(lqr.P(0, 1), 1.0, 1e-13);
  EXPECT_NEAR(lqr.P(1, 1), s3, 1e-13);
  EXPECT_NEAR(lqr.K(0, 0), 1.0, 1e-13);
  EXPECT_NEAR(lqr.K(0, 1), s3, 1e-13);
}

TEST(LqrTest, MaglevResidualAndStability) {
  const StateSpace maglev = testing::MaglevPhysical();
  Eigen::MatrixXd A_aug, B_aug;
  testing::AugmentWithIntegrator(maglev, A_aug, B_aug);
  for (const auto& [A, B] : {std::pair{maglev.A, maglev.B}, std::pair{A_aug, B_aug}}) {
    const Eigen::Index n = A.rows();
    Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(n, n);
    Q(0, 0) = 1e6;  // weight the gap (metres) heavily
    const Eigen::MatrixXd R = Eigen::MatrixXd::Constant(1, 1, 1e-2);
    const LqrResult lqr = SolveLqr(A, B, Q, R);
    // Property: small Riccati residual, reported and recomputed here.
    const Eigen::MatrixXd residual = A.transpose() * lqr.P + lqr.P * A -
                                     lqr.P * B * LuInverse(R) * B.transpose() * lqr.P + Q;
    EXPECT_LT(residual.norm() / Q.norm(), 1e-9);
    EXPECT_NEAR(lqr.riccati_residual, residual.norm() / Q.norm(), 1e-9);
    EXPECT_LT(lqr.riccati_residual, 1e-9);
    // Property: closed loop stable, P symmetric positive definite.
    EXPECT_TRUE(IsHurwitz(A - B * lqr.K));
    EXPECT_GT(SymmetricEigenvalues(lqr.P).minCoeff(), 0.0);
    EXPECT_LT((lqr.P - lqr.P.transpose()).norm(), 1e-14 * lqr.P.norm());
  }
}

TEST(LqrTest, UncontrollableUnstableModeIsNamed) {
  const double unstable = testing::MaglevUnstablePole();
  const Eigen::MatrixXd A{{-212.615, 0.0}, {0.0, unstable}};
  const Eigen::MatrixXd B{{1.0}, {0.0}};
  try {
    SolveLqr(A, B, Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Identity(1, 1));
    FAIL() << "expected NumericalError";
  } catch (const NumericalError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("not stabilizable"), std::string::npos) << message;
    EXPECT_NE(message.find("31.305"), std::string::npos) << message;
  }
  // An uncontrollable but stable mode is fine (stabilizable).
  const Eigen::MatrixXd stable{{2.0, 0.0}, {0.0, -3.0}};
  const LqrResult lqr =
      SolveLqr(stable, B, Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Identity(1, 1));
  EXPECT_TRUE(IsHurwitz(stable - B * lqr.K));
}

TEST(LqrTest, BadWeightsThrow) {
  const Eigen::MatrixXd A{{1.0}}, B{{1.0}};
  EXPECT_THROW(SolveLqr(A, B, Eigen::MatrixXd{{1.0}}, Eigen::MatrixXd{{0.0}}), NumericalError);
  EXPECT_THROW(SolveLqr(A, B, Eigen::MatrixXd{{-1.0}}, Eigen::MatrixXd{{1.0}}), NumericalError);
}

}  // namespace
}  // namespace qlcc::lti
