// Tests of the nonlinear plant simulator (the maglev of qlc-theory.md
// section 8) against the linear ZOH simulation of its linearization, and of
// the bisection for the largest passing step.
#include "compiler/verify/nonlinear_plant_simulator.h"

#include <cmath>
#include <iostream>
#include <stdexcept>

#include <gtest/gtest.h>

#include "compiler/lti/dense_decompositions.h"
#include "compiler/lti/numerical_error.h"
#include "compiler/verify/largest_passing_step.h"
#include "compiler/verify/plant_simulator.h"

namespace qlcc::verify {
namespace {

NonlinearPlantSpec Maglev(double output_scale) {
  NonlinearPlantSpec spec;
  spec.states = {"h", "w", "i"};
  spec.input = "v";
  spec.output = "h";
  spec.output_scale = output_scale;
  spec.parameters = {{"m", 0.00564}, {"R", 60.0}, {"L", 0.2822}, {"kL", 2.7636 * 0.02}, {"g", 9.8}};
  spec.equations = {"w", "g - kL*(i/h)^2/m", "(v - R*i)/L"};
  spec.operating_point = {{"h", 0.02}};
  spec.equations_keyed_by_state = true;
  return spec;
}

Linearization Linearize(double output_scale) {
  LinearizationResult result = LinearizeNonlinearPlant(Maglev(output_scale));
  if (!result.linearization) throw std::runtime_error("the maglev did not linearize");
  return *result.linearization;
}

// State feedback u = -K dx placing the continuous poles at `poles`
// (Ackermann's formula; the linearized maglev is controllable).
Eigen::RowVectorXd Ackermann(const lti::StateSpace& sys, const std::vector<double>& poles) {
  const int n = sys.order();
  Eigen::MatrixXd ctrb(n, n), phi = Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd power = Eigen::MatrixXd::Identity(n, n);
  for (int k = 0; k < n; ++k) {
    ctrb.col(k) = power * sys.B;
    power = sys.A * power;
  }
  for (double p : poles) phi = phi * (sys.A - p * Eigen::MatrixXd::Identity(n, n));
  Eigen::RowVectorXd last = Eigen::RowVectorXd::Zero(n);
  last(n - 1) = 1.0;
  return last * lti::LuInverse(ctrb) * phi;
}

TEST(NonlinearPlantSimulator, RestsAtTheOperatingPoint) {
  NonlinearPlantSimulator plant(Linearize(1000.0));
  EXPECT_EQ(plant.Output(), 0.0);
  for (int k = 0; k < 100; ++k) plant.Advance(0.0, 2e-4);
  // The equilibrium is unstable (pole +31.3), so only the tiny residual of
  // the Newton solve drives it; after 20 ms it is still far below a micrometre.
  EXPECT_LT(std::abs(plant.Output()), 1e-6);
  EXPECT_NEAR(plant.time(), 0.02, 1e-15);
}

// The maglev's equilibrium at gap h in closed form: w = 0, kL (i/h)^2 = m g
// gives i = h sqrt(m g / kL), and (v - R i) / L = 0 gives v = R i. The rest
// state at output y (mm from the 20 mm operating point) is that at
// h = 0.02 + y / 1000, held by v - v0 (the deviation input); it stays at rest.
TEST(NonlinearPlantSimulator, RestsAtAnotherOutputAtTheClosedFormEquilibrium) {
  NonlinearPlantSimulator sim(Linearize(1000.0));
  const double m = 0.00564, R = 60.0, kL = 2.7636 * 0.02, g = 9.8;
  const double v0 = R * 0.02 * std::sqrt(m * g / kL);
  for (double y : {-5.0, 5.0, 1.2}) {
    SCOPED_TRACE(y);
    ASSERT_TRUE(sim.ResetToOutput(y));
    const double h = 0.02 + y / 1000.0;
    const double i = h * std::sqrt(m * g / kL);
    EXPECT_NEAR(sim.state()(0), h, 1e-12);
    EXPECT_NEAR(sim.state()(1), 0.0, 1e-12);
    EXPECT_NEAR(sim.state()(2), i, 1e-12);
    EXPECT_NEAR(sim.RestInput(), R * i - v0, 1e-10);
    EXPECT_NEAR(sim.Output(), y, 1e-9);
    for (int k = 0; k < 100; ++k) sim.Advance(sim.RestInput(), 1e-4);
    EXPECT_NEAR(sim.Output(), y, 1e-7);
  }
  sim.Reset();
  EXPECT_EQ(sim.RestInput(), 0.0);
}

// Open loop, tiny ZOH input: the nonlinear and the linear (exact ZOH) runs
// agree, and their difference shrinks like the square of the input (the
// linearization error is second order): an independent check of A, B, C.
TEST(NonlinearPlantSimulator, MatchesLinearZohForTinyInputs) {
  const Linearization lin = Linearize(1000.0);
  const double T = 2e-4;
  double mismatch[2] = {0.0, 0.0};
  double peak[2] = {0.0, 0.0};
  for (int run = 0; run < 2; ++run) {
    const double amplitude = run == 0 ? 1e-3 : 2e-3;  // volts
    NonlinearPlantSimulator nonlinear(lin);
    LinearPlantSimulator linear(lin.model);
    for (int k = 0; k < 250; ++k) {  // 50 ms: the unstable mode grows e^1.6
      const double u = amplitude * std::sin(0.05 * k);
      nonlinear.Advance(u, T);
      linear.Advance(u, T);
      mismatch[run] = std::max(mismatch[run], std::abs(nonlinear.Output() - linear.Output()));
      peak[run] = std::max(peak[run], std::abs(linear.Output()));
    }
  }
  EXPECT_GT(peak[0], 1e-4);                    // the input did move the ball (mm)
  EXPECT_LT(mismatch[0], 1e-3 * peak[0]);      // 0.1 % agreement
  EXPECT_NEAR(mismatch[1] / mismatch[0], 4.0, 0.4);  // quadratic in the amplitude
  // Sign: more voltage, more current, the ball rises and the gap shrinks.
  NonlinearPlantSimulator plant(lin);
  for (int k = 0; k < 50; ++k) plant.Advance(0.01, T);
  EXPECT_LT(plant.Output(), 0.0);
}

// Closed loop by state feedback at 5 kHz: 1 s (5000 samples) of the
// nonlinear maglev with a 1 mm reference step and the driver's saturation
// v in [0, 12] V (u in [-1.2, 10.8]). Tracks the step (final value from the
// nonlinear equilibrium: no integral action, so near but not at 1 mm) and
// takes few integrator steps (its speed is a benchmark matter, not a timed test).
TEST(NonlinearPlantSimulator, ClosedLoopSecondTracksWithFewSteps) {
  const Linearization lin = Linearize(1000.0);
  const Eigen::RowVectorXd K = Ackermann(lin.model, {-60.0, -70.0, -250.0});
  const Eigen::MatrixXd Acl = lin.model.A - lin.model.B * K;
  const double dc = (-lin.model.C * lti::LuInverse(Acl) * lin.model.B)(0, 0);
  const double kr = 1.0 / dc;
  const double T = 2e-4, step_mm = 1.0;
  NonlinearPlantSimulator plant(lin);
  double y = 0.0;
  for (int k = 0; k < 5000; ++k) {
    const Eigen::VectorXd dx = plant.state() - lin.operating_point.x;
    const double u = std::clamp(kr * step_mm - (K * dx)(0), -1.2, 10.8);
    plant.Advance(u, T);
    y = plant.Output();
  }
  EXPECT_NEAR(y, step_mm, 0.05 * step_mm);
  // The integrator takes about one step per sample at this rate.
  EXPECT_LT(plant.stats().accepted, 3 * 5000);
}

// The ball hits the magnet (h -> 0) under a large constant voltage: the
// simulation throws NumericalError instead of returning garbage.
TEST(NonlinearPlantSimulator, LeavingTheDomainThrows) {
  NonlinearPlantSimulator plant(Linearize(1.0));
  EXPECT_THROW(
      {
        for (int k = 0; k < 20000; ++k) plant.Advance(10.8, 2e-4);
      },
      NumericalError);
}

TEST(NonlinearPlantSimulator, OutputDependingOnInputIsRejected) {
  NonlinearPlantSpec spec = Maglev(1.0);
  spec.output = "h + 0*v + v/1000";
  LinearizationResult result = LinearizeNonlinearPlant(spec);
  ASSERT_TRUE(result.linearization.has_value());
  EXPECT_THROW(NonlinearPlantSimulator{*result.linearization}, NumericalError);
}

// --- largest passing step on the nonlinear loop ------------------------

// The real use: the largest reference step (mm) for which the saturated
// nonlinear state-feedback loop stays within 1 % (of the step) of the
// response of the linearized loop, i.e. where the linear design can be
// trusted. The threshold found is checked by direct runs on both sides.
// (Measured: about +1.22 mm and -1.34 mm.)
TEST(LargestPassingStep, NonlinearMaglevLoop) {
  const Linearization lin = Linearize(1000.0);
  const Eigen::RowVectorXd K = Ackermann(lin.model, {-60.0, -70.0, -250.0});
  const Eigen::MatrixXd Acl = lin.model.A - lin.model.B * K;
  const double kr = 1.0 / (-lin.model.C * lti::LuInverse(Acl) * lin.model.B)(0, 0);
  const int samples = 1000;  // 0.2 s at 5 kHz
  // The linear loop's response to a 1 mm step (it scales with the step).
  std::vector<double> linear_mm;
  {
    LinearPlantSimulator plant(lin.model);
    for (int k = 0; k < samples; ++k) {
      plant.Advance(kr - (K * plant.state())(0), 2e-4);
      linear_mm.push_back(plant.Output());
    }
  }
  const auto deviation = [&](double step_mm) {
    NonlinearPlantSimulator plant(lin);
    double worst = 0.0;
    for (int k = 0; k < samples; ++k) {
      const Eigen::VectorXd dx = plant.state() - lin.operating_point.x;
      plant.Advance(std::clamp(kr * step_mm - (K * dx)(0), -1.2, 10.8), 2e-4);
      worst = std::max(worst, std::abs(plant.Output() - step_mm * linear_mm[k]));
    }
    return worst / std::abs(step_mm);
  };
  const auto passes = [&](double step_mm) { return deviation(step_mm) <= 0.01; };
  const StepLimits limits = FindStepLimits(passes, 19.0, -19.0, {.tolerance = 0.01});
  std::cout << "largest steps: +" << limits.positive.largest_passing << " mm, " << limits.negative.largest_passing
            << " mm (" << limits.positive.evaluations + limits.negative.evaluations << " runs)\n";
  for (const LargestStepResult* r : {&limits.positive, &limits.negative}) {
    ASSERT_TRUE(r->converged);
    ASSERT_FALSE(r->smallest_fails);
    ASSERT_FALSE(r->largest_passes);
    EXPECT_TRUE(passes(r->largest_passing));
    EXPECT_FALSE(passes(r->smallest_failing));
  }
  // Inside the range both ways (neither end decided it).
  EXPECT_GT(limits.positive.largest_passing, 0.1);
  EXPECT_LT(limits.negative.largest_passing, -0.1);
}

}  // namespace
}  // namespace qlcc::verify
