#include "compiler/lti/pole_placement.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "compiler/lti/numerical_error.h"
#include "compiler/lti/state_space.h"
#include "tests/unit/lti/maglev_fixture.h"

namespace qlcc::lti {
namespace {

using testing::AugmentWithIntegrator;
using testing::SpectrumMismatch;

Eigen::VectorXcd Eig(const Eigen::MatrixXd& A) {
  return Eigen::EigenSolver<Eigen::MatrixXd>(A).eigenvalues();
}

TEST(PolePlacementTest, MaglevServoWithIntegratorPhysicalStates) {
  // qlc-theory.md section 6: [x; eta]' = [A 0; -C 0] [x; eta] + [B; 0] u.
  Eigen::MatrixXd A_aug, B_aug;
  AugmentWithIntegrator(testing::MaglevPhysical(), A_aug, B_aug);
  Eigen::VectorXcd poles(4);
  poles << std::complex<double>(-40.0, 30.0), std::complex<double>(-40.0, -30.0), -60.0, -250.0;
  const Eigen::MatrixXd K = PlacePoles(A_aug, B_aug, poles);
  ASSERT_EQ(K.rows(), 1);
  ASSERT_EQ(K.cols(), 4);
  // Property: the eigenvalues of A - B K are the requested ones.
  EXPECT_LT(SpectrumMismatch(Eig(A_aug - B_aug * K), poles), 1e-8);
}

TEST(PolePlacementTest, MaglevServoWithIntegratorCanonicalStates) {
  // Same plant through ToStateSpace (balanced observable form), fast and
  // slow poles spread over two decades.
  Eigen::MatrixXd A_aug, B_aug;
  AugmentWithIntegrator(ToStateSpace(testing::MaglevTf()), A_aug, B_aug);
  Eigen::VectorXcd poles(4);
  poles << -5.0, std::complex<double>(-100.0, 100.0), std::complex<double>(-100.0, -100.0), -500.0;
  const Eigen::MatrixXd K = PlacePoles(A_aug, B_aug, poles);
  EXPECT_LT(SpectrumMismatch(Eig(A_aug - B_aug * K), poles), 1e-8);
}

TEST(PolePlacementTest, RepeatedPolesOfAdrcKind) {
  // Chain of three integrators, all poles at -wc (bandwidth parameterization,
  // qlc-theory.md section 7): the gains are the binomial coefficients of
  // (s + wc)^3 = s^3 + 3 wc s^2 + 3 wc^2 s + wc^3, K = [wc^3, 3 wc^2, 3 wc].
  const double wc = 20.0;
  const Eigen::MatrixXd A{{0.0, 1.0, 0.0}, {0.0, 0.0, 1.0}, {0.0, 0.0, 0.0}};
  const Eigen::MatrixXd B{{0.0}, {0.0}, {1.0}};
  const Eigen::VectorXcd poles = Eigen::VectorXcd::Constant(3, -wc);
  const Eigen::MatrixXd K = PlacePoles(A, B, poles);
  EXPECT_NEAR(K(0, 0), wc * wc * wc, 1e-9 * wc * wc * wc);
  EXPECT_NEAR(K(0, 1), 3.0 * wc * wc, 1e-9 * 3.0 * wc * wc);
  EXPECT_NEAR(K(0, 2), 3.0 * wc, 1e-9 * 3.0 * wc);
}

TEST(PolePlacementTest, MultiInput) {
  const Eigen::MatrixXd A{{0.0, 1.0, 0.0, 0.0}, {2.0, 0.0, 1.0, 0.0}, {0.0, 0.0, 0.0, 1.0},
                          {0.0, 1.0, -3.0, 0.0}};
  const Eigen::MatrixXd B{{0.0, 0.0}, {1.0, 0.0}, {0.0, 0.0}, {0.0, 1.0}};
  Eigen::VectorXcd poles(4);
  poles << -1.0, -2.0, std::complex<double>(-3.0, 1.0), std::complex<double>(-3.0, -1.0);
  const Eigen::MatrixXd K = PlacePoles(A, B, poles);
  ASSERT_EQ(K.rows(), 2);
  EXPECT_LT(SpectrumMismatch(Eig(A - B * K), poles), 1e-10);
}

TEST(PolePlacementTest, UncontrollableUnstableModeIsNamed) {
  // The mode at 31.305 (the maglev's unstable pole) is not reached by B.
  const double unstable = testing::MaglevUnstablePole();
  const Eigen::MatrixXd A{{-212.615, 0.0}, {0.0, unstable}};
  const Eigen::MatrixXd B{{1.0}, {0.0}};
  Eigen::VectorXcd poles(2);
  poles << -1.0, -2.0;
  try {
    PlacePoles(A, B, poles);
    FAIL() << "expected NumericalError";
  } catch (const NumericalError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("uncontrollable"), std::string::npos) << message;
    EXPECT_NE(message.find("31.305"), std::string::npos) << message;
    EXPECT_FALSE(e.hint().empty());
  }
}

TEST(PolePlacementTest, UnpairedComplexPoleThrows) {
  Eigen::MatrixXd A_aug, B_aug;
  AugmentWithIntegrator(testing::MaglevPhysical(), A_aug, B_aug);
  Eigen::VectorXcd poles(4);
  poles << std::complex<double>(-40.0, 30.0), -1.0, -60.0, -250.0;
  EXPECT_THROW(PlacePoles(A_aug, B_aug, poles), NumericalError);
}

}  // namespace
}  // namespace qlcc::lti
