#include "compiler/controller/discrete_controller.h"

#include <gtest/gtest.h>

#include "tests/unit/static_gain_controller.h"

namespace qlcc::design {
namespace {

// A two-state realization with every term non-zero, so each coefficient of
// the documented update is exercised.
DiscreteController TwoStateController() {
  DiscreteController c;
  c.sample_time = 0.01;
  c.Ac.resize(2, 2);
  c.Ac << 0.9, 0.05, -0.02, 0.97;
  c.Br.resize(2);
  c.Br << 0.1, -0.3;
  c.By.resize(2);
  c.By << -0.2, 0.4;
  c.Bv.resize(2);
  c.Bv << 0.01, 0.02;
  c.Cc.resize(2);
  c.Cc << 1.5, -0.7;
  c.Dr = 2.0;
  c.Dy = -2.5;
  c.limits = {-1.0, 2.0};
  c.init_per_y.resize(2);
  c.init_per_y << 0.3, -0.1;
  return c;
}

TEST(DiscreteControllerTest, UpdateFollowsTheDocumentedArithmeticExactly) {
  const DiscreteController c = TwoStateController();
  ControllerState s;
  s.x.resize(2);
  s.x << 0.4, -0.25;
  const double r = 0.7, y = 0.2;
  // The header's order of operations written out by hand: results must be
  // bit-identical (this is what the emitted C does).
  const double u = ((0.0 + 1.5 * 0.4) + (-0.7) * (-0.25)) + 2.0 * r + (-2.5) * y;
  const double v = u;  // inside [-1, 2]
  const double x0 = ((((0.0 + 0.9 * 0.4) + 0.05 * (-0.25)) + 0.1 * r) + (-0.2) * y) + 0.01 * v;
  const double x1 = ((((0.0 + (-0.02) * 0.4) + 0.97 * (-0.25)) + (-0.3) * r) + 0.4 * y) + 0.02 * v;
  EXPECT_EQ(ControllerOutput(c, s, r, y), u);
  const ControllerStep step = ControllerUpdate(c, &s, r, y);
  EXPECT_EQ(step.u, u);
  EXPECT_EQ(step.v, v);
  EXPECT_EQ(s.x[0], x0);
  EXPECT_EQ(s.x[1], x1);
}

TEST(DiscreteControllerTest, SaturatedCommandDrivesTheState) {
  const DiscreteController c = TwoStateController();
  ControllerState s;
  s.x = Eigen::Vector2d(0.0, 0.0);
  // u = 2 r = 10 > 2: v = 2, and the state update uses v through Bv.
  const ControllerStep step = ControllerUpdate(c, &s, 5.0, 0.0);
  EXPECT_EQ(step.u, 10.0);
  EXPECT_EQ(step.v, 2.0);
  EXPECT_DOUBLE_EQ(s.x[0], 0.1 * 5.0 + 0.01 * 2.0);
  EXPECT_DOUBLE_EQ(s.x[1], -0.3 * 5.0 + 0.02 * 2.0);
  ControllerState s2;
  s2.x = Eigen::Vector2d(0.0, 0.0);
  EXPECT_EQ(ControllerUpdate(c, &s2, -5.0, 0.0).v, -1.0);  // lower limit
}

TEST(DiscreteControllerTest, SaturateClampsToTheLimits) {
  const Saturation sat{-0.5, 1.5};
  EXPECT_EQ(Saturate(sat, -3.0), -0.5);
  EXPECT_EQ(Saturate(sat, 0.25), 0.25);
  EXPECT_EQ(Saturate(sat, 7.0), 1.5);
}

TEST(DiscreteControllerTest, InitialisationIsInitPerYTimesY0) {
  const DiscreteController c = TwoStateController();
  const ControllerState s = InitControllerState(c, 2.0);
  ASSERT_EQ(s.x.size(), 2);
  EXPECT_EQ(s.x[0], 0.6);
  EXPECT_EQ(s.x[1], -0.2);
  DiscreteController no_init = c;
  no_init.init_per_y.resize(0);
  EXPECT_TRUE(InitControllerState(no_init, 2.0).x.isZero());
}

TEST(DiscreteControllerTest, BumplessStartOfAHandBuiltPi) {
  // Discrete PI, u = Kp (r - y) + Ki x, x+ = x + T (r - y), on a plant whose
  // rest at y0 needs u0 = y0 / P0 (P0 = 2): init_per_y = 1 / (Ki P0) gives
  // u = u0 at r = y0, and the state stays put (no bump).
  const double T = 0.1, kp = 0.8, ki = 1.5, p0 = 2.0;
  DiscreteController c = DiscretePi(kp, ki, T, {-10.0, 10.0});
  c.init_per_y = Eigen::VectorXd::Constant(1, 1.0 / (ki * p0));
  const double y0 = 3.0;
  ControllerState s = InitControllerState(c, y0);
  const double x0 = s.x[0];
  const ControllerStep step = ControllerUpdate(c, &s, y0, y0);
  EXPECT_NEAR(step.u, y0 / p0, 1e-15);
  EXPECT_EQ(s.x[0], x0);
}

}  // namespace
}  // namespace qlcc::design
