// Tests of the adaptive Dormand-Prince 5(4) integrator against closed forms.
#include "compiler/verify/runge_kutta.h"

#include <cmath>

#include <gtest/gtest.h>

#include "compiler/lti/numerical_error.h"

namespace qlcc::verify {
namespace {

// x' = -lambda x: x(t) = x0 exp(-lambda t).
TEST(DormandPrince45, ExponentialDecayMatchesClosedForm) {
  const double lambda = 3.0;
  const OdeFunction f = [&](double, const Eigen::VectorXd& x, Eigen::VectorXd& dx) { dx = -lambda * x; };
  DormandPrince45 rk({.relative_tolerance = 1e-10, .absolute_tolerance = 1e-14});
  Eigen::VectorXd x = Eigen::VectorXd::Constant(1, 2.0);
  rk.Integrate(f, 0.0, 2.0, &x);
  const double exact = 2.0 * std::exp(-lambda * 2.0);
  EXPECT_NEAR(x(0), exact, 1e-9 * exact);
  EXPECT_GT(rk.stats().accepted, 5);  // really adaptive stepping, not one step
  // FSAL: 6 evaluations per attempted step, plus the first derivative and the
  // starting-step estimate.
  EXPECT_EQ(rk.stats().evaluations, 6 * (rk.stats().accepted + rk.stats().rejected) + 2);
}

// x'' = -w^2 x: x = cos(w t), and the energy (v^2 + w^2 x^2)/2 is constant.
TEST(DormandPrince45, HarmonicOscillatorKeepsEnergyAndPhase) {
  const double w = 2.0 * M_PI * 5.0;
  const OdeFunction f = [&](double, const Eigen::VectorXd& x, Eigen::VectorXd& dx) {
    dx(0) = x(1);
    dx(1) = -w * w * x(0);
  };
  DormandPrince45 rk({.relative_tolerance = 1e-10, .absolute_tolerance = 1e-12});
  Eigen::VectorXd x(2);
  x << 1.0, 0.0;
  const double energy0 = 0.5 * w * w;
  const double t_end = 2.0;  // 10 periods
  rk.Integrate(f, 0.0, t_end, &x);
  const double energy = 0.5 * (x(1) * x(1) + w * w * x(0) * x(0));
  EXPECT_NEAR(energy / energy0, 1.0, 1e-7);
  EXPECT_NEAR(x(0), std::cos(w * t_end), 1e-7);
  EXPECT_NEAR(x(1), -w * std::sin(w * t_end), 1e-7 * w);
}

// Tighter tolerances give smaller global errors (error control works), at
// the price of more steps; the error stays within a modest multiple of the
// tolerance.
TEST(DormandPrince45, TighterToleranceGivesSmallerError) {
  const double w = 3.0;
  const OdeFunction f = [&](double, const Eigen::VectorXd& x, Eigen::VectorXd& dx) {
    dx(0) = x(1);
    dx(1) = -w * w * x(0);
  };
  double previous_error = 1.0;
  long previous_steps = 0;
  for (double tol : {1e-4, 1e-6, 1e-8, 1e-10}) {
    DormandPrince45 rk({.relative_tolerance = tol, .absolute_tolerance = tol});
    Eigen::VectorXd x(2);
    x << 1.0, 0.0;
    rk.Integrate(f, 0.0, 3.0, &x);
    const double error = std::hypot(x(0) - std::cos(w * 3.0), (x(1) + w * std::sin(w * 3.0)) / w);
    EXPECT_LT(error, previous_error / 10) << "tolerance " << tol;
    EXPECT_LT(error, 100 * tol) << "tolerance " << tol;
    EXPECT_GT(rk.stats().accepted, previous_steps);
    previous_error = error;
    previous_steps = rk.stats().accepted;
  }
}

// Integrating interval by interval (as under ZOH) lands exactly on each end
// and agrees with one long call.
TEST(DormandPrince45, PiecewiseCallsAgreeWithOneCall) {
  const OdeFunction f = [](double t, const Eigen::VectorXd& x, Eigen::VectorXd& dx) {
    dx(0) = -x(0) + std::sin(t);
  };
  RungeKuttaOptions options{.relative_tolerance = 1e-11, .absolute_tolerance = 1e-13};
  DormandPrince45 one(options), many(options);
  Eigen::VectorXd a = Eigen::VectorXd::Constant(1, 1.0), b = a;
  one.Integrate(f, 0.0, 1.0, &a);
  for (int k = 0; k < 1000; ++k) many.Integrate(f, k * 1e-3, (k + 1) * 1e-3, &b);
  // Closed form of x' = -x + sin t, x(0) = 1: x = 1.5 e^-t + (sin t - cos t)/2.
  const double exact = 1.5 * std::exp(-1.0) + 0.5 * (std::sin(1.0) - std::cos(1.0));
  EXPECT_NEAR(a(0), exact, 1e-10);
  EXPECT_NEAR(b(0), exact, 1e-10);
  // The step size carried over: about one step per millisecond interval.
  EXPECT_LE(many.stats().accepted, 1100);
}

// x' = x^2, x(0) = 1 blows up at t = 1: the step size underflows and the
// call throws, leaving x unchanged.
TEST(DormandPrince45, SingularityThrows) {
  const OdeFunction f = [](double, const Eigen::VectorXd& x, Eigen::VectorXd& dx) { dx = x.cwiseProduct(x); };
  DormandPrince45 rk;
  Eigen::VectorXd x = Eigen::VectorXd::Constant(1, 1.0);
  EXPECT_THROW(rk.Integrate(f, 0.0, 2.0, &x), NumericalError);
  EXPECT_EQ(x(0), 1.0);
  // Before the blow-up it is accurate: x(0.5) = 1 / (1 - 0.5).
  DormandPrince45 fine({.relative_tolerance = 1e-10, .absolute_tolerance = 1e-12});
  fine.Integrate(f, 0.0, 0.5, &x);
  EXPECT_NEAR(x(0), 2.0, 1e-9);
}

}  // namespace
}  // namespace qlcc::verify
