#include "compiler/design/servo_design.h"

#include <cmath>

#include <gtest/gtest.h>

#include "compiler/design/pole_selection.h"
#include "compiler/design/sampled_closed_loop.h"
#include "compiler/lti/discretize.h"
#include "compiler/lti/eigenvalues.h"
#include "design_test_plants.h"

namespace qlcc::design {
namespace {

// Distance from `want` to the nearest entry of `have`, relative to |want|.
double NearestRelative(const Eigen::VectorXcd& have, std::complex<double> want) {
  double best = 1e300;
  for (Eigen::Index i = 0; i < have.size(); ++i) best = std::min(best, std::abs(have(i) - want));
  return best / std::abs(want);
}

ServoDesign MaglevServo(double scale) {
  const lti::StateSpace plant = lti::ToStateSpace(testing::MaglevMm());
  const DominantPair pair{0.7, 40.0, "test"};
  const Eigen::VectorXcd poles = SelectClosedLoopPoles(pair, scale, 4);
  const Eigen::VectorXcd obs = 4.0 * SelectClosedLoopPoles(pair, scale, 3);
  return DesignServo(plant, 0.0002, {-1.2, 10.8}, poles, obs);
}

// The eigenvalues of the whole sampled loop (plant + observer-based
// controller, unsaturated) are the placed poles and the observer poles
// (separation principle), each exp(s T) of the requested continuous pole.
TEST(ServoDesign, MaglevClosedLoopEigenvaluesAreTheRequestedDiscretePoles) {
  const ServoDesign d = MaglevServo(3.0);
  const Eigen::VectorXcd eig =
      lti::Eigenvalues(SampledClosedLoop(d.plant_zoh, d.controller, 1.0).A);
  ASSERT_EQ(eig.size(), 7);
  for (Eigen::Index i = 0; i < d.poles_s.size(); ++i) {
    EXPECT_LT(NearestRelative(eig, std::exp(d.poles_s(i) * 0.0002)), 1e-8) << i;
  }
  for (Eigen::Index i = 0; i < d.observer_poles_s.size(); ++i) {
    EXPECT_LT(NearestRelative(eig, std::exp(d.observer_poles_s(i) * 0.0002)), 1e-8) << i;
  }
}

// With a computation delay: the loop of the plant that receives each command
// one sample late (lti::WithOneSampleInputDelay) has the placed poles, the
// delay's own pole at z = 0 and the observer poles, and the controller's
// rest state is a fixed point of that loop.
TEST(ServoDesign, ComputationDelayIsPlacedWithThePlantThatSeesItLate) {
  const lti::StateSpace plant = lti::ToStateSpace(testing::MaglevMm());
  const DominantPair pair{0.7, 40.0, "test"};
  ServoOptions o;
  o.computation_delay = true;
  const double T = 0.0002;
  const ServoDesign d = DesignServo(plant, T, {-1.2, 10.8}, SelectClosedLoopPoles(pair, 3.0, 4),
                                    4.0 * SelectClosedLoopPoles(pair, 3.0, 3), o);
  const lti::DiscreteStateSpace late = lti::WithOneSampleInputDelay(lti::DiscretizeZoh(plant, T));
  const Eigen::VectorXcd eig = lti::Eigenvalues(SampledClosedLoop(late, d.controller, 1.0).A);
  ASSERT_EQ(eig.size(), 4 + 5);  // plant and delay, controller (xhat, u_prev, eta)
  for (Eigen::Index i = 0; i < d.poles_s.size(); ++i)
    EXPECT_LT(NearestRelative(eig, std::exp(d.poles_s(i) * T)), 1e-8) << i;
  for (Eigen::Index i = 0; i < d.observer_poles_s.size(); ++i)
    EXPECT_LT(NearestRelative(eig, std::exp(d.observer_poles_s(i) * T)), 1e-8) << i;
  double near_zero = 1e300;
  for (Eigen::Index i = 0; i < eig.size(); ++i) near_zero = std::min(near_zero, std::abs(eig(i)));
  EXPECT_LT(near_zero, 1e-6);
  // Rest at y0 = 1.5, r = y0: the plant at its rest state holding its rest input.
  const RestPoint rest = SampledRestPointPerUnitOutput(d.plant_zoh);
  Eigen::VectorXd xp(late.order());
  xp << 1.5 * rest.x, 1.5 * rest.u;
  ControllerState s = InitControllerState(d.controller, 1.5);
  const Eigen::VectorXd x0 = s.x;
  for (int k = 0; k < 50; ++k) {
    const ControllerStep step = ControllerUpdate(d.controller, &s, 1.5, (late.C * xp)(0));
    xp = late.A * xp + late.B.col(0) * step.v;
  }
  EXPECT_LT((s.x - x0).norm(), 1e-9 * (1.0 + x0.norm()));
}

// Bumpless start: at rest at y0 with r = y0 the loop state is a fixed point.
TEST(ServoDesign, InitialStateIsAnEquilibriumOfTheLoop) {
  const ServoDesign d = MaglevServo(2.0);
  const double y0 = 1.5;
  const RestPoint rest = SampledRestPointPerUnitOutput(d.plant_zoh);
  Eigen::VectorXd xp = rest.x * y0;
  ControllerState s = InitControllerState(d.controller, y0);
  const Eigen::VectorXd x0 = s.x;
  for (int k = 0; k < 50; ++k) {
    const double y = (d.plant_zoh.C * xp)(0);
    const ControllerStep step = ControllerUpdate(d.controller, &s, y0, y);
    EXPECT_NEAR(step.u, rest.u * y0, 1e-9);
    xp = d.plant_zoh.A * xp + d.plant_zoh.B.col(0) * step.v;
  }
  EXPECT_LT((s.x - x0).norm(), 1e-9 * (1.0 + x0.norm()));
  EXPECT_NEAR((d.plant_zoh.C * xp)(0), y0, 1e-9);
}

// Back-calculation: one sample in saturation pulls eta towards u = v with the
// factor exp(-T / T_t) on the excess (T_t = 1/|slowest pole|).
TEST(ServoDesign, AntiWindupGainMatchesTheTrackingTimeConstant) {
  const ServoDesign d = MaglevServo(2.0);
  double slowest = 1e300;
  for (Eigen::Index i = 0; i < d.poles_s.size(); ++i) slowest = std::min(slowest, std::abs(d.poles_s(i)));
  EXPECT_NEAR(d.k_aw * d.k_i, 1.0 - std::exp(-0.0002 * slowest), 1e-14);
}

// A plant with a free integrator, G = 10/(s (s + 10)): the rest input is 0.
TEST(ServoDesign, FreeIntegratorPlant) {
  const auto g = lti::MakeTransferFunction(Eigen::VectorXd::Constant(1, 10.0),
                                           (Eigen::VectorXd(3) << 1, 10, 0).finished());
  const lti::StateSpace plant = lti::ToStateSpace(g);
  const DominantPair pair{0.7, 3.0, "test"};
  const ServoDesign d = DesignServo(plant, 0.01, {-1, 1}, SelectClosedLoopPoles(pair, 1.0, 3),
                                    4.0 * SelectClosedLoopPoles(pair, 1.0, 2));
  const RestPoint rest = SampledRestPointPerUnitOutput(d.plant_zoh);
  EXPECT_NEAR(rest.u, 0.0, 1e-12);
  const Eigen::VectorXcd eig = lti::Eigenvalues(SampledClosedLoop(d.plant_zoh, d.controller, 1.0).A);
  for (Eigen::Index i = 0; i < d.poles_z.size(); ++i) {
    EXPECT_LT(NearestRelative(eig, d.poles_z(i)), 1e-8);
  }
}

}  // namespace
}  // namespace qlcc::design
