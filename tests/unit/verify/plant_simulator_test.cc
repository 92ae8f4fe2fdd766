#include "compiler/verify/plant_simulator.h"

#include <cmath>

#include <gtest/gtest.h>

#include "compiler/lti/numerical_error.h"

namespace qlcc::verify {
namespace {

lti::StateSpace FirstOrderLag(double a, double b) {
  // y' = -a y + b u.
  lti::StateSpace p;
  p.A = Eigen::MatrixXd::Constant(1, 1, -a);
  p.B = Eigen::MatrixXd::Constant(1, 1, b);
  p.C = Eigen::MatrixXd::Constant(1, 1, 1.0);
  p.D = Eigen::MatrixXd::Zero(1, 1);
  return p;
}

TEST(LinearPlantSimulatorTest, FirstOrderLagMatchesClosedFormAtTheSamples) {
  // With u held at u_k over [t_k, t_k + dt]: y(t_k + dt) = e^{-a dt} y_k +
  // (b / a)(1 - e^{-a dt}) u_k, the exact solution of the ODE.
  const double a = 3.0, b = 2.0;
  LinearPlantSimulator sim(FirstOrderLag(a, b));
  EXPECT_EQ(sim.Output(), 0.0);
  double y = 0.0;
  const double steps[] = {0.1, 0.1, 0.025, 0.3, 0.1, 0.025};
  const double inputs[] = {1.0, -0.5, 2.0, 0.0, 0.7, -1.5};
  for (int k = 0; k < 6; ++k) {
    const double dt = steps[k], u = inputs[k];
    sim.Advance(u, dt);
    y = std::exp(-a * dt) * y + b / a * (1.0 - std::exp(-a * dt)) * u;
    EXPECT_NEAR(sim.Output(), y, 1e-14) << "k = " << k;
  }
  sim.Reset();
  EXPECT_EQ(sim.Output(), 0.0);
}

TEST(LinearPlantSimulatorTest, DoubleIntegratorIsExactForHeldInputs) {
  // y'' = u: over dt with u held, y += v dt + u dt^2 / 2, v += u dt (no
  // Euler error however long the step).
  lti::StateSpace p;
  p.A = Eigen::MatrixXd::Zero(2, 2);
  p.A(0, 1) = 1.0;
  p.B = Eigen::MatrixXd::Zero(2, 1);
  p.B(1, 0) = 1.0;
  p.C = Eigen::MatrixXd::Zero(1, 2);
  p.C(0, 0) = 1.0;
  p.D = Eigen::MatrixXd::Zero(1, 1);
  LinearPlantSimulator sim(p);
  double y = 0.0, v = 0.0;
  for (int k = 0; k < 20; ++k) {
    const double u = std::sin(0.3 * k), dt = 0.5;
    sim.Advance(u, dt);
    y += v * dt + 0.5 * u * dt * dt;
    v += u * dt;
    EXPECT_NEAR(sim.Output(), y, 1e-12 * (1.0 + std::abs(y)));
  }
}

TEST(LinearPlantSimulatorTest, FeedthroughIsRejected) {
  lti::StateSpace p = FirstOrderLag(1.0, 1.0);
  p.D(0, 0) = 0.5;
  EXPECT_THROW(LinearPlantSimulator{p}, NumericalError);
}

}  // namespace
}  // namespace qlcc::verify
