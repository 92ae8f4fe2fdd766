#include "compiler/qlc/load_hold.h"

#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "tests/unit/transfer_function_literal.h"

namespace qlcc::qlc {
namespace {

lti::DcGain Dc(std::vector<double> num, std::vector<double> den) { return lti::ComputeDcGain(Tf(num, den)); }

// G = 2 / (s + 1), limits [-1, 1]: with the load d the outputs the actuator
// can hold are 2 [-1 + d, 1 + d]; the level must be within `band` of them.
TEST(LoadHold, PositiveDcGainHoldsTheShiftedInterval) {
  const lti::DcGain p = Dc({2}, {1, 1});
  const Saturation sat{-1.0, 1.0};
  EXPECT_TRUE(CheckLoadHold(p, sat, 0.0, 0.5, 0.0).exists);
  // 2 (1 + 0.2) = 2.4: the level 2.5 is 0.1 beyond it.
  EXPECT_FALSE(CheckLoadHold(p, sat, 2.5, 0.2, 0.05).exists);
  EXPECT_TRUE(CheckLoadHold(p, sat, 2.5, 0.2, 0.1).exists);
  // The mean inputs: (2.5 -+ 0.05) / 2 - 0.2.
  const LoadHold h = CheckLoadHold(p, sat, 2.5, 0.2, 0.05);
  EXPECT_DOUBLE_EQ(h.needed_min, 2.45 / 2 - 0.2);
  EXPECT_DOUBLE_EQ(h.needed_max, 2.55 / 2 - 0.2);
  // A load larger than the actuator's authority of its sign.
  EXPECT_FALSE(CheckLoadHold(p, sat, 0.0, 1.5, 0.01).exists);
  EXPECT_FALSE(CheckLoadHold(p, sat, 0.0, -1.5, 0.01).exists);
}

// The maglev linearization (qlc-theory.md section 8) in millimetres and volts:
// P0 = 3473120 / 208362.7 mm/V, limits [-1.2, 10.8] V around 1.2 V. A load of
// +1.2 V needs v = -1.2 V at rest (the coil switched off): held exactly only
// with a band, and beyond the limit at y = -2 mm.
TEST(LoadHold, MaglevDownwardAuthorityIsTheRestInput) {
  const lti::DcGain p = Dc({-3473120}, {1, 212.615, -980, -208362.7});
  const double p0 = 3473120 / 208362.7;
  const Saturation sat{-1.2, 10.8};
  EXPECT_TRUE(CheckLoadHold(p, sat, 0.0, 1.2, 0.04).exists);
  const LoadHold h = CheckLoadHold(p, sat, -2.0, 1.2, 0.04);
  EXPECT_FALSE(h.exists);
  EXPECT_NEAR(h.needed_max, -1.96 / p0 - 1.2, 1e-12);
  EXPECT_TRUE(CheckLoadHold(p, sat, -2.0, 1.0, 0.04).exists);
}

TEST(LoadHold, NegativeFreeIntegratorAndZeroDcGains) {
  // P0 = -2: the interval is ordered.
  const LoadHold negative = CheckLoadHold(Dc({-2}, {1, 1}), {-1.0, 3.0}, 1.0, 0.0, 0.1);
  EXPECT_DOUBLE_EQ(negative.needed_min, -0.55);
  EXPECT_DOUBLE_EQ(negative.needed_max, -0.45);
  EXPECT_TRUE(negative.exists);
  // A free integrator holds any level with v = -d.
  const lti::DcGain integrator = Dc({1}, {1, 0});
  EXPECT_TRUE(integrator.infinite);
  EXPECT_TRUE(CheckLoadHold(integrator, {-1.0, 1.0}, 100.0, 0.9, 0.0).exists);
  EXPECT_FALSE(CheckLoadHold(integrator, {-1.0, 1.0}, 0.0, 1.1, 0.0).exists);
  // A zero at s = 0 holds y = 0 whatever the input.
  const lti::DcGain zero = Dc({1, 0}, {1, 2, 1});
  EXPECT_TRUE(CheckLoadHold(zero, {-1.0, 1.0}, 0.01, 5.0, 0.02).exists);
  EXPECT_FALSE(CheckLoadHold(zero, {-1.0, 1.0}, 0.05, 0.0, 0.02).exists);
}

}  // namespace
}  // namespace qlcc::qlc
