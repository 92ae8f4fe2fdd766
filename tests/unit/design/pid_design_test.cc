#include "compiler/design/pid_design.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "compiler/design/design_controller.h"
#include "compiler/lti/numerical_error.h"
#include "compiler/verify/verify_design.h"
#include "design_test_plants.h"

namespace qlcc::design {
namespace {

// The PID law written out as its difference equations (the form a firmware
// engineer writes by hand), a second implementation of pid_design.h's:
// proportional on b r - y, derivative of -y through the filter by the
// backward difference, integral by forward Euler with back-calculation from
// the saturated command.
struct HandWrittenPid {
  PidGains g;
  double T;
  Saturation limits;
  double xi = 0.0, d = 0.0, y_prev = 0.0;
  double Step(double r, double y) {
    const double kp = g.sign * g.kp;
    const double tf = g.td / g.n;
    d = tf / (tf + T) * d - kp * g.td / (tf + T) * (y - y_prev);
    const double u = kp * (g.b * r - y) + xi + d;
    const double v = std::clamp(u, limits.min, limits.max);
    xi += kp / g.ti * T * (r - y) + T / g.tt * (v - u);
    y_prev = y;
    return v;
  }
};

TEST(RealizePid, MatchesTheHandWrittenDifferenceEquations) {
  PidGains g;
  g.sign = -1.0;
  g.kp = 0.8;
  g.ti = 0.04;
  g.td = 0.014;
  g.b = 0.3;
  g.tt = PidTrackingTime(g.ti, g.td, 2e-4);
  const double T = 2e-4;
  const Saturation limits{-1.2, 10.8};
  const DiscreteController c = RealizePid(g, T, limits, 0.0);
  ControllerState state = InitControllerState(c, 0.0);
  HandWrittenPid hand{g, T, limits};
  // A reference step and a measurement that wanders, large enough to
  // saturate the command in both directions.
  for (int k = 0; k < 2000; ++k) {
    const double r = k < 50 ? 0.0 : 2.0;
    const double y = 1.5 * std::sin(0.01 * k) + 0.2 * std::cos(0.37 * k);
    const double expected = hand.Step(r, y);
    const ControllerStep got = ControllerUpdate(c, &state, r, y);
    ASSERT_NEAR(got.v, expected, 1e-12 * (1.0 + std::abs(expected))) << "sample " << k;
  }
}

// At rest at y0 with r = y0 the controller holds the plant's rest input
// u_rest y0, and its state does not move (a bumpless start).
TEST(RealizePid, BumplessStartHoldsTheRestInput) {
  PidGains g;
  g.kp = 2.0;
  g.ti = 0.5;
  g.td = 0.05;
  g.b = 0.6;
  g.tt = PidTrackingTime(g.ti, g.td, 0.01);
  const double rest_u_per_y = 0.25, y0 = 3.0;
  const DiscreteController c = RealizePid(g, 0.01, {-10, 10}, rest_u_per_y);
  ControllerState state = InitControllerState(c, y0);
  const Eigen::VectorXd x0 = state.x;
  for (int k = 0; k < 5; ++k) {
    const ControllerStep s = ControllerUpdate(c, &state, y0, y0);
    EXPECT_NEAR(s.u, rest_u_per_y * y0, 1e-12);
  }
  EXPECT_LT((state.x - x0).norm(), 1e-12);
}

// The maglev (open-loop unstable, a stabilizing gain of the sign opposite
// to its static gain): the tuned PID meets every spec inside the limits in
// the simulated saturated loop.
TEST(DesignPid, MaglevMeetsTheSpecsInsideTheLimits) {
  const DesignResult r = DesignController(testing::MaglevProblem(Architecture::kPid));
  ASSERT_TRUE(r.feasible) << r.reason;
  ASSERT_TRUE(r.pid() != nullptr);
  EXPECT_EQ(r.pid()->gains.sign, -1.0);
  for (const verify::StepRun& run : r.verification->runs) {
    EXPECT_LE(run.response.settling_time_s, 0.15);
    EXPECT_LE(run.response.overshoot_pct, 5.0);
    EXPECT_EQ(run.effort.saturated_fraction, 0.0);
  }
}

// "No controller exists" is said from the existence bound alone
// (qlc-theory.md section 3): the steady state of a step r0 needs the input
// r0 / P0, beyond the limits. A brute-force sweep of the PID (both signs,
// kp over three decades, Ti over two, with and without derivative, b 0 and
// 1) on the saturated sampled loop finds no design that meets the specs
// there, while the design stage says proven infeasible. The two suite cases:
// 1/(s+1) with a step of 2 and |u| <= 1 (needs u = 2), 1/(s-1) with a step of
// 4 and |u| <= 3 (needs u = -4).
TEST(ProvenInfeasible, NoPidOfABruteForceSweepMeetsBeyondTheBound) {
  struct Case {
    lti::TransferFunction plant;
    Saturation limits;
    double step;
  };
  const std::vector<Case> cases = {
      {lti::MakeTransferFunction(Eigen::VectorXd::Constant(1, 1.0), (Eigen::VectorXd(2) << 1, 1).finished()),
       {-1, 1},
       2.0},
      {lti::MakeTransferFunction(Eigen::VectorXd::Constant(1, 1.0), (Eigen::VectorXd(2) << 1, -1).finished()),
       {-3, 3},
       4.0}};
  for (const Case& c : cases) {
    const Problem p = testing::MakeProblem(c.plant, c.limits, c.step, 5.0, 2.0, 0.01, Architecture::kPid);
    const DesignResult d = DesignController(p);
    EXPECT_EQ(d.failure, DesignFailureCode::kInfeasible) << d.reason;
    verify::VerifyOptions o;
    o.require_unsaturated = false;  // any PID, saturating or not
    o.keep_trajectories = false;
    o.duration_s = 20.0;
    int stable = 0;
    for (double sign : {1.0, -1.0})
      for (double kp = 0.1; kp <= 100.0; kp *= 2.0)
        for (double ti = 0.1; ti <= 10.0; ti *= 2.0)
          for (double td : {0.0, 0.1})
            for (double b : {0.0, 1.0}) {
              PidGains g;
              g.sign = sign;
              g.kp = kp;
              g.ti = ti;
              g.td = td;
              g.b = b;
              g.tt = PidTrackingTime(ti, td, 0.01);
              const DiscreteController pid = RealizePid(g, 0.01, c.limits, 1.0 / p.plant_dc.value);
              verify::Verification v;
              try {
                v = verify::VerifyDesign(p.plant_ss, pid, {c.step}, p.spec.specs, o);
              } catch (const NumericalError&) {
                continue;  // a diverging loop meets nothing
              }
              if (v.sampled_loop.stable) ++stable;
              EXPECT_FALSE(v.meets_specs) << "sign " << sign << " kp " << kp << " ti " << ti << " td " << td;
            }
    EXPECT_GT(stable, 10);  // the sweep reaches stable loops: their failure is the bound's
  }
}

}  // namespace
}  // namespace qlcc::design
