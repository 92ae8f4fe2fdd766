#include "compiler/lti/balance_realization.h"

#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "compiler/lti/controllability.h"
#include "compiler/lti/eigenvalues.h"
#include "compiler/lti/numerical_error.h"
#include "tests/unit/lti/maglev_fixture.h"

namespace qlcc::lti {
namespace {

// Unbalanced observable companion form of the maglev: first column holds
// -a_i = -212.615, 980, 208362.7 (qlc-theory.md section 8).
StateSpace MaglevCompanionForm() {
  StateSpace companion;
  companion.A = Eigen::MatrixXd{{-212.615, 1.0, 0.0}, {980.0, 0.0, 1.0}, {208362.7, 0.0, 0.0}};
  companion.B = Eigen::MatrixXd{{0.0}, {0.0}, {-3473.12}};
  companion.C = Eigen::MatrixXd{{1.0, 0.0, 0.0}};
  companion.D = Eigen::MatrixXd::Zero(1, 1);
  return companion;
}

// BalancingScale's d: powers of two, each within a factor sqrt(2) of the
// factor TB01ID applied (read back from its balanced system), and as good at
// balancing the maglev's companion form.
TEST(BalanceRealizationTest, ScaleIsPowersOfTwoNearTheBalancing) {
  const StateSpace companion = MaglevCompanionForm();
  const StateSpace balanced = BalanceRealization(companion);
  const Eigen::VectorXd d = BalancingScale(companion);
  for (int i = 0; i < 3; ++i) {
    int exponent = 0;
    EXPECT_EQ(std::frexp(d(i), &exponent), 0.5) << "a power of two";
  }
  // TB01ID's factors: C D = C_b gives the first (C = [1 0 0]), and
  // A_b(i, 0) = A(i, 0) d_0 / d_i the others (A(1, 0) = 980, A(2, 0) = 208362.7).
  std::vector<double> tb(3);
  tb[0] = balanced.C(0, 0);
  tb[1] = tb[0] * companion.A(1, 0) / balanced.A(1, 0);
  tb[2] = tb[0] * companion.A(2, 0) / balanced.A(2, 0);
  for (int i = 0; i < 3; ++i) EXPECT_LE(std::abs(std::log2(d(i) / tb[static_cast<std::size_t>(i)])), 0.5 + 1e-12);
  const Eigen::MatrixXd A2 = d.cwiseInverse().asDiagonal() * companion.A * d.asDiagonal();
  EXPECT_LT(A2.cwiseAbs().maxCoeff(), 10.0 * 212.615);
}

TEST(BalanceRealizationTest, CompanionFormOfMaglevIsBalancedWithoutChangingG) {
  const StateSpace companion = MaglevCompanionForm();
  const StateSpace balanced = BalanceRealization(companion);
  // Property: a similarity leaves G(s) unchanged. TB01ID scales by powers of
  // ten (one rounding per entry), and evaluating the unbalanced resolvent at
  // high frequency loses about 1e-12 relative, hence the tolerance.
  for (double w : {0.1, 10.0, 1000.0}) {
    const std::complex<double> s(0.0, w);
    const std::complex<double> g = Evaluate(companion, s);
    EXPECT_LT(std::abs(Evaluate(balanced, s) - g), 1e-11 * std::abs(g));
  }
  // Property: the largest entry drops from 2e5 to the order of the spectral radius.
  EXPECT_GT(companion.A.cwiseAbs().maxCoeff(), 2e5);
  EXPECT_LT(balanced.A.cwiseAbs().maxCoeff(), 10.0 * 212.615);
  // The scaling is diagonal: zero pattern preserved.
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_EQ(balanced.A(i, j) == 0.0, companion.A(i, j) == 0.0);
}

TEST(EigenvaluesTest, MaglevAndFormatting) {
  const Eigen::VectorXcd lambda = Eigenvalues(testing::MaglevPhysical().A);
  // Closed form: 0 = det(sI - A) = (s^2 - 980)(s + 212.615).
  EXPECT_LT(testing::SpectrumMismatch(
                lambda, Eigen::Vector3cd(-212.615, std::sqrt(980.0), -std::sqrt(980.0))),
            1e-13);
  EXPECT_EQ(FormatEigenvalue(std::sqrt(980.0)), "31.305");
  EXPECT_EQ(FormatEigenvalue({-1.5, 2.0}), "-1.5+2i");
  EXPECT_EQ(FormatEigenvalue({-1.5, -2.0}), "-1.5-2i");
}

TEST(ControllabilityTest, PbhFindsTheUncontrollableModes) {
  // Block diagonal: the pair -1 +- 2i and the mode 3 are cut off from B.
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(4, 4);
  A(0, 0) = -5.0;
  A.block(1, 1, 2, 2) << -1.0, 2.0, -2.0, -1.0;
  A(3, 3) = 3.0;
  const Eigen::MatrixXd B = (Eigen::MatrixXd(4, 1) << 1.0, 0.0, 0.0, 0.0).finished();
  const Eigen::VectorXcd bad = UncontrollableEigenvalues(A, B);
  ASSERT_EQ(bad.size(), 2);  // one entry for the pair, one for 3
  EXPECT_LT(testing::SpectrumMismatch(bad, Eigen::Vector2cd(std::complex<double>(-1.0, 2.0), 3.0)), 1e-14);
  // The maglev and its servo augmentation are controllable; a tiny but
  // non-zero input matrix is still controllable (the test is scale-free).
  Eigen::MatrixXd A_aug, B_aug;
  testing::AugmentWithIntegrator(testing::MaglevPhysical(), A_aug, B_aug);
  EXPECT_EQ(UncontrollableEigenvalues(A_aug, B_aug).size(), 0);
  EXPECT_EQ(UncontrollableEigenvalues(A_aug, 1e-9 * B_aug).size(), 0);
  // With B = 0 every mode (-212.615, +-31.305, 0: all real) is reported.
  EXPECT_EQ(UncontrollableEigenvalues(A_aug, 0.0 * B_aug).size(), 4);
}

TEST(ControllabilityTest, NonFiniteMatricesAreRefusedNotReadUninitialized) {
  // JacobiSVD stops on a non-finite entry without setting its results; the
  // PBH test then read uninitialized memory (valgrind) and its verdict
  // depended on the heap's contents.
  Eigen::MatrixXd A = Eigen::MatrixXd::Identity(2, 2);
  A(0, 1) = std::numeric_limits<double>::infinity();
  const Eigen::MatrixXd B = Eigen::MatrixXd::Ones(2, 1);
  EXPECT_THROW(UncontrollableEigenvalues(A, B), NumericalError);
  A(0, 1) = std::nan("");
  EXPECT_THROW(UncontrollableEigenvalues(A, B), NumericalError);
}

}  // namespace
}  // namespace qlcc::lti
