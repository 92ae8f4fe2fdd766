#include "compiler/lti/discretize.h"

#include <cmath>

#include <gtest/gtest.h>

#include "compiler/lti/dense_decompositions.h"
#include "compiler/lti/lyapunov.h"
#include "compiler/lti/numerical_error.h"
#include "tests/unit/lti/maglev_fixture.h"

namespace qlcc::lti {
namespace {

StateSpace DoubleIntegrator() {
  StateSpace sys;
  sys.A = Eigen::MatrixXd{{0.0, 1.0}, {0.0, 0.0}};
  sys.B = Eigen::MatrixXd{{0.0}, {1.0}};
  sys.C = Eigen::MatrixXd{{1.0, 0.0}};
  sys.D = Eigen::MatrixXd::Zero(1, 1);
  return sys;
}

TEST(DiscretizeTest, ZohOfDoubleIntegrator) {
  // Closed form: Ad = [1 T; 0 1], Bd = [T^2/2; T].
  for (double T : {1e-3, 0.1, 2.0}) {
    const DiscreteStateSpace d = DiscretizeZoh(DoubleIntegrator(), T);
    EXPECT_EQ(d.sample_time, T);
    EXPECT_NEAR(d.A(0, 0), 1.0, 1e-15);
    EXPECT_NEAR(d.A(0, 1), T, 1e-15 * T);
    EXPECT_NEAR(d.A(1, 0), 0.0, 1e-15);
    EXPECT_NEAR(d.A(1, 1), 1.0, 1e-15);
    EXPECT_NEAR(d.B(0, 0), 0.5 * T * T, 1e-15 * T * T);
    EXPECT_NEAR(d.B(1, 0), T, 1e-15 * T);
    EXPECT_EQ(d.C, DoubleIntegrator().C);
  }
}

TEST(DiscretizeTest, ZohOfFirstOrderLag) {
  // x' = -a x + b u: Ad = e^{-aT}, Bd = b (1 - e^{-aT}) / a.
  const double a = 2.5, b = 4.0;
  StateSpace sys;
  sys.A = Eigen::MatrixXd{{-a}};
  sys.B = Eigen::MatrixXd{{b}};
  sys.C = Eigen::MatrixXd{{1.0}};
  sys.D = Eigen::MatrixXd::Zero(1, 1);
  for (double T : {1e-4, 0.01, 0.4, 3.0}) {
    const DiscreteStateSpace d = DiscretizeZoh(sys, T);
    EXPECT_NEAR(d.A(0, 0), std::exp(-a * T), 1e-15);
    EXPECT_NEAR(d.B(0, 0), b * (-std::expm1(-a * T)) / a, 1e-14 * d.B(0, 0));
  }
}

TEST(DiscretizeTest, ZohOfMaglevMatchesEigenDecomposition) {
  // Independent computation: e^{AT} = V e^{Lambda T} V^-1 for the
  // diagonalizable maglev (distinct poles), and Bd = A^-1 (Ad - I) B since A
  // is invertible (det = -208362.7 * ... != 0).
  const StateSpace sys = testing::MaglevPhysical();
  const double T = 1e-3;
  const EigenPairs eig = EigenDecomposition(sys.A);
  const Eigen::MatrixXcd& V = eig.vectors;
  const Eigen::MatrixXcd expm = V * (eig.values * T).array().exp().matrix().asDiagonal() * LuInverse(V);
  const Eigen::MatrixXd ad = expm.real();
  const Eigen::MatrixXd bd =
      FullPivLuSolve(sys.A, Eigen::MatrixXd((ad - Eigen::MatrixXd::Identity(3, 3)) * sys.B));
  const DiscreteStateSpace d = DiscretizeZoh(sys, T);
  EXPECT_LT((d.A - ad).norm(), 1e-12 * ad.norm());
  EXPECT_LT((d.B - bd).norm(), 1e-9 * bd.norm());
}

TEST(DiscretizeTest, TustinPreservesFrequencyResponseAtWarpedPoints) {
  // Property of s = (2/T)(z-1)/(z+1): Gd(z) = G(s) at z = (1 + sT/2)/(1 - sT/2).
  const StateSpace sys = ToStateSpace(MakeTransferFunction(Polynomial{{2.0, 3.0, 1.0}},
                                                           Polynomial{{1.0, 0.4, 1.0}}));
  const double T = 0.05;
  const DiscreteStateSpace d = DiscretizeTustin(sys, T);
  for (double w : {0.1, 1.0, 10.0}) {
    const std::complex<double> s(0.0, w);
    const std::complex<double> z = (1.0 + s * T / 2.0) / (1.0 - s * T / 2.0);
    Eigen::MatrixXcd resolvent = -d.A.cast<std::complex<double>>();
    resolvent.diagonal().array() += z;
    const std::complex<double> gd =
        (d.C.cast<std::complex<double>>() *
         FullPivLuSolve(resolvent, Eigen::VectorXcd(d.B.col(0).cast<std::complex<double>>())))(0, 0) +
        d.D(0, 0);
    const std::complex<double> g = Evaluate(sys, s);
    EXPECT_LT(std::abs(gd - g), 1e-12 * std::abs(g)) << "w = " << w;
  }
  // A pole at s = 2/T makes the map singular.
  StateSpace bad = sys;
  bad.A = Eigen::MatrixXd{{2.0 / T}};
  bad.B = Eigen::MatrixXd{{1.0}};
  bad.C = Eigen::MatrixXd{{1.0}};
  EXPECT_THROW(DiscretizeTustin(bad, T), NumericalError);
}

TEST(DiscretizeTest, WhiteNoiseScalarClosedForm) {
  // x' = -a x + b w: Qd = b^2 (1 - e^{-2aT}) / (2a).
  const double a = 3.0, b = 2.0, T = 0.2;
  const StochasticDiscretization d =
      DiscretizeWhiteNoise(Eigen::MatrixXd{{-a}}, Eigen::MatrixXd{{b}}, T);
  EXPECT_NEAR(d.Ad(0, 0), std::exp(-a * T), 1e-15);
  const double expected = b * b * (-std::expm1(-2.0 * a * T)) / (2.0 * a);
  EXPECT_NEAR(d.Qd(0, 0), expected, 1e-14 * expected);
}

TEST(DiscretizeTest, WhiteNoiseMatchesStationaryCovariance) {
  // For stable A, with P the continuous Gramian (A P + P A' + B B' = 0),
  // Qd = P - Ad P Ad' (the covariance gained over one step from x = 0).
  const Eigen::MatrixXd A{{-1.0, 2.0, 0.0}, {-2.0, -1.0, 0.5}, {0.0, 0.0, -4.0}};
  const Eigen::MatrixXd B{{0.0}, {1.0}, {2.0}};
  const double T = 0.3;
  const StochasticDiscretization d = DiscretizeWhiteNoise(A, B, T);
  const Eigen::MatrixXd P = SolveContinuousLyapunov(A, B * B.transpose());
  const Eigen::MatrixXd expected = P - d.Ad * P * d.Ad.transpose();
  EXPECT_LT((d.Qd - expected).norm(), 1e-13 * expected.norm());
  EXPECT_LT((d.Ad - DiscretizeZoh(StateSpace{A, B, Eigen::MatrixXd::Zero(1, 3),
                                             Eigen::MatrixXd::Zero(1, 1)},
                                  T)
                        .A)
                .norm(),
            1e-14);
}

}  // namespace
}  // namespace qlcc::lti
