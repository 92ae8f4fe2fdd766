#include "compiler/codegen/fixed_point_format.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "compiler/codegen/fixed_point_step.h"
#include "compiler/codegen/manifest.h"
#include "compiler/codegen/peak_gain.h"
#include "compiler/lti/numerical_error.h"
#include "tests/unit/codegen/test_controllers.h"

namespace qlcc::codegen {
namespace {

using testing::AdrcFirstOrder;
using testing::ObserverServoMarginal;
using testing::PiBackCalculation;

SignalRanges TestRanges() {
  SignalRanges r;
  r.r = {-1.0, 1.0};
  r.y = {-2.0, 2.0};
  r.u = {-1.5, 1.5};
  return r;
}

TEST(FixedPointFormat, FracBitsFromBound) {
  // 1.0 with headroom 2 in q15: 2 * 2^f <= 32767 -> f = 13 (2^14 = 16384 > 16383.5).
  EXPECT_EQ(FracBitsForBound(1.0, 2.0, 16), 13);
  EXPECT_EQ(FracBitsForBound(1.0, 1.0, 16), 14);
  EXPECT_EQ(FracBitsForBound(0.001, 1.0, 16), 24);  // 0.001 * 2^24 = 16777 <= 32767 < 33554
  EXPECT_EQ(FracBitsForBound(1000.0, 1.0, 16), 5);  // 32000 <= 32767
  EXPECT_EQ(FracBitsForBound(70000.0, 1.0, 16), -2);
  for (double b : {1e-6, 0.3, 7.0, 12345.0}) {
    for (int w : {16, 32}) {
      const int f = FracBitsForBound(b, 2.0, w);
      const double max = std::ldexp(1.0, w - 1) - 1.0;
      EXPECT_LE(2.0 * b * std::ldexp(1.0, f), max);
      EXPECT_GT(2.0 * b * std::ldexp(1.0, f + 1), max);
    }
  }
}

// With an operating point the C computes the state's operand v = a - U0 in
// the word from the absolute command a in [U_MIN, U_MAX]: for random
// operating points and limits (ties of the rounding included: u0 and the
// limits on multiples of 2^-17) every such difference fits the word, and the
// formats of r and y hold y0 +- the largest deviation (the input box).
TEST(FixedPointFormat, WithAnOperatingPointTheDeviationOfEveryCommandFitsTheWord) {
  std::mt19937 rng(20261217);
  std::uniform_int_distribution<int> ticks(-(1 << 18), 1 << 18);
  std::uniform_int_distribution<int> scale(-6, 12);
  for (int trial = 0; trial < 2000; ++trial) {
    auto c = PiBackCalculation();
    const double unit = std::ldexp(1.0, scale(rng) - 17);
    const double u0 = ticks(rng) * unit;
    const double lo = -std::abs(ticks(rng) * unit) - unit, hi = std::abs(ticks(rng) * unit) + unit;
    c.limits = {lo, hi};
    c.offsets = {u0, ticks(rng) * unit, u0 + lo, u0 + hi};
    SignalRanges ranges = TestRanges();
    ranges.u = {lo, hi};
    for (Numeric numeric : {Numeric::kQ15, Numeric::kQ31}) {
      const auto fx = DesignFixedPoint(c, ranges, numeric, std::nullopt);
      const int64_t word_max = (int64_t{1} << (fx.word_bits - 1)) - 1;
      ASSERT_LE(fx.u_max_raw - fx.u0_raw, word_max) << trial;
      ASSERT_GE(fx.u_min_raw - fx.u0_raw, -word_max - 1) << trial;
      ASSERT_EQ(fx.y_box_hi_raw, QuantizeSignal(c.offsets.y0 + 2.0, fx.y.frac_bits, fx.word_bits));
      ASSERT_LT(std::abs(DequantizeSignal(fx.y_box_hi_raw, fx.y.frac_bits) - (c.offsets.y0 + 2.0)),
                std::ldexp(1.0, -fx.y.frac_bits))
          << trial << ": the box corner saturated";
    }
  }
}

TEST(FixedPointFormat, StateBoundOfThePiIsItsPeakToPeakGain) {
  const auto c = PiBackCalculation();
  const auto fx = DesignFixedPoint(c, TestRanges(), Numeric::kQ15, std::nullopt);
  // Scalar Ac = a: G_j = |B_j| / (1 - |a|); free response peak = |init| max|y|.
  const double a = c.Ac(0, 0);
  const double expect = (std::abs(c.Br(0)) * 1.0 + std::abs(c.By(0)) * 2.0 + std::abs(c.Bv(0)) * 1.5) /
                            (1.0 - std::abs(a)) +
                        std::abs(c.init_per_y(0)) * 2.0;
  EXPECT_NEAR(fx.states[0].bound, expect, 1e-9 * expect);
  EXPECT_EQ(fx.states[0].frac_bits, FracBitsForBound(expect, 2.0, 16));
}

TEST(FixedPointFormat, MarginalStateNeedsObservedPeaks) {
  const auto c = ObserverServoMarginal();
  EXPECT_THROW(DesignFixedPoint(c, TestRanges(), Numeric::kQ15, std::nullopt), NumericalError);
  // With peaks: the bound is max(equilibrium bound, peak). At u = v with
  // r = y (the only compatible rest), z = (v + K xhat) / ki; the least-squares
  // map over the box gives at least the peak we pass.
  const auto fx = DesignFixedPoint(c, TestRanges(), Numeric::kQ15, Eigen::Vector2d(0.0, 3.0));
  EXPECT_GE(fx.states[1].bound, 3.0);
  EXPECT_NE(fx.states[1].bound_source.find("marginal"), std::string::npos);
  EXPECT_NE(fx.states[0].bound_source.find("peak-to-peak"), std::string::npos);
}

// The accumulator of every row cannot overflow: the worst sum over all raw
// operand values, computed in 128 bits here, fits the accumulator.
TEST(FixedPointFormat, AccumulatorCannotOverflow) {
  for (Numeric numeric : {Numeric::kQ15, Numeric::kQ31}) {
    for (const auto& make : {PiBackCalculation, AdrcFirstOrder}) {
      const auto fx = DesignFixedPoint(make(), TestRanges(), numeric, std::nullopt);
      const __int128 operand_max = static_cast<__int128>(1) << (fx.word_bits - 1);
      const __int128 acc_max = (static_cast<__int128>(1) << (fx.acc_bits - 1)) - 1;
      auto check = [&](const FixedRow& row) {
        __int128 worst = 0;
        for (const auto& t : row.terms) {
          ASSERT_GE(t.shift, 0);
          const __int128 p = (t.raw < 0 ? -static_cast<__int128>(t.raw) : t.raw) * operand_max;
          worst += (p >> t.shift) + 1;
        }
        EXPECT_LE(worst, acc_max);
      };
      check(fx.u_row);
      for (const auto& r : fx.state_rows) check(r);
      for (const auto& r : fx.init_rows) check(r);
    }
  }
}

// Each coefficient keeps W-1 significant bits (unless it is tiny): the
// relative quantization error is at most 2^-(W-2).
TEST(FixedPointFormat, CoefficientErrorWithinHalfAnUlpOfItsFormat) {
  const auto fx = DesignFixedPoint(AdrcFirstOrder(), TestRanges(), Numeric::kQ15, std::nullopt);
  EXPECT_LE(fx.max_coefficient_error, std::ldexp(1.0, -14));
  const auto fx31 = DesignFixedPoint(AdrcFirstOrder(), TestRanges(), Numeric::kQ31, std::nullopt);
  EXPECT_LE(fx31.max_coefficient_error, std::ldexp(1.0, -30));
  const auto q = QuantizedCoefficients(fx31, AdrcFirstOrder());
  EXPECT_LT((q.Ac - AdrcFirstOrder().Ac).cwiseAbs().maxCoeff(), 1e-8);
}

// The bit-exact model in open loop follows the float64 update on random
// inputs in range: q15 within 2 % of the actuator range (3), and q31, with
// 16 more bits everywhere, at least 2^12 times closer than q15.
TEST(FixedPointStep, FollowsTheFloatUpdateOpenLoop) {
  const auto c = AdrcFirstOrder();
  double worst[2] = {0.0, 0.0};
  int index = 0;
  for (Numeric numeric : {Numeric::kQ15, Numeric::kQ31}) {
    const auto fx = DesignFixedPoint(c, TestRanges(), numeric, std::nullopt);
    FixedPointStep model(fx);
    ControllerState ref = InitControllerState(c, 0.5);
    model.InitReal(0.5);
    std::mt19937_64 rng(3);
    for (int k = 0; k < 3000; ++k) {
      const double r = (static_cast<double>(rng() % 2001) - 1000.0) / 1000.0;
      const double y = 0.5 + 0.3 * std::sin(0.01 * k);
      const double v_ref = ControllerUpdate(c, &ref, r, y).v;
      const double v = model.StepReal(r, y);
      worst[index] = std::max(worst[index], std::abs(v - v_ref));
    }
    EXPECT_EQ(model.state_saturations(), 0) << NumericName(numeric);
    ++index;
  }
  EXPECT_LT(worst[0], 0.02 * 3.0);
  EXPECT_LT(worst[1], worst[0] * std::ldexp(1.0, -12));
  EXPECT_GT(worst[1], 0.0);  // it is quantized at all
}

// An integrator bounded from the verification runs can be wound up further
// than verified (open loop: y stuck at 0, r = 1, for 20000 samples); its store
// saturates, so the raw state rises monotonically to the word's maximum and
// stays there: it clamps, it never wraps around to a negative value.
TEST(FixedPointStep, MarginalIntegratorClampsInsteadOfWrapping) {
  const auto c = ObserverServoMarginal();
  const auto fx = DesignFixedPoint(c, TestRanges(), Numeric::kQ15, Eigen::Vector2d(0.0, 0.6));
  FixedPointStep model(fx);
  model.InitReal(0.0);
  int64_t previous = model.state()[1];
  for (int k = 0; k < 20000; ++k) {
    model.StepReal(1.0, 0.0);
    ASSERT_GE(model.state()[1], previous) << k;
    previous = model.state()[1];
  }
  EXPECT_EQ(previous, 32767);
  EXPECT_GT(model.state_saturations(), 0);
}

// Every coefficient of the float32 model is the float the emitted C stores.
// 0.1 and -0.3 are not floats; the floats nearest to them are 13421773 / 2^27
// and -10066330 / 2^25 (the exact binary32 roundings, computed outside C++ with
// Python's struct module). Dr and Dy are two adjacent doubles: an optimizer that
// folds their (double)(float) round trips as one vector operation into nothing
// (GCC 12 at -O2 does) leaves them at 0.1 and -0.3, and this fails.
TEST(Float32Coefficients, EveryCoefficientIsTheFloatTheCStores) {
  auto c = PiBackCalculation();
  c.Ac(0, 0) = 0.1;
  c.Br(0) = 0.1;
  c.By(0) = -0.3;
  c.Bv(0) = 0.1;
  c.Cc(0) = -0.3;
  c.init_per_y(0) = 0.1;
  c.Dr = 0.1;
  c.Dy = -0.3;
  const double tenth = 13421773.0 / 134217728.0;
  const double minus_three_tenths = -10066330.0 / 33554432.0;
  const auto f = Float32Coefficients(c);
  EXPECT_EQ(f.Dr, tenth);
  EXPECT_EQ(f.Dy, minus_three_tenths);
  EXPECT_EQ(f.Ac(0, 0), tenth);
  EXPECT_EQ(f.Br(0), tenth);
  EXPECT_EQ(f.By(0), minus_three_tenths);
  EXPECT_EQ(f.Bv(0), tenth);
  EXPECT_EQ(f.Cc(0), minus_three_tenths);
  EXPECT_EQ(f.init_per_y(0), tenth);
}

}  // namespace
}  // namespace qlcc::codegen
