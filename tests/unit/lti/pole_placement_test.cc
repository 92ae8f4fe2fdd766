#include "compiler/lti/pole_placement.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "compiler/lti/dense_decompositions.h"
#include "compiler/lti/discretize.h"
#include "compiler/lti/numerical_error.h"
#include "compiler/lti/state_space.h"
#include "tests/unit/lti/maglev_fixture.h"

namespace qlcc::lti {
namespace {

using testing::AugmentWithIntegrator;
using testing::SpectrumMismatch;

Eigen::VectorXcd Eig(const Eigen::MatrixXd& A) {
  return SchurEigenvalues(A);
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

TEST(PolePlacementTest, DiscreteTimeTargetsAndObserverByDuality) {
  // Sampled maglev (ZOH, T = 1 ms) with a discrete integrator; z-plane
  // targets z_i = exp(s_i T). The placement is algebraic, so the same call
  // must hit them (property: eigenvalues of the closed loop).
  const double T = 1e-3;
  const DiscreteStateSpace d = DiscretizeZoh(testing::MaglevPhysical(), T);
  Eigen::MatrixXd A_aug = Eigen::MatrixXd::Zero(4, 4);
  A_aug.topLeftCorner(3, 3) = d.A;
  A_aug.block(3, 0, 1, 3) = -T * d.C;
  A_aug(3, 3) = 1.0;
  Eigen::MatrixXd B_aug = Eigen::MatrixXd::Zero(4, 1);
  B_aug.topRows(3) = d.B;
  Eigen::VectorXcd s_poles(4);
  s_poles << std::complex<double>(-40.0, 30.0), std::complex<double>(-40.0, -30.0), -60.0, -250.0;
  const Eigen::VectorXcd z_poles = (s_poles * T).array().exp();
  const Eigen::MatrixXd K = PlacePoles(A_aug, B_aug, z_poles);
  EXPECT_LT(SpectrumMismatch(Eig(A_aug - B_aug * K), z_poles), 1e-8);
  // Observer: eig(Ad - L C) = exp(-300 T) three times (repeated, ADRC style).
  const Eigen::VectorXcd observer = Eigen::VectorXcd::Constant(3, std::exp(-300.0 * T));
  const Eigen::MatrixXd L = PlacePoles(d.A.transpose(), d.C.transpose(), observer).transpose();
  // A triple eigenvalue is computed to about eps^(1/3) relative; check the
  // characteristic polynomial instead: det(zI - (Ad - L C)) = (z - z_o)^3.
  const Eigen::MatrixXd closed = d.A - L * d.C;
  const double zo = observer(0).real();
  const Eigen::Matrix3d shifted = closed - zo * Eigen::Matrix3d::Identity();
  EXPECT_LT((shifted * shifted * shifted).norm(), 1e-9);  // Cayley-Hamilton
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
