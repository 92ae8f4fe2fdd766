#include "compiler/qlc/trackable_domain.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "compiler/lti/non_finite.h"
#include "compiler/lti/numerical_error.h"
#include "compiler/lti/polynomial.h"

namespace qlcc::qlc {
namespace {

lti::DcGain Dc(std::initializer_list<double> num, std::initializer_list<double> den) {
  lti::Polynomial n(static_cast<Eigen::Index>(num.size())), d(static_cast<Eigen::Index>(den.size()));
  Eigen::Index i = 0;
  for (double c : num) n(i++) = c;
  i = 0;
  for (double c : den) d(i++) = c;
  return lti::ComputeDcGain(lti::MakeTransferFunction(n, d));
}

lti::DcGain Integral() { return lti::DcGain{true, 1.0, 1}; }

TEST(ControllerExistence, ReproducesTheSeedValuesOfSection3) {
  // qlc-theory.md section 3: G_P = 1/(s^2+0.4s+1), P0 = 1, e_ss* = 1 %:
  // hi = 5 -> 5/0.99 = 5.0505, hi = 0.5 -> 0.50505.
  const lti::DcGain p = Dc({1}, {1, 0.4, 1});
  Existence five = CheckControllerExistence(p, {-5, 5}, 5.0, -5.0, {0.01});
  EXPECT_NEAR(five.max_step, 5.0 / 0.99, 1e-12);
  EXPECT_NEAR(five.max_step, 5.05, 5e-3);
  EXPECT_TRUE(five.exists);
  Existence half = CheckControllerExistence(p, {-0.5, 0.5}, 1.0, -1.0, {0.01});
  EXPECT_NEAR(half.max_step, 0.505, 5e-4);
  EXPECT_FALSE(half.exists);
  EXPECT_EQ(half.violated, "both");
  // G_P = 116/((s^2+20s+116)(0.02s+1)), P0 = 1, e_ss* = 2.5 %, hi = 1.5 -> 1.538.
  const lti::DcGain p2 = Dc({116}, {0.02, 1.4, 22.32, 116});
  Existence x = CheckControllerExistence(p2, {-1.5, 1.5}, 1.0, -1.0, {0.025});
  EXPECT_NEAR(x.max_step, 1.5 / 0.975, 1e-12);
  EXPECT_NEAR(x.max_step, 1.538, 5e-4);
  EXPECT_TRUE(x.exists);
}

TEST(ControllerExistence, MaglevSeedUnitStepIsInfeasible) {
  // Section 8: P0 = -3473.12 / -208362.7 = 0.016669 m/V, largest step 18 P0 = 0.300 m.
  const lti::DcGain p = Dc({-3473.12}, {1, 212.615, -980, -208362.7});
  const double p0 = 3473.12 / 208362.7;
  EXPECT_NEAR(p.value, p0, 1e-15);
  Existence x = CheckControllerExistence(p, {-18, 18}, 1.0, -1.0);
  EXPECT_FALSE(x.exists);
  EXPECT_NEAR(x.max_step, 18 * p0, 1e-12);
  EXPECT_NEAR(x.max_step, 0.300, 5e-4);
  EXPECT_NEAR(x.min_step, -18 * p0, 1e-12);
}

TEST(ControllerExistence, NegativeDcGainAndAsymmetricLimitsSwapTheBounds) {
  // P0 = -2, limits [-1, 3]: reachable outputs -2 [-1, 3] = [-6, 2].
  const lti::DcGain p = Dc({-2}, {1, 1});
  Existence x = CheckControllerExistence(p, {-1, 3}, 2.0, -6.0);
  EXPECT_EQ(x.reachable_min, -6);
  EXPECT_EQ(x.reachable_max, 2);
  EXPECT_TRUE(x.exists);  // both on the boundary (<=, as in the theory)
  Existence y = CheckControllerExistence(p, {-1, 3}, 2.5, -1.0, {0.1});
  EXPECT_NEAR(y.max_step, 2 / 0.9, 1e-12);
  EXPECT_NEAR(y.min_step, -6 / 0.9, 1e-12);
  EXPECT_FALSE(y.exists);
  EXPECT_EQ(y.violated, "max");
  Existence z = CheckControllerExistence(p, {-1, 3}, 1.0, -7.0);
  EXPECT_EQ(z.violated, "min");
}

TEST(ControllerExistence, IntegratingPlantAlwaysAndDcZeroNever) {
  // 10/(s(s+10)): P0 = inf, any step.
  Existence x = CheckControllerExistence(Dc({10}, {1, 10, 0}), {-0.2, 1.8}, 1e6, -1e6, {0.01});
  EXPECT_TRUE(x.exists);
  EXPECT_EQ(x.max_step, kInf);
  EXPECT_EQ(x.min_step, -kInf);
  // s/(s+1): P0 = 0 holds no constant output.
  Existence z = CheckControllerExistence(Dc({1, 0}, {1, 1}), {-1, 1}, 1e-3, -1e-3);
  EXPECT_FALSE(z.exists);
  EXPECT_EQ(z.max_step, 0);
  EXPECT_FALSE(std::signbit(z.max_step));  // +0, not -0 (prints as "0")
  EXPECT_FALSE(std::signbit(z.reachable_min));
}

TEST(ControllerExistence, RejectsAnErrorOutsideTheUnitInterval) {
  EXPECT_THROW(CheckControllerExistence(Dc({1}, {1, 1}), {-1, 1}, 1, -1, {1.0}), NumericalError);
}

TEST(TrackableDomain, MatchesTheSection3Inequality) {
  // C0 = inf (no controller): P0 [lo, hi] = 0.016669 [-18, 18].
  const lti::DcGain p = Dc({-3473.12}, {1, 212.615, -980, -208362.7});
  const double p0 = 3473.12 / 208362.7;
  TrackableDomain d = ComputeTrackableDomain(p, Integral(), {-18, 18});
  EXPECT_NEAR(d.min, -18 * p0, 1e-12);
  EXPECT_NEAR(d.max, 18 * p0, 1e-12);
  EXPECT_NEAR(d.steady_gain, p0, 1e-15);
  // Finite C0 = 4: (1/4 + P0) [lo, hi]; a negative 1/C0 + P0 swaps them.
  TrackableDomain f = ComputeTrackableDomain(Dc({1}, {1, 1}), Dc({4}, {1}), {-1, 2});
  EXPECT_DOUBLE_EQ(f.min, -1.25);
  EXPECT_DOUBLE_EQ(f.max, 2.5);
  TrackableDomain n = ComputeTrackableDomain(Dc({-2}, {1, 1}), Dc({1}, {1}), {-1, 2});
  EXPECT_DOUBLE_EQ(n.min, -2);  // (1 - 2) * 2
  EXPECT_DOUBLE_EQ(n.max, 1);   // (1 - 2) * -1
  // Property: at r0 inside the domain, u_ss = r0 / (1/C0 + P0) is inside the limits.
  for (double r0 : {n.min * 0.999, 0.0, n.max * 0.999}) {
    const double u = r0 / n.steady_gain;
    EXPECT_GT(u, -1);
    EXPECT_LT(u, 2);
  }
  // An integrating plant: unbounded.
  TrackableDomain i = ComputeTrackableDomain(Dc({10}, {1, 10, 0}), Dc({5}, {1}), {-1, 1});
  EXPECT_EQ(i.min, -kInf);
  EXPECT_EQ(i.max, kInf);
}

}  // namespace
}  // namespace qlcc::qlc
