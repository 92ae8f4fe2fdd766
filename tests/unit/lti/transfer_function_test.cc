#include "compiler/lti/transfer_function.h"

#include <cmath>

#include <gtest/gtest.h>

#include "compiler/lti/numerical_error.h"
#include "tests/unit/lti/maglev_fixture.h"

namespace qlcc::lti {
namespace {

TransferFunction Tf(std::initializer_list<double> num, std::initializer_list<double> den) {
  Polynomial n(static_cast<Eigen::Index>(num.size())), d(static_cast<Eigen::Index>(den.size()));
  Eigen::Index i = 0;
  for (double c : num) n(i++) = c;
  i = 0;
  for (double c : den) d(i++) = c;
  return MakeTransferFunction(n, d);
}

TEST(TransferFunctionTest, MakeTrimsAndRejectsZeroDenominator) {
  const TransferFunction g = Tf({0.0, 0.0, 2.0}, {0.0, 1.0, 3.0});
  EXPECT_EQ(g.num, (Polynomial{{2.0}}));
  EXPECT_EQ(g.den, (Polynomial{{1.0, 3.0}}));
  EXPECT_THROW(Tf({1.0}, {0.0, 0.0}), NumericalError);
  // Not normalized by Make, normalized by Normalized().
  const TransferFunction h = Tf({4.0}, {2.0, 6.0});
  EXPECT_EQ(h.den(0), 2.0);
  EXPECT_EQ(Normalized(h).den, (Polynomial{{1.0, 3.0}}));
  EXPECT_EQ(Normalized(h).num, (Polynomial{{2.0}}));
}

TEST(TransferFunctionTest, DcGainOfFreeIntegratorIsInfinite) {
  // 10/(s(s+10)): one free integrator, s G(s) -> 10/10 = +1 at 0 (qlc-theory.md section 9 loop).
  const DcGain gain = ComputeDcGain(Tf({10.0}, {1.0, 10.0, 0.0}));
  EXPECT_TRUE(gain.infinite);
  EXPECT_EQ(gain.integrators, 1);
  EXPECT_EQ(gain.value, 1.0);
  // -5/s^2: two integrators, negative sign.
  const DcGain double_integrator = ComputeDcGain(Tf({-5.0}, {1.0, 0.0, 0.0}));
  EXPECT_TRUE(double_integrator.infinite);
  EXPECT_EQ(double_integrator.integrators, 2);
  EXPECT_EQ(double_integrator.value, -1.0);
}

TEST(TransferFunctionTest, DcGainOfSecondOrderPlantIsOne) {
  // 1/(s^2 + 0.4 s + 1) at s = 0 is 1/1 (qlc-theory.md section 3 example).
  const DcGain gain = ComputeDcGain(Tf({1.0}, {1.0, 0.4, 1.0}));
  EXPECT_FALSE(gain.infinite);
  EXPECT_EQ(gain.integrators, 0);
  EXPECT_DOUBLE_EQ(gain.value, 1.0);
  // Maglev: P0 = -3473.12 / -208362.7 = 0.016669 (qlc-theory.md section 8).
  EXPECT_NEAR(ComputeDcGain(testing::MaglevTf()).value, 3473.12 / 208362.7, 1e-15);
  EXPECT_NEAR(ComputeDcGain(testing::MaglevTf()).value, 0.016669, 5e-7);
}

TEST(TransferFunctionTest, DcGainCancelsRootsAtOrigin) {
  // s (s + 2) / (s (s + 1)(s + 4)) = (s + 2)/((s + 1)(s + 4)) -> 2/4 at 0.
  const DcGain cancelled = ComputeDcGain(Tf({1.0, 2.0, 0.0}, {1.0, 5.0, 4.0, 0.0}));
  EXPECT_FALSE(cancelled.infinite);
  EXPECT_DOUBLE_EQ(cancelled.value, 0.5);
  // s^2 / (s (s + 1)): a zero at the origin remains, G(0) = 0.
  const DcGain zero = ComputeDcGain(Tf({1.0, 0.0, 0.0}, {1.0, 1.0, 0.0}));
  EXPECT_FALSE(zero.infinite);
  EXPECT_EQ(zero.value, 0.0);
  // s / s^3 = 1/s^2: two integrators left after cancelling one.
  const DcGain left = ComputeDcGain(Tf({1.0, 0.0}, {1.0, 0.0, 0.0, 0.0}));
  EXPECT_TRUE(left.infinite);
  EXPECT_EQ(left.integrators, 2);
  // A rounding-level constant term (as from a state-space conversion) counts as 0.
  const DcGain noisy = ComputeDcGain(Tf({10.0}, {1.0, 10.0, 1e-17}));
  EXPECT_TRUE(noisy.infinite);
  EXPECT_EQ(noisy.integrators, 1);
}

TEST(TransferFunctionTest, RelativeDegreeAndHighFrequencyGain) {
  const TransferFunction maglev = testing::MaglevTf();
  EXPECT_EQ(RelativeDegree(maglev), 3);
  // b0 = -3473.12 / 1 (qlc-theory.md section 7).
  EXPECT_EQ(HighFrequencyGain(maglev), -3473.12);
  EXPECT_TRUE(IsProper(maglev));
  EXPECT_TRUE(IsStrictlyProper(maglev));
  const TransferFunction biproper = Tf({3.0, 1.0}, {2.0, 5.0});
  EXPECT_EQ(RelativeDegree(biproper), 0);
  EXPECT_EQ(HighFrequencyGain(biproper), 1.5);
  EXPECT_TRUE(IsProper(biproper));
  EXPECT_FALSE(IsStrictlyProper(biproper));
  const TransferFunction improper = Tf({1.0, 0.0, 1.0}, {1.0, 1.0});
  EXPECT_EQ(RelativeDegree(improper), -1);
  EXPECT_FALSE(IsProper(improper));
}

TEST(TransferFunctionTest, SeriesParallelFeedback) {
  const TransferFunction g = Tf({10.0}, {1.0, 10.0, 0.0});
  // Unit negative feedback: 10/(s^2 + 10 s + 10), by hand.
  const TransferFunction closed = Feedback(g, Constant(1.0));
  EXPECT_EQ(closed.num, (Polynomial{{10.0}}));
  EXPECT_EQ(closed.den, (Polynomial{{1.0, 10.0, 10.0}}));
  // With controller 5 in series: 50/(s^2 + 10 s + 50).
  const TransferFunction loop = Feedback(Series(Constant(5.0), g), Constant(1.0));
  EXPECT_EQ(loop.num, (Polynomial{{50.0}}));
  EXPECT_EQ(loop.den, (Polynomial{{1.0, 10.0, 50.0}}));
  // 1/(s+1) + 1/(s+2) = (2s + 3)/(s^2 + 3s + 2).
  const TransferFunction sum = Parallel(Tf({1.0}, {1.0, 1.0}), Tf({1.0}, {1.0, 2.0}));
  EXPECT_EQ(sum.num, (Polynomial{{2.0, 3.0}}));
  EXPECT_EQ(sum.den, (Polynomial{{1.0, 3.0, 2.0}}));
  // Property: every combination agrees with the pointwise formula.
  const TransferFunction h = Tf({1.0, 3.0}, {1.0, 7.0});
  for (double w : {0.1, 1.0, 13.0}) {
    const std::complex<double> s(0.2, w);
    const std::complex<double> gs = Evaluate(g, s), hs = Evaluate(h, s);
    EXPECT_LT(std::abs(Evaluate(Feedback(g, h), s) - gs / (1.0 + gs * hs)), 1e-13 * std::abs(gs));
    EXPECT_LT(std::abs(Evaluate(Series(g, h), s) - gs * hs), 1e-13 * std::abs(gs * hs));
    EXPECT_LT(std::abs(Evaluate(Parallel(g, h), s) - (gs + hs)), 1e-13 * std::abs(gs + hs));
    EXPECT_LT(std::abs(Evaluate(Scale(g, -2.0), s) + 2.0 * gs), 1e-14 * std::abs(gs));
  }
}

TEST(TransferFunctionTest, PolesAndZeros) {
  const TransferFunction g = Tf({2.0, 6.0}, {1.0, 3.0, 2.0});  // 2(s+3)/((s+1)(s+2))
  const Eigen::VectorXcd zeros = Zeros(g);
  ASSERT_EQ(zeros.size(), 1);
  EXPECT_NEAR(zeros(0).real(), -3.0, 1e-14);
  const Eigen::VectorXcd poles = Poles(g);
  ASSERT_EQ(poles.size(), 2);
  EXPECT_NEAR(std::min(poles(0).real(), poles(1).real()), -2.0, 1e-14);
  EXPECT_NEAR(std::max(poles(0).real(), poles(1).real()), -1.0, 1e-14);
}

TEST(TransferFunctionTest, ToStringForReports) {
  EXPECT_EQ(ToString(testing::MaglevTf()), "-3473.12 / (s^3 + 212.615 s^2 - 980 s - 208362.7)");
  EXPECT_EQ(ToString(Tf({1.0, 2.0}, {1.0, 0.0})), "(s + 2) / s");
  EXPECT_EQ(ToString(Constant(-2.5)), "-2.5");
  // Shortest round-trip by default, rounded when asked.
  EXPECT_EQ(ToString(Tf({0.1 + 0.7, 1.0}, {1.0, 1.0 / 3.0})), "(0.7999999999999999 s + 1) / (s + 0.3333333333333333)");
  EXPECT_EQ(ToString(Tf({0.1 + 0.7, 1.0}, {1.0, 1.0 / 3.0}), 6), "(0.8 s + 1) / (s + 0.333333)");
  EXPECT_EQ(ToString(Tf({0.0}, {1.0, 1.0})), "0 / (s + 1)");
}

}  // namespace
}  // namespace qlcc::lti
