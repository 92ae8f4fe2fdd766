#include "compiler/lti/state_space.h"

#include <cmath>

#include <gtest/gtest.h>

#include "compiler/lti/numerical_error.h"
#include "tests/unit/lti/maglev_fixture.h"

namespace qlcc::lti {
namespace {

using testing::MaglevPhysical;
using testing::MaglevTf;
using testing::SpectrumMismatch;

Eigen::VectorXcd MaglevPoles() {
  Eigen::VectorXcd p(3);
  p << -212.615, std::sqrt(980.0), -std::sqrt(980.0);  // (s^2 - 980)(s + 212.615)
  return p;
}

void ExpectSameFrequencyResponse(const StateSpace& sys, const TransferFunction& g, double tol) {
  for (double w : {0.01, 0.3, 1.0, 31.0, 200.0, 1e4}) {
    const std::complex<double> s(0.0, w);
    const std::complex<double> expected = Evaluate(g, s);
    EXPECT_LT(std::abs(Evaluate(sys, s) - expected), tol * std::abs(expected)) << "w = " << w;
  }
}

TEST(StateSpaceTest, MaglevRealizationIsBalancedAndExact) {
  const StateSpace sys = ToStateSpace(MaglevTf());
  ASSERT_EQ(sys.order(), 3);
  EXPECT_EQ(sys.D(0, 0), 0.0);
  // Poles of the realization against the closed form, tight relative tolerance.
  EXPECT_LT(SpectrumMismatch(Poles(sys), MaglevPoles()), 1e-12);
  // Balanced: entries of A comparable to the spectral radius (212.6), while the
  // unbalanced companion column holds 208362.7. Property, factor 10 margin.
  EXPECT_LT(sys.A.lpNorm<Eigen::Infinity>(), 10.0 * 212.615);
  ExpectSameFrequencyResponse(sys, MaglevTf(), 1e-12);
}

TEST(StateSpaceTest, WideCoefficientSpreadIsWellConditioned) {
  // Butterworth at Omega = 1e4 (coefficients 1 .. 1e12) and a plant whose
  // poles span 1e4: (s + 0.1)(s + 10)(s + 1000) with a zero at -1.
  for (const TransferFunction& g :
       {MakeTransferFunction(Polynomial{{1e12}}, Polynomial{{1.0, 2e4, 2e8, 1e12}}),
        MakeTransferFunction(Polynomial{{5.0, 5.0}},
                             PolyMultiply(PolyMultiply(Polynomial{{1.0, 0.1}}, Polynomial{{1.0, 10.0}}),
                                          Polynomial{{1.0, 1000.0}}))}) {
    const StateSpace sys = ToStateSpace(g);
    EXPECT_LT(SpectrumMismatch(Poles(sys), Poles(g)), 1e-11);
    const double radius = Poles(g).cwiseAbs().maxCoeff();
    EXPECT_LT(sys.A.lpNorm<Eigen::Infinity>(), 10.0 * radius);
    ExpectSameFrequencyResponse(sys, g, 1e-11);
  }
}

TEST(StateSpaceTest, BiproperAndStaticRealizations) {
  // (2 s + 3)/(s + 1) = 2 + 1/(s + 1): D = 2.
  const TransferFunction g = MakeTransferFunction(Polynomial{{2.0, 3.0}}, Polynomial{{1.0, 1.0}});
  const StateSpace sys = ToStateSpace(g);
  EXPECT_EQ(sys.order(), 1);
  EXPECT_DOUBLE_EQ(sys.D(0, 0), 2.0);
  ExpectSameFrequencyResponse(sys, g, 1e-14);
  const StateSpace gain = ToStateSpace(Constant(4.0));
  EXPECT_EQ(gain.order(), 0);
  EXPECT_EQ(gain.D(0, 0), 4.0);
  EXPECT_THROW(ToStateSpace(MakeTransferFunction(Polynomial{{1.0, 0.0}}, Polynomial{{1.0}})),
               NumericalError);
}

TEST(StateSpaceTest, PhysicalMaglevToTransferFunction) {
  // Physical states give the transfer function of qlc-theory.md section 8.
  const TransferFunction g = Normalized(ToTransferFunction(MaglevPhysical()));
  const TransferFunction expected = MaglevTf();
  ASSERT_EQ(RelativeDegree(g), 3);  // leading rounding noise removed
  ASSERT_EQ(g.num.size(), 1);
  EXPECT_NEAR(g.num(0), -3473.12, 1e-12 * 3473.12);
  ASSERT_EQ(g.den.size(), 4);
  for (int i = 0; i < 4; ++i)
    EXPECT_NEAR(g.den(i), expected.den(i), 1e-12 * std::abs(expected.den(i)) + 1e-9);
}

TEST(StateSpaceTest, TransferFunctionRoundTrip) {
  for (const TransferFunction& g :
       {MaglevTf(), MakeTransferFunction(Polynomial{{1.0, 2.0, 5.0}}, Polynomial{{1.0, 0.4, 1.0}}),
        MakeTransferFunction(Polynomial{{3.0, -1.0}}, Polynomial{{2.0, 3.0, 7.0, 1.0}})}) {
    const TransferFunction expected = Normalized(g);
    const TransferFunction back = Normalized(ToTransferFunction(ToStateSpace(g)));
    ASSERT_EQ(back.num.size(), expected.num.size());
    ASSERT_EQ(back.den.size(), expected.den.size());
    const double scale_num = expected.num.cwiseAbs().maxCoeff();
    const double scale_den = expected.den.cwiseAbs().maxCoeff();
    for (Eigen::Index i = 0; i < back.num.size(); ++i)
      EXPECT_NEAR(back.num(i), expected.num(i), 1e-12 * scale_num);
    for (Eigen::Index i = 0; i < back.den.size(); ++i)
      EXPECT_NEAR(back.den(i), expected.den(i), 1e-12 * scale_den);
  }
}

TEST(StateSpaceTest, SeriesAndFeedbackMatchTransferFunctions) {
  const TransferFunction plant = MaglevTf();
  // The seed's loop-shaping controller (qlc-theory.md section 8),
  // biproper (D = -1.086e5): -1.086e5 (s + 1.705)(s + 5.15) / (s (s + 7821)).
  const TransferFunction controller = MakeTransferFunction(
      PolyScale(PolyMultiply(Polynomial{{1.0, 1.705}}, Polynomial{{1.0, 5.15}}), -1.086e5),
      PolyMultiply(Polynomial{{1.0, 0.0}}, Polynomial{{1.0, 7821.0}}));
  const StateSpace loop = Series(ToStateSpace(controller), ToStateSpace(plant));
  ExpectSameFrequencyResponse(loop, Series(controller, plant), 1e-11);
  const StateSpace closed = Feedback(loop, ToStateSpace(Constant(1.0)));
  ExpectSameFrequencyResponse(closed, Feedback(Series(controller, plant), Constant(1.0)), 1e-10);
  // qlc-theory.md section 8: this loop is stable at N = 1.
  EXPECT_TRUE(IsHurwitz(closed.A));
  // Feed-through on both paths: g = (s + 1)/(s + 2), h = 2.
  const TransferFunction g = MakeTransferFunction(Polynomial{{1.0, 1.0}}, Polynomial{{1.0, 2.0}});
  const StateSpace fb = Feedback(ToStateSpace(g), ToStateSpace(Constant(2.0)));
  ExpectSameFrequencyResponse(fb, Feedback(g, Constant(2.0)), 1e-13);
  // An algebraic loop 1 + 1 * (-1) = 0 is ill-posed.
  EXPECT_THROW(Feedback(ToStateSpace(Constant(1.0)), ToStateSpace(Constant(-1.0))), NumericalError);
}

TEST(StateSpaceTest, StabilityPredicates) {
  EXPECT_FALSE(IsHurwitz(MaglevPhysical().A));
  EXPECT_TRUE(IsHurwitz(Eigen::MatrixXd{{-1.0, 5.0}, {0.0, -0.1}}));
  EXPECT_FALSE(IsHurwitz(Eigen::MatrixXd{{-1.0, 5.0}, {0.0, -0.1}}, 0.2));
  EXPECT_FALSE(IsHurwitz(Eigen::MatrixXd{{0.0, 1.0}, {0.0, 0.0}}));  // double integrator
  EXPECT_TRUE(IsSchur(Eigen::MatrixXd{{0.5, 10.0}, {0.0, -0.9}}));
  EXPECT_FALSE(IsSchur(Eigen::MatrixXd{{0.5, 10.0}, {0.0, -0.9}}, 0.2));
  EXPECT_FALSE(IsSchur(Eigen::MatrixXd{{1.0}}));
}

TEST(StateSpaceTest, ControllabilityAndObservability) {
  EXPECT_TRUE(IsControllable(MaglevPhysical()));
  EXPECT_TRUE(IsObservable(MaglevPhysical()));
  StateSpace sys;
  sys.A = Eigen::MatrixXd{{-1.0, 0.0}, {0.0, 3.5}};
  sys.B = Eigen::MatrixXd{{1.0}, {0.0}};  // the mode at 3.5 is not reached
  sys.C = Eigen::MatrixXd{{1.0, 1.0}};
  sys.D = Eigen::MatrixXd::Zero(1, 1);
  EXPECT_FALSE(IsControllable(sys));
  EXPECT_TRUE(IsObservable(sys));
  sys.B = Eigen::MatrixXd{{1.0}, {1.0}};
  sys.C = Eigen::MatrixXd{{0.0, 1.0}};
  EXPECT_TRUE(IsControllable(sys));
  EXPECT_FALSE(IsObservable(sys));
}

}  // namespace
}  // namespace qlcc::lti
