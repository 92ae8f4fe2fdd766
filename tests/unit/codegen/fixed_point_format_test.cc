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

// q15: each coefficient keeps W-1 significant bits (unless it is tiny): the
// relative quantization error is at most 2^-(W-2).
TEST(FixedPointFormat, CoefficientErrorWithinHalfAnUlpOfItsFormat) {
  const auto fx = DesignFixedPoint(AdrcFirstOrder(), TestRanges(), Numeric::kQ15, std::nullopt);
  EXPECT_FALSE(fx.aligned);
  EXPECT_LE(fx.max_coefficient_error, std::ldexp(1.0, -14));
  const auto fx31 = DesignFixedPoint(AdrcFirstOrder(), TestRanges(), Numeric::kQ31, std::nullopt);
  const auto q = QuantizedCoefficients(fx31, AdrcFirstOrder());
  EXPECT_LT((q.Ac - AdrcFirstOrder().Ac).cwiseAbs().maxCoeff(), 1e-8);
}

// q31: every coefficient is aligned to its row (f_c = f_acc - f_s, no
// shift), each within half a step of that format, and the largest term of a
// row (|c| times its operand's full scale) keeps at least W - 1 - log2(2
// terms) significant bits: the overflow guard of the worst sum is all the
// alignment costs it.
TEST(FixedPointFormat, Q31RowsAreAlignedDotProducts) {
  for (const auto& make : {PiBackCalculation, AdrcFirstOrder, ObserverServoMarginal}) {
    const DiscreteController c = make();
    std::optional<Eigen::VectorXd> peaks;
    if (c.order() > 0) peaks = Eigen::VectorXd::Constant(c.order(), 3.0);
    const auto fx = DesignFixedPoint(c, TestRanges(), Numeric::kQ31, peaks);
    ASSERT_TRUE(fx.aligned);
    auto check = [&](const FixedRow& row) {
      double largest = 0.0;
      for (const auto& t : row.terms) {
        EXPECT_EQ(t.shift, 0);
        EXPECT_EQ(t.frac_bits, row.acc_frac_bits - fx.operand_frac_bits(t.operand));
        EXPECT_LE(std::abs(std::ldexp(static_cast<double>(t.raw), -t.frac_bits) - t.value),
                  std::ldexp(0.5, -t.frac_bits));
        EXPECT_LE(std::abs(t.raw), (int64_t{1} << 31) - 1);
        largest = std::max(largest, std::abs(static_cast<double>(t.raw)));
      }
      if (!row.terms.empty()) {
        const double bits = std::log2(2.0 * static_cast<double>(row.terms.size()));
        EXPECT_GE(largest, std::ldexp(1.0, 30 - static_cast<int>(std::ceil(bits)))) << row.terms.size();
      }
    };
    check(fx.u_row);
    for (const auto& r : fx.state_rows) check(r);
    for (const auto& r : fx.init_rows) check(r);
  }
}

// FixedRow::ErrorBound holds: on random raw operands (the extremes of the
// word among them), the accumulator the runtime computes (qlcc_mac_*, exact
// 128-bit sums here) differs from the exact sum of the real coefficients
// (the dropped ones included) times the operands' values by at most the
// bound, in q15 (shifted
// products) and q31 (aligned). In q31 the bound is only the coefficients'
// errors times the operands' full scale, which extreme operands of the
// right signs reach: the worst seen is within a factor of 4 of it. (In q15
// a product's rounding may never occur, e.g. for a power-of-two
// coefficient, so the bound can be loose there.)
TEST(FixedPointFormat, RowErrorBoundHoldsAndIsNearlyReached) {
  for (Numeric numeric : {Numeric::kQ15, Numeric::kQ31}) {
    for (const auto& make : {PiBackCalculation, AdrcFirstOrder}) {
      const DiscreteController c = make();
      const auto fx = DesignFixedPoint(c, TestRanges(), numeric, std::nullopt);
      std::vector<int> frac;
      for (int k = 0; k < fx.order + 3; ++k) frac.push_back(fx.operand_frac_bits(k));
      const int64_t word_max = (int64_t{1} << (fx.word_bits - 1)) - 1;
      std::mt19937_64 rng(11);
      std::vector<const FixedRow*> rows{&fx.u_row};
      for (const auto& r : fx.state_rows) rows.push_back(&r);
      for (const FixedRow* row : rows) {
        const double bound = row->ErrorBound(fx.word_bits, frac);
        double worst = 0.0;
        for (int trial = 0; trial < 4000; ++trial) {
          std::vector<int64_t> s(static_cast<size_t>(fx.order) + 3);
          for (auto& v : s) {
            const uint64_t pick = rng() % 4;
            v = pick == 0   ? word_max
                : pick == 1 ? -word_max - 1
                            : static_cast<int64_t>(rng() % (2 * word_max + 1)) - word_max;
          }
          // Worst-case signs for the coefficients' errors in half the trials.
          if (trial % 2 == 0) {
            for (const auto& t : row->terms) {
              const double e = std::ldexp(static_cast<double>(t.raw), -t.frac_bits) - t.value;
              s[static_cast<size_t>(t.operand)] = e > 0 ? word_max : -word_max - 1;
            }
            for (const auto& t : row->dropped)
              s[static_cast<size_t>(t.operand)] = t.value < 0 ? word_max : -word_max - 1;
          }
          __int128 acc = 0;
          long double exact = 0.0L;
          auto add_exact = [&](const FixedTerm& t) {
            exact += static_cast<long double>(t.value) *
                     std::ldexp(static_cast<long double>(s[static_cast<size_t>(t.operand)]),
                                -frac[static_cast<size_t>(t.operand)]);
          };
          for (const auto& t : row->terms) {
            const __int128 p = static_cast<__int128>(t.raw) * s[static_cast<size_t>(t.operand)];
            // The runtime's rounding: (p + 2^(sh-1)) >> sh, floor shift.
            acc += t.shift == 0 ? p : (p + (static_cast<__int128>(1) << (t.shift - 1))) >> t.shift;
            add_exact(t);
          }
          // The real row has the dropped coefficients too.
          for (const auto& t : row->dropped) add_exact(t);
          const long double got = std::ldexp(static_cast<long double>(acc), -row->acc_frac_bits);
          worst = std::max(worst, static_cast<double>(std::abs(got - exact)));
        }
        // long double carries 64 bits: its own rounding is far below the bound.
        EXPECT_LE(worst, bound * (1.0 + 1e-6)) << NumericName(numeric);
        if (fx.aligned && bound > 0.0) {
          EXPECT_GE(worst, bound / 4.0) << NumericName(numeric);
        }
      }
    }
  }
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
