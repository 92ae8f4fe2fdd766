#include "compiler/lti/lyapunov.h"

#include <cmath>
#include <cstdint>
#include <random>

#include <gtest/gtest.h>

#include "compiler/lti/dense_decompositions.h"
#include "compiler/lti/numerical_error.h"
#include "tests/unit/lti/maglev_fixture.h"

namespace qlcc::lti {
namespace {

// Uniform in [-1, 1) from the top 53 bits: fixed by the standard for a fixed seed.
Eigen::MatrixXd SeededMatrix(int rows, int cols, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  Eigen::MatrixXd m(rows, cols);
  for (int j = 0; j < cols; ++j)
    for (int i = 0; i < rows; ++i) m(i, j) = 2.0 * std::ldexp(static_cast<double>(rng() >> 11), -53) - 1.0;
  return m;
}

TEST(LyapunovTest, ScalarClosedForms) {
  // 2 a x + q = 0 -> x = -q / (2 a); a^2 x - x + q = 0 -> x = q / (1 - a^2).
  EXPECT_NEAR(SolveContinuousLyapunov(Eigen::MatrixXd{{-3.0}}, Eigen::MatrixXd{{2.0}})(0, 0),
              1.0 / 3.0, 1e-15);
  EXPECT_NEAR(SolveDiscreteLyapunov(Eigen::MatrixXd{{0.5}}, Eigen::MatrixXd{{3.0}})(0, 0), 4.0,
              1e-14);
}

TEST(LyapunovTest, ContinuousResidualOnSeededStableMatrices) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const int n = 6;
    // Shift a random matrix left of its spectral abscissa to make it Hurwitz.
    Eigen::MatrixXd A = SeededMatrix(n, n, seed);
    A -= (SchurEigenvalues(A).real().maxCoeff() + 0.5) *
         Eigen::MatrixXd::Identity(n, n);
    const Eigen::MatrixXd b = SeededMatrix(n, 2, seed + 100);
    const Eigen::MatrixXd Q = b * b.transpose();
    const Eigen::MatrixXd X = SolveContinuousLyapunov(A, Q);
    const double residual = (A * X + X * A.transpose() + Q).norm();
    EXPECT_LT(residual, 1e-13 * (2.0 * A.norm() * X.norm() + Q.norm()));
    EXPECT_LT((X - X.transpose()).norm(), 1e-15 * X.norm());
    // Gramian of a stable system is positive semidefinite.
    EXPECT_GT(SymmetricEigenvalues(X).minCoeff(),
              -1e-12 * X.norm());
  }
}

TEST(LyapunovTest, DiscreteResidual) {
  const int n = 5;
  Eigen::MatrixXd A = SeededMatrix(n, n, 7);
  A *= 0.9 / SchurEigenvalues(A).cwiseAbs().maxCoeff();
  const Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd X = SolveDiscreteLyapunov(A, Q);
  EXPECT_LT((A * X * A.transpose() - X + Q).norm(), 1e-13 * (A.squaredNorm() * X.norm() + X.norm()));
}

TEST(LyapunovTest, MaglevClosedLoopResidual) {
  // The open-loop maglev has the eigenvalue pair +-sqrt(980) = +-31.305
  // (qlc-theory.md section 8), so lambda_i + lambda_j = 0 and the equation has
  // no unique solution: the error must name that pair.
  const Eigen::MatrixXd A = testing::MaglevPhysical().A;
  const Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(3, 3);
  try {
    SolveContinuousLyapunov(A, Q);
    FAIL() << "expected NumericalError for the eigenvalue pair +-31.305";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("31.305"), std::string::npos) << e.what();
  }
  // The shifted plant A - 40 I has no such pair: check the residual there.
  const Eigen::MatrixXd shifted = A - 40.0 * Eigen::MatrixXd::Identity(3, 3);
  const Eigen::MatrixXd X = SolveContinuousLyapunov(shifted, Q);
  EXPECT_LT((shifted * X + X * shifted.transpose() + Q).norm(),
            1e-12 * (2.0 * shifted.norm() * X.norm() + 1.0));
}

TEST(LyapunovTest, DiscreteReciprocalEigenvaluesThrow) {
  // Eigenvalues 2 and 0.5 have product 1: A X A' - X + Q = 0 is singular.
  EXPECT_THROW(SolveDiscreteLyapunov(Eigen::MatrixXd{{2.0, 1.0}, {0.0, 0.5}},
                                     Eigen::MatrixXd::Identity(2, 2)),
               NumericalError);
}

}  // namespace
}  // namespace qlcc::lti
