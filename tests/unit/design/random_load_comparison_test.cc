// The comparison run under the step and the random load
// (design/random_load_comparison.h) on a first-order plant b / (s + a) with
// hand-written controllers, wide limits: a linear loop.
#include "compiler/design/random_load_comparison.h"

#include <cmath>

#include <gtest/gtest.h>

#include "compiler/verify/loop_simulation.h"
#include "compiler/verify/plant_simulator.h"
#include "compiler/verify/step_metrics.h"
#include "design_test_plants.h"
#include "tests/unit/static_gain_controller.h"

namespace qlcc::design {
namespace {

constexpr double kA = 1.0, kB = 2.0, kT = 0.01, kStep = 0.5;

Problem FirstOrderWithLoad(double load_sigma) {
  Problem p = testing::MakeProblem(
      lti::MakeTransferFunction(Eigen::VectorXd::Constant(1, kB), (Eigen::VectorXd(2) << 1, kA).finished()),
      {-100.0, 100.0}, kStep, 50.0, 0.5, kT, Architecture::kPid);
  p.spec.disturbance = RandomSignal{load_sigma, 0.0, 20.0};
  return p;
}

TEST(RandomLoadComparison, NeedsAStepAndARandomLoad) {
  Problem p = FirstOrderWithLoad(0.1);
  ASSERT_TRUE(RandomLoadComparisonScenario(p));
  EXPECT_EQ(RandomLoadComparisonScenario(p)->step, kStep);
  EXPECT_EQ(RandomLoadComparisonScenario(p)->window_start_s, 0.5 * RandomLoadComparisonScenario(p)->duration_s);
  p.spec.disturbance.reset();
  EXPECT_FALSE(RandomLoadComparisonScenario(p));
  EXPECT_FALSE(MeasureUnderRandomLoad(p, StaticGain(1.0, kT, p.spec.saturation)));
}

// A static gain k leaves the error r a / (a + k b) at rest (the closed loop
// a + k b, settled long before the window): with a load of negligible size,
// the rms of y - r over the window is that error, sigma_u about 0, and the
// step figures are those of the load-free run.
TEST(RandomLoadComparison, StaticGainErrorInClosedForm) {
  const Problem p = FirstOrderWithLoad(1e-12);
  const double k = 3.0;
  const DiscreteController c = StaticGain(k, kT, p.spec.saturation);
  const std::optional<RandomLoadRun> run = MeasureUnderRandomLoad(p, c);
  ASSERT_TRUE(run && run->stable);
  // The sampled loop's own rest: x = phi x + g k (r - x), x = g k r / (1 - phi + g k).
  const double phi = std::exp(-kA * kT), g = kB / kA * (1.0 - phi);
  const double rest_error = kStep * (1.0 - phi) / (1.0 - phi + g * k);
  EXPECT_NEAR(rest_error, kStep * kA / (kA + k * kB), 1e-12);  // the ZOH keeps the DC gain
  EXPECT_NEAR(run->deviation_rms, rest_error, 1e-9);
  EXPECT_LT(run->sigma_u, 1e-9);
  EXPECT_NEAR(run->max_abs_u, k * kStep, 1e-9);  // the first sample: u = k r
  EXPECT_EQ(run->saturated_fraction, 0.0);
  verify::LinearPlantSimulator plant(p.plant_ss);
  verify::LoopScenario scenario;
  scenario.reference_step = kStep;
  scenario.duration_s = RandomLoadComparisonScenario(p)->duration_s;
  const verify::LoopTrajectory tr = verify::SimulateSampledLoop(plant, c, scenario);
  const verify::StepResponseMetrics m = verify::ComputeStepResponseMetrics(tr.t_fine, tr.y_fine, tr.y0, kStep);
  EXPECT_NEAR(run->overshoot_pct, m.overshoot_pct, 1e-6);
  EXPECT_NEAR(run->rise_time_s, m.rise_time_s, 1e-9);
}

// In a linear loop the response to the load adds to the step's, and scales
// with the load: the same realization at twice the sigma moves y and u from
// the load-free run by exactly twice as much, at every sample.
TEST(RandomLoadComparison, TheSameRealizationScaledInALinearLoop) {
  const DiscreteController pi = DiscretePi(1.0, 2.0, kT, {-100.0, 100.0});
  const std::optional<RandomLoadRun> none = MeasureUnderRandomLoad(FirstOrderWithLoad(1e-300), pi);
  const std::optional<RandomLoadRun> one = MeasureUnderRandomLoad(FirstOrderWithLoad(0.2), pi);
  const std::optional<RandomLoadRun> two = MeasureUnderRandomLoad(FirstOrderWithLoad(0.4), pi);
  ASSERT_TRUE(none && one && two && one->stable && two->stable);
  ASSERT_EQ(one->y.size(), two->y.size());
  double largest = 0.0;
  for (std::size_t k = 0; k < one->y.size(); ++k) {
    const double d1 = one->y[k] - none->y[k], d2 = two->y[k] - none->y[k];
    largest = std::max(largest, std::abs(d1));
    EXPECT_NEAR(d2, 2.0 * d1, 1e-9) << k;
    EXPECT_NEAR(two->u[k] - none->u[k], 2.0 * (one->u[k] - none->u[k]), 1e-9) << k;
  }
  EXPECT_GT(largest, 1e-2);  // the load does move y
  EXPECT_GT(two->deviation_rms, one->deviation_rms);
  // Deterministic: the same spec gives the same run.
  const std::optional<RandomLoadRun> again = MeasureUnderRandomLoad(FirstOrderWithLoad(0.2), pi);
  EXPECT_EQ(again->y, one->y);
}

}  // namespace
}  // namespace qlcc::design
