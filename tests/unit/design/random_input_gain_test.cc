// The quasilinear prediction of the loop under sensor noise and a random
// load (design/random_input_gain.h) against closed forms and against the
// verification's own simulation of the saturated loop (a second
// implementation: verify/loop_simulation.h with the same inputs).
#include "compiler/design/random_input_gain.h"

#include <cmath>

#include <gtest/gtest.h>

#include "compiler/verify/verify_design.h"
#include "tests/unit/static_gain_controller.h"

namespace qlcc::design {
namespace {

lti::StateSpace Integrator() {
  lti::StateSpace g;
  g.A = Eigen::MatrixXd::Zero(1, 1);
  g.B = Eigen::MatrixXd::Ones(1, 1);
  g.C = Eigen::MatrixXd::Ones(1, 1);
  g.D = Eigen::MatrixXd::Zero(1, 1);
  return g;
}

lti::StateSpace FirstOrder(double a) {  // 1 / (s + a)
  lti::StateSpace g = Integrator();
  g.A(0, 0) = -a;
  return g;
}

// Integrator plant, u = -K (y + n), white n: x+ = (1 - K T) x - K T n, so
// var x = (K T sigma)^2 / (1 - (1 - K T)^2) and sigma_u^2 = K^2 (var x + sigma^2).
TEST(RandomInputGain, WhiteSensorNoiseThroughAStaticGainIsTheClosedForm) {
  const double K = 20.0, T = 0.01, sigma = 0.05;
  const DiscreteController c = StaticGain(K, T, {-100.0, 100.0});
  RandomInputs in;
  in.noise = SensorNoise{sigma, std::nullopt};
  const RandomInputSolution s = RandomInputStatistics(Integrator(), c, in, 1.0, {});
  const double a = 1.0 - K * T;
  const double var_x = std::pow(K * T * sigma, 2) / (1.0 - a * a);
  EXPECT_NEAR(s.sigma_y, std::sqrt(var_x), 1e-12 * std::sqrt(var_x));
  EXPECT_NEAR(s.sigma_u, K * std::sqrt(var_x + sigma * sigma), 1e-12 * K * sigma);
  // At the quasilinear gain N the loop gain is N K.
  const RandomInputSolution h = RandomInputStatistics(Integrator(), c, in, 0.5, {});
  const double ah = 1.0 - 0.5 * K * T;
  const double var_xh = std::pow(0.5 * K * T * sigma, 2) / (1.0 - ah * ah);
  EXPECT_NEAR(h.sigma_y, std::sqrt(var_xh), 1e-12 * std::sqrt(var_xh));
}

// The linear row's saturated fraction is the Gaussian tail of u outside the
// limits: for the integrator loop above with limits +-1, at rest (target 0),
// 2 Q(1 / sigma_u) = erfc(1 / (sigma_u sqrt 2)), sigma_u from the closed form.
// When the unsaturated loop diverges (1 / (s - 1) under u = -0.5 y, the
// closed-loop pole at s = +0.5), u leaves the limits for good: the fraction
// is 1 (u is outside the limits at almost every sample).
TEST(RandomInputGain, LinearSaturatedFractionIsTheGaussianTailAndOneWhenTheLoopDiverges) {
  const double K = 20.0, T = 0.01, sigma = 0.05;
  RandomInputs in;
  in.noise = SensorNoise{sigma, std::nullopt};
  const RandomInputPrediction p =
      PredictRandomInputs(Integrator(), lti::DcGain{true, 0.0, 1}, StaticGain(K, T, {-1.0, 1.0}), in, 0.0);
  const double a = 1.0 - K * T;
  const double sigma_u = K * std::sqrt(std::pow(K * T * sigma, 2) / (1.0 - a * a) + sigma * sigma);
  ASSERT_NEAR(p.linear.sigma_u, sigma_u, 1e-12 * sigma_u);
  const double tail = std::erfc(1.0 / (sigma_u * std::sqrt(2.0)));
  EXPECT_NEAR(p.linear.saturated_fraction, tail, 1e-12);
  EXPECT_GT(tail, 0.3);  // the limits bind: the case is not trivially 0

  const RandomInputPrediction diverging =
      PredictRandomInputs(FirstOrder(-1.0), lti::DcGain{false, -1.0, 0}, StaticGain(0.5, T, {-1.0, 1.0}), in, 0.0);
  EXPECT_FALSE(std::isfinite(diverging.linear.sigma_u));
  EXPECT_EQ(diverging.linear.saturated_fraction, 1.0);
}

// The same loop with the command applied one sample late: w holds the last
// command, x+ = x + T w, w+ = -K (x + n), a second-order recursion whose
// covariance of (x, w) solves P = F P F' + G G' sigma^2, F = [1, T; -K, 0],
// G = [0; -K].
TEST(RandomInputGain, TheComputationDelayAddsTheHeldCommandAsAState) {
  const double K = 10.0, T = 0.01, sigma = 0.05;
  const DiscreteController c = StaticGain(K, T, {-100.0, 100.0});
  RandomInputs in;
  in.noise = SensorNoise{sigma, std::nullopt};
  RandomInputOptions o;
  o.computation_delay = 1;
  const RandomInputSolution s = RandomInputStatistics(Integrator(), c, in, 1.0, o);
  // Fixed-point iteration of P = F P F' + G G' sigma^2 (F is stable: |eig| < 1).
  Eigen::Matrix2d F;
  F << 1.0, T, -K, 0.0;
  Eigen::Vector2d G(0.0, -K);
  Eigen::Matrix2d P = Eigen::Matrix2d::Zero();
  for (int i = 0; i < 200000; ++i) P = F * P * F.transpose() + sigma * sigma * G * G.transpose();
  EXPECT_NEAR(s.sigma_y, std::sqrt(P(0, 0)), 1e-9 * std::sqrt(P(0, 0)));
  // u = -K (x + n): var = K^2 (P00 + sigma^2).
  EXPECT_NEAR(s.sigma_u, K * std::sqrt(P(0, 0) + sigma * sigma), 1e-9 * K * sigma);
}

verify::Verification Simulate(const lti::StateSpace& plant, const DiscreteController& c, const RandomInputs& in,
                              double level, int delay, long samples) {
  verify::VerifyOptions o;
  o.require_unsaturated = false;
  o.keep_trajectories = false;
  o.simulation.computation_delay = delay;
  o.sampled_loop.computation_delay = delay;
  o.random_inputs = in;
  o.random_levels = {level};
  o.random_samples = samples;
  return verify::VerifyDesign(plant, c, {0.1}, PerformanceSpecs{}, o);
}

// Without saturation the prediction is exact, so it must agree with a long
// simulation of the same loop within the simulation's 95 % half-width (plus
// 1 %: the half-width is itself estimated). Every input path at once:
// white or coloured sensor noise, a coloured random load with a mean, the delay.
TEST(RandomInputGain, UnsaturatedPredictionAgreesWithTheSimulatedLoop) {
  const lti::StateSpace g = FirstOrder(2.0);
  const DiscreteController c = DiscretePi(4.0, 20.0, 0.01, {-50.0, 50.0});
  RandomInputs in;
  for (int variant : {0, 1, 2}) {
    SCOPED_TRACE(variant);
    // 0: no delay, 1: the delay, 2: the delay with coloured sensor noise.
    in.noise = SensorNoise{0.02, variant == 2 ? std::optional<double>(30.0) : std::nullopt};
    in.load = RandomSignal{0.5, 0.3, 20.0};
    const int delay = std::min(variant, 1);
    RandomInputOptions ro;
    ro.computation_delay = delay;
    const RandomInputPrediction p = PredictRandomInputs(g, lti::DcGain{false, 0.5, 0}, c, in, 0.4, ro);
    const verify::Verification v = Simulate(g, c, in, 0.4, delay, 200000);
    ASSERT_EQ(v.random_runs.size(), 1u);
    const verify::RandomRun& r = v.random_runs[0];
    EXPECT_NEAR(p.principal.sigma_u, r.sigma_u.mean, r.sigma_u.half_width_95 + 0.01 * r.sigma_u.mean);
    EXPECT_NEAR(p.principal.sigma_y, r.sigma_y.mean, r.sigma_y.half_width_95 + 0.01 * r.sigma_y.mean);
    // The mean input holds the level against the load's mean: 0.4 / 0.5 - 0.3.
    EXPECT_NEAR(p.principal.mu_u, 0.5, 1e-9);
    EXPECT_NEAR(r.mu_u.mean, 0.5, r.mu_u.half_width_95 + 0.01);
    EXPECT_GT(p.principal.N, 1.0 - 1e-9);
    EXPECT_EQ(r.saturated_fraction, 0.0);
    // The report's histogram holds every sample of the statistics.
    ASSERT_EQ(r.u_histogram_edges.size(), r.u_histogram_counts.size() + 1);
    std::int64_t counted = 0;
    for (std::int64_t c : r.u_histogram_counts) counted += c;
    EXPECT_EQ(counted, r.samples);
  }
}

// Noise-driven saturation: white sensor noise through the PI's proportional
// gain makes u nearly Gaussian, the case stochastic linearization is made
// for. Over limits that keep u inside them 91 % down to 62 % of the time,
// symmetric at rest and asymmetric at a level that needs a mean input of 1,
// the predicted N and sigma_u agree with the simulated loop to 0.02 and to
// 2 % plus the simulation's half-width (measured: within 0.003 and 0.3 %;
// qlc-theory.md section 9 states the accuracy). The prediction must also
// differ from the unsaturated loop's sigma_u where the saturation is heavy,
// as the simulation does: the PI winds up.
TEST(RandomInputGain, NoiseDrivenSaturationAgreesWithTheSimulatedLoop) {
  const lti::StateSpace g = FirstOrder(2.0);
  struct Case {
    Saturation limits;
    double level;
  };
  for (const Case& k :
       {Case{{-1.5, 1.5}, 0.0}, Case{{-1.0, 1.0}, 0.0}, Case{{-0.8, 0.8}, 0.0}, Case{{-1.0, 2.2}, 0.5}}) {
    SCOPED_TRACE(::testing::Message() << "limits [" << k.limits.min << ", " << k.limits.max << "], level " << k.level);
    const DiscreteController c = DiscretePi(4.0, 20.0, 0.01, k.limits);
    RandomInputs in;
    in.noise = SensorNoise{0.2, std::nullopt};
    in.load = RandomSignal{0.5, 0.0, 20.0};
    const RandomInputPrediction p = PredictRandomInputs(g, lti::DcGain{false, 0.5, 0}, c, in, k.level, {});
    const verify::Verification v = Simulate(g, c, in, k.level, 0, 100000);
    const verify::RandomRun& r = v.random_runs[0];
    ASSERT_EQ(p.solutions.size(), 1u);
    EXPECT_LT(p.principal.N, 0.95);
    EXPECT_NEAR(p.principal.N, r.N_effective, 0.02);
    EXPECT_NEAR(p.principal.sigma_u, r.sigma_u.mean, r.sigma_u.half_width_95 + 0.02 * r.sigma_u.mean);
    EXPECT_NEAR(p.principal.sigma_y, r.sigma_y.mean, r.sigma_y.half_width_95 + 0.02 * r.sigma_y.mean);
    EXPECT_NEAR(p.principal.mu_u, r.mu_u.mean, r.mu_u.half_width_95 + 0.02);
    if (p.principal.N < 0.7) {
      EXPECT_GT(p.principal.sigma_u, 1.04 * p.linear.sigma_u);
    }
  }
}

}  // namespace
}  // namespace qlcc::design
