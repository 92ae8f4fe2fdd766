#include "compiler/verify/verify_design.h"

#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "compiler/qlc/load_hold.h"
#include "compiler/verify/hold_analysis.h"
#include "compiler/verify/loop_simulation.h"
#include "compiler/verify/recovery_limits.h"
#include "compiler/verify/sampled_loop_analysis.h"
#include "tests/unit/first_order_plant.h"
#include "tests/unit/static_gain_controller.h"

namespace qlcc::verify {
namespace {

// Plant b / (s + a) and a discrete PI written by hand:
//   u_k = Ki x_k + Kp (r_k - y_k),  x_{k+1} = x_k + T (r_k - y_k).
constexpr double kA = 1.0, kB = 2.0, kT = 0.1, kKp = 1.0, kKi = 2.0;

lti::StateSpace FirstOrderPlant() { return FirstOrderStateSpace(kA, kB); }

DiscreteController HandPi(Saturation limits) { return DiscretePi(kKp, kKi, kT, limits); }

TEST(LoopSimulationTest, MatchesAHandSimulationOfThePiLoop) {
  const Saturation limits{-1.0, 1.0};
  LinearPlantSimulator plant(FirstOrderPlant());
  LoopScenario sc;
  sc.reference_step = 1.5;  // u_0 = Kp 1.5 > 1: the hand loop saturates too
  sc.duration_s = 8.0;
  LoopSimulationOptions opt;
  opt.sub_steps = 10;
  const LoopTrajectory tr = SimulateSampledLoop(plant, HandPi(limits), sc, opt);
  ASSERT_EQ(tr.t.size(), 80u);
  ASSERT_EQ(tr.y_fine.size(), 801u);
  // Hand simulation: exact sub-steps of the lag with the input held.
  const double dt = kT / 10, phi = std::exp(-kA * dt), g = kB / kA * (1.0 - phi);
  double y = 0.0, x = 0.0;
  for (int k = 0; k < 80; ++k) {
    const double e = 1.5 - y;
    const double u = kKi * x + kKp * e;
    const double v = std::min(std::max(u, -1.0), 1.0);
    x = x + kT * e;
    EXPECT_NEAR(tr.y[k], y, 1e-12) << k;
    EXPECT_NEAR(tr.u[k], u, 1e-12) << k;
    EXPECT_EQ(tr.v[k], std::min(std::max(tr.u[k], -1.0), 1.0));
    for (int j = 0; j < 10; ++j) {
      y = phi * y + g * v;
      EXPECT_NEAR(tr.y_fine[k * 10 + j + 1], y, 1e-12);
    }
  }
  EXPECT_GT(tr.u[0], 1.0);  // it did saturate
}

// A computation delay of one sample against a hand simulation: the plant
// holds the previous command (0, its rest input, over the first sample).
TEST(LoopSimulationTest, ComputationDelayAppliesEachCommandOneSampleLate) {
  const Saturation limits{-1.0, 1.0};
  LinearPlantSimulator plant(FirstOrderPlant());
  LoopScenario sc;
  sc.reference_step = 0.8;
  sc.duration_s = 6.0;
  LoopSimulationOptions opt;
  opt.sub_steps = 1;
  opt.computation_delay = 1;
  const LoopTrajectory tr = SimulateSampledLoop(plant, HandPi(limits), sc, opt);
  const double phi = std::exp(-kA * kT), g = kB / kA * (1.0 - phi);
  double y = 0.0, x = 0.0, held = 0.0;
  for (int k = 0; k < 60; ++k) {
    const double e = 0.8 - y;
    const double u = kKi * x + kKp * e;
    x += kT * e;
    EXPECT_NEAR(tr.y[k], y, 1e-12) << k;
    EXPECT_NEAR(tr.u[k], u, 1e-12) << k;
    y = phi * y + g * held;
    held = std::min(std::max(u, -1.0), 1.0);
  }
  // Without the delay the same loop is another trajectory.
  opt.computation_delay = 0;
  const LoopTrajectory at_once = SimulateSampledLoop(plant, HandPi(limits), sc, opt);
  EXPECT_GT(std::abs(at_once.y[5] - tr.y[5]), 1e-3);
}

// A bumpless start at rest away from the origin with the delay: the plant
// holds its rest input (RestInput, from ResetToOutput) until the first
// command acts, so the loop stays exactly at rest.
TEST(LoopSimulationTest, ComputationDelayStartsFromTheRestInput) {
  LinearPlantSimulator plant(FirstOrderPlant());
  LoopScenario sc;
  sc.rest_output = 0.6;
  sc.duration_s = 3.0;
  LoopSimulationOptions opt;
  opt.computation_delay = 1;
  DiscreteController pi = HandPi({-1.0, 1.0});
  // At rest at y: u = kA / kB y, held by the integrator x = u / kKi.
  pi.init_per_y = Eigen::VectorXd::Constant(1, kA / kB / kKi);
  const LoopTrajectory tr = SimulateSampledLoop(plant, pi, sc, opt);
  EXPECT_DOUBLE_EQ(plant.RestInput(), kA / kB * 0.6);
  for (double y : tr.y_fine) EXPECT_NEAR(y, 0.6, 1e-12);
}

// The delay z^-1 has unit gain and phase -w T: the gain crossover stays, and
// the phase margin drops by exactly w_c T (in degrees); the closed loop has
// one more pole.
TEST(SampledLoopAnalysisTest, ComputationDelayTakesWcTFromThePhaseMargin) {
  const DiscreteController c = HandPi({-1.0, 1.0});
  const SampledLoopAnalysis a = AnalyzeSampledLoop(FirstOrderPlant(), c);
  SampledLoopOptions o;
  o.computation_delay = 1;
  const SampledLoopAnalysis d = AnalyzeSampledLoop(FirstOrderPlant(), c, o);
  ASSERT_TRUE(std::isfinite(a.gain_crossover_rad_s));
  EXPECT_NEAR(d.gain_crossover_rad_s, a.gain_crossover_rad_s, 1e-9 * a.gain_crossover_rad_s);
  EXPECT_NEAR(d.phase_margin_deg, a.phase_margin_deg - a.gain_crossover_rad_s * kT * 180.0 / std::numbers::pi, 1e-6);
  EXPECT_EQ(d.closed_loop_poles.size(), a.closed_loop_poles.size() + 1);
}

TEST(SampledLoopAnalysisTest, PiLoopPolesAndPhaseMarginFromTheZTransferFunction) {
  const DiscreteController c = HandPi({-1.0, 1.0});
  const SampledLoopAnalysis a = AnalyzeSampledLoop(FirstOrderPlant(), c);
  // (z - 1)(z - phi) + g (Kp (z - 1) + Ki T) = 0, P(z) = g / (z - phi),
  // C(z) = Kp + Ki T / (z - 1), phi = e^{-a T}, g = (b / a)(1 - phi).
  const double phi = std::exp(-kA * kT), g = kB / kA * (1.0 - phi);
  const double b1 = -(1.0 + phi) + g * kKp, b0 = phi - g * kKp + g * kKi * kT;
  const std::complex<double> disc = std::sqrt(std::complex<double>(b1 * b1 - 4.0 * b0));
  const std::complex<double> z1 = 0.5 * (-b1 + disc), z2 = 0.5 * (-b1 - disc);
  ASSERT_EQ(a.closed_loop_poles.size(), 2);
  EXPECT_NEAR(a.max_pole_modulus, std::max(std::abs(z1), std::abs(z2)), 1e-12);
  EXPECT_TRUE(a.stable);
  // Phase margin: dense scan of |C P| = 1 on the unit circle, in the test.
  auto L = [&](double w) {
    const std::complex<double> z = std::polar(1.0, w * kT);
    return (kKp + kKi * kT / (z - 1.0)) * g / (z - phi);
  };
  double wc = 0.0;
  for (double w = 1e-3; w < std::numbers::pi / kT; w += 1e-5) {
    if (std::abs(L(w)) < 1.0) {
      wc = w;
      break;
    }
  }
  ASSERT_GT(wc, 0.0);
  const double pm = 180.0 + std::arg(L(wc)) * 180.0 / std::numbers::pi;
  EXPECT_NEAR(a.gain_crossover_rad_s, wc, 2e-5);
  EXPECT_NEAR(a.phase_margin_deg, pm, 1e-2);
  EXPECT_NEAR(std::abs(SampledLoopGain(FirstOrderPlant(), c, 1.3) - L(1.3)), 0.0, 1e-12);
}

TEST(SampledLoopAnalysisTest, ProportionalLoopGainMarginAtNyquist) {
  // L(z) = K g / (z - phi): its phase reaches -180 deg only at z = -1, where
  // |L| = K g / (1 + phi), so GM = (1 + phi) / (K g); the closed-loop pole is
  // z = phi - K g, unstable exactly when K g > 1 + phi.
  const double T = 0.2, phi = std::exp(-kA * T), g = kB / kA * (1.0 - phi);
  for (double k : {1.0, 3.0, 8.0}) {
    const SampledLoopAnalysis a = AnalyzeSampledLoop(FirstOrderPlant(), StaticGain(k, T, {-1, 1}));
    EXPECT_NEAR(a.max_pole_modulus, std::abs(phi - k * g), 1e-12) << k;
    EXPECT_EQ(a.stable, k * g < 1.0 + phi) << k;
    const double gm_db = 20.0 * std::log10((1.0 + phi) / (k * g));
    if (gm_db > 0.0) {
      EXPECT_NEAR(a.gain_margin_db, gm_db, 1e-9) << k;
      EXPECT_NEAR(a.phase_crossover_rad_s, std::numbers::pi / T, 1e-9);
    } else {
      EXPECT_TRUE(std::isinf(a.gain_margin_db));
      EXPECT_NEAR(a.lower_gain_margin_db, gm_db, 1e-9) << k;
    }
  }
}

TEST(VerifyDesignTest, UnsaturatedPiLoopMeetsLooseSpecs) {
  PerformanceSpecs specs;
  specs.overshoot_pct = 50.0;
  specs.settling_time_s = 10.0;
  specs.steady_state_error = 0.01;
  const Verification v =
      VerifyDesign(FirstOrderPlant(), HandPi({-1.0, 1.0}), {0.5, -0.5}, specs);
  ASSERT_EQ(v.runs.size(), 2u);
  for (const StepRun& r : v.runs) {
    EXPECT_EQ(r.effort.saturated_fraction, 0.0);
    EXPECT_LE(r.effort.max_abs_u, 1.0);
    EXPECT_LT(r.response.steady_state_error, 1e-6);  // integral action
    EXPECT_TRUE(r.meets_specs);
  }
  // Linear loop: the response to -0.5 mirrors the one to +0.5.
  EXPECT_NEAR(v.runs[0].response.overshoot_pct, v.runs[1].response.overshoot_pct, 1e-9);
  EXPECT_TRUE(v.sampled_loop.stable);
  EXPECT_TRUE(v.meets_specs) << (v.failures.empty() ? "" : v.failures[0]);
}

TEST(VerifyDesignTest, SaturatingLoopFailsWhenSaturationIsNotAllowed) {
  // Step 1.5: u_0 = Kp 1.5 = 1.5 outside [-1, 1].
  const PerformanceSpecs no_specs;
  VerifyOptions inactive;
  const Verification v = VerifyDesign(FirstOrderPlant(), HandPi({-1.0, 1.0}), {1.5}, no_specs, inactive);
  EXPECT_GT(v.runs[0].effort.saturated_fraction, 0.0);
  EXPECT_GT(v.runs[0].effort.max_abs_u, 1.0);
  EXPECT_FALSE(v.meets_specs);
  ASSERT_FALSE(v.failures.empty());
  EXPECT_NE(v.failures[0].find("saturated_fraction"), std::string::npos) << v.failures[0];
  // The "boost" intent accepts saturation: the same loop passes (stable, no specs).
  ControllerSpec boost;
  boost.intent = Intent::kBoost;
  const Verification b =
      VerifyDesign(FirstOrderPlant(), HandPi({-1.0, 1.0}), {1.5}, no_specs, VerifyOptionsForController(boost));
  EXPECT_TRUE(b.meets_specs);
  EXPECT_EQ(b.runs[0].effort.saturated_fraction, v.runs[0].effort.saturated_fraction);
}

TEST(VerifyDesignTest, EffortMarginTightensTheLimit) {
  // Step 0.9: peak u = Kp 0.9 = 0.9 inside [-1, 1], but above 1 - 0.2.
  ControllerSpec inactive;
  inactive.effort_margin = 0.2;
  const Verification v = VerifyDesign(FirstOrderPlant(), HandPi({-1.0, 1.0}), {0.9}, {},
                                      VerifyOptionsForController(inactive));
  EXPECT_EQ(v.runs[0].effort.saturated_fraction, 0.0);
  EXPECT_FALSE(v.meets_specs);
}

TEST(VerifyDesignTest, FineGridSeesOvershootBetweenSamples) {
  // A lightly damped plant 25/(s^2 + 0.5 s + 25) sampled at 0.3 s (1.5 samples
  // per period of its 5 rad/s mode) with a small gain: the peaks fall between
  // the samples.
  lti::StateSpace p;
  p.A.resize(2, 2);
  p.A << 0.0, 1.0, -25.0, -0.5;
  p.B = Eigen::MatrixXd::Zero(2, 1);
  p.B(1, 0) = 25.0;
  p.C = Eigen::MatrixXd::Zero(1, 2);
  p.C(0, 0) = 1.0;
  p.D = Eigen::MatrixXd::Zero(1, 1);
  const DiscreteController c = StaticGain(0.2, 0.3, {-10.0, 10.0});
  VerifyOptions coarse, fine;
  coarse.simulation.sub_steps = 1;
  fine.simulation.sub_steps = 30;
  coarse.duration_s = fine.duration_s = 60.0;
  const Verification a = VerifyDesign(p, c, {1.0}, {}, coarse);
  const Verification b = VerifyDesign(p, c, {1.0}, {}, fine);
  // The peak (normalized by the step; overshoot divides it by a small final
  // value here, which only magnifies the same effect).
  const double coarse_peak = a.runs[0].response.peak_value, fine_peak = b.runs[0].response.peak_value;
  EXPECT_GT(fine_peak, 1.05 * coarse_peak);
  // Independent check of the fine figure: the continuous output between the
  // samples, from the exact ZOH solution at 300 points per sample. A grid of
  // dt misses a peak of a 5 rad/s oscillation by at most 1 - cos(5 dt / 2),
  // 3e-4 of its amplitude for dt = 0.01 s.
  VerifyOptions finer = fine;
  finer.simulation.sub_steps = 300;
  const Verification d = VerifyDesign(p, c, {1.0}, {}, finer);
  EXPECT_NEAR(fine_peak, d.runs[0].response.peak_value, 5e-4 * d.runs[0].response.peak_value);
}

TEST(VerifyDesignTest, StepLoadDisturbanceIsRejectedByIntegralAction) {
  VerifyOptions o;
  o.duration_s = 20.0;
  o.simulation.sub_steps = 1;
  LoadDisturbance d;
  d.kind = LoadDisturbance::Kind::kStep;
  d.step = 0.2;
  o.disturbance = d;
  const Verification v = VerifyDesign(FirstOrderPlant(), HandPi({-1.0, 1.0}), {0.5}, {}, o);
  ASSERT_TRUE(v.disturbance.has_value());
  // Hand simulation (r = 0, plant input v + 0.2).
  const double phi = std::exp(-kA * kT), g = kB / kA * (1.0 - phi);
  double y = 0.0, x = 0.0, peak = 0.0;
  for (int k = 0; k < 200; ++k) {
    const double e = -y, u = kKi * x + kKp * e;
    x += kT * e;
    y = phi * y + g * (u + 0.2);
    peak = std::max(peak, std::abs(y));
  }
  EXPECT_NEAR(v.disturbance->peak_deviation, peak, 1e-12);
  EXPECT_LT(std::abs(v.disturbance->final_deviation), 1e-3 * peak);
}

// A load step run against a hand simulation of the same loop (sub_steps 1:
// the fine grid is the samples plus the output at the end): r = 0.5 from
// t = 0, d = 0.2 from t = 5 s; peak and recovery measured from 5 s.
TEST(VerifyDesignTest, LoadStepRunMatchesAHandSimulationAndEntersTheVerdict) {
  constexpr double kLevel = 0.5, kLoad = 0.2, kStart = 5.0, kBand = 0.01;
  VerifyOptions o;
  o.duration_s = 20.0;
  o.simulation.sub_steps = 1;
  o.recovery_band = kBand;
  o.require_unsaturated = true;
  o.load_steps = {{kLevel, kLoad, kStart}};
  const double phi = std::exp(-kA * kT), g = kB / kA * (1.0 - phi);
  double y = 0.0, x = 0.0, peak = 0.0, peak_time = 0.0, recovery = 0.0, u_min = 1e9;
  const int first = 50, samples = 250;
  for (int k = 0; k < samples; ++k) {
    const double e = kLevel - y, u = kKi * x + kKp * e;
    if (k >= first) u_min = std::min(u_min, u);
    x += kT * e;
    y = phi * y + g * (u + (k >= first ? kLoad : 0.0));
    const double t = (k + 1) * kT - kStart;  // y is now the output at (k + 1) T
    if (k + 1 >= first && std::abs(y - kLevel) > peak) {
      peak = std::abs(y - kLevel);
      peak_time = t;
    }
    if (k + 1 >= first && std::abs(y - kLevel) > kBand) recovery = t + kT;
  }
  PerformanceSpecs specs;
  specs.disturbance.peak_deviation = 1.01 * peak;
  specs.disturbance.recovery_time_s = 1.01 * recovery;
  const Verification met = VerifyDesign(FirstOrderPlant(), HandPi({-1.0, 1.0}), {0.5}, specs, o);
  ASSERT_EQ(met.load_steps.size(), 1u);
  const LoadStepRun& run = met.load_steps[0];
  EXPECT_EQ(*run.load.start_s, kStart);
  EXPECT_NEAR(run.peak_deviation, peak, 1e-12);
  EXPECT_NEAR(run.peak_time_s, peak_time, 1e-9);
  EXPECT_NEAR(run.recovery_time_s, recovery, 1e-9);
  EXPECT_GT(recovery, 1.0);  // the measured recovery is not trivially 0
  EXPECT_NEAR(run.effort.min_u, u_min, 1e-12);
  EXPECT_TRUE(run.meets_specs);
  EXPECT_TRUE(met.meets_specs) << met.failures.front();

  // A bound just below either figure fails the verdict and names it.
  for (bool peak_fails : {true, false}) {
    PerformanceSpecs tight = specs;
    if (peak_fails)
      tight.disturbance.peak_deviation = 0.99 * peak;
    else
      tight.disturbance.recovery_time_s = 0.99 * recovery;
    const Verification missed = VerifyDesign(FirstOrderPlant(), HandPi({-1.0, 1.0}), {0.5}, tight, o);
    EXPECT_FALSE(missed.meets_specs);
    ASSERT_EQ(missed.failures.size(), 1u);
    EXPECT_NE(missed.failures[0].find(peak_fails ? "peak_deviation" : "recovery_time_s"), std::string::npos)
        << missed.failures[0];
    EXPECT_NE(missed.failures[0].find("load step 0.2 at level 0.5"), std::string::npos) << missed.failures[0];
  }

  // Without a start time the load waits one run length at a level away from
  // rest, and comes at once at rest.
  o.load_steps = {{kLevel, kLoad, std::nullopt}, {0.0, kLoad, std::nullopt}};
  const Verification defaults = VerifyDesign(FirstOrderPlant(), HandPi({-1.0, 1.0}), {0.5}, specs, o);
  EXPECT_EQ(*defaults.load_steps[0].load.start_s, o.duration_s);
  EXPECT_EQ(*defaults.load_steps[1].load.start_s, 0.0);
}

// qlc::CheckLoadHold's bound against the simulated saturated loop: the PI
// loop holds the level 1.8 (of the 2 / (s + 1) plant, limits [-1, 1]) and
// recovers from a load the bound says can be held, and never recovers from
// one it says cannot (the integrator winds up against the limit).
TEST(VerifyDesignTest, LoadStepRecoversExactlyWhenTheLoadHoldBoundAllowsIt) {
  const lti::DcGain p0{false, kB / kA, 0};
  const Saturation limits{-1.0, 1.0};
  constexpr double kLevel = 1.8, kBand = 0.02;
  VerifyOptions o;
  o.duration_s = 60.0;
  o.require_unsaturated = false;
  o.recovery_band = kBand;
  PerformanceSpecs specs;
  specs.disturbance.recovery_time_s = 50.0;
  // Holdable for d in [-0.11, 1.91]: (1.8 -+ 0.02) / 2 - d must meet [-1, 1].
  for (double load : {-0.5, -0.12, -0.1, 0.05, 0.3, 1.5, 2.0}) {
    o.load_steps = {{kLevel, load, 10.0}};
    const Verification v = VerifyDesign(FirstOrderPlant(), HandPi(limits), {0.5}, specs, o);
    const bool holdable = qlc::CheckLoadHold(p0, limits, kLevel, load, kBand).exists;
    EXPECT_EQ(std::isfinite(v.load_steps[0].recovery_time_s), holdable) << load;
    EXPECT_EQ(v.load_steps[0].meets_specs, holdable) << load;
  }
}

// The load steps of a spec: each at rest and at both extremes of the step
// reference, with the settling band of the largest step.
TEST(VerifyDesignTest, VerifyOptionsForSpecVerifiesEachLoadStepAtEachLevel) {
  Spec spec;
  spec.reference.step_max = 2.0;
  spec.reference.step_min = -1.0;
  spec.load_steps = {{0.3, std::nullopt, ""}, {-0.1, 0.4, ""}};
  const VerifyOptions o = VerifyOptionsForSpec(spec);
  ASSERT_EQ(o.load_steps.size(), 6u);
  EXPECT_EQ(o.load_steps[1].level, 2.0);
  EXPECT_EQ(o.load_steps[2].level, -1.0);
  EXPECT_EQ(o.load_steps[3].size, -0.1);
  EXPECT_EQ(*o.load_steps[5].start_s, 0.4);
  EXPECT_DOUBLE_EQ(o.recovery_band, 0.02 * 2.0);
}

TEST(VerifyDesignTest, RandomLoadDisturbanceIsDeterministic) {
  VerifyOptions o;
  o.duration_s = 50.0;
  LoadDisturbance d;
  d.kind = LoadDisturbance::Kind::kRandom;
  d.random = RandomSignal{0.1, 0.0, 2.0};
  o.disturbance = d;
  const Verification a = VerifyDesign(FirstOrderPlant(), HandPi({-1.0, 1.0}), {0.5}, {}, o);
  const Verification b = VerifyDesign(FirstOrderPlant(), HandPi({-1.0, 1.0}), {0.5}, {}, o);
  EXPECT_GT(a.disturbance->rms_deviation, 0.0);
  EXPECT_EQ(a.disturbance->peak_deviation, b.disturbance->peak_deviation);
  EXPECT_EQ(a.disturbance->rms_deviation, b.disturbance->rms_deviation);
}

// The declared envelope: max, max/10, smallest of each sign, nothing below
// smallest, nothing beyond the extremes, no repeats.
TEST(StepLadder, LargestTenthAndSmallestOfEachSign) {
  Reference r;
  r.kind = Reference::Kind::kStep;
  r.step_max = 2.0;
  EXPECT_EQ(StepLadder(r), (std::vector<double>{2.0, 0.2, 0.02, -2.0, -0.2, -0.02}));
  EXPECT_EQ(SmallestStep(r), 0.02);
  r.step_min = -0.5;
  r.step_smallest = 0.1;
  // min / 10 = -0.05 is below the smallest step.
  EXPECT_EQ(StepLadder(r), (std::vector<double>{2.0, 0.2, 0.1, -0.5, -0.1}));
  r.step_smallest = 1.0;  // beyond |min|: the extreme alone on that side
  EXPECT_EQ(StepLadder(r), (std::vector<double>{2.0, 1.0, -0.5}));
}

// A sustained oscillation of u is a limit cycle with its period; a decaying
// transient is not, nor is a dither of one command step.
TEST(HoldAnalysis, SustainedOscillationDecayAndDither) {
  const Saturation limits{-1.0, 1.0};
  const double T = 0.01, period = 0.37;
  std::vector<double> t, sine, decay, dither;
  for (int k = 0; k <= 4000; ++k) {
    t.push_back(k * T);
    sine.push_back(0.2 * std::sin(2.0 * std::numbers::pi * k * T / period));
    // tau = 5 s: over the hold [20, 40] s u still moves by 8e-3, then 1e-3,
    // a ratio of e^-2 between the quarters: converging, not cycling.
    decay.push_back(0.5 * std::exp(-k * T / 5.0));
    dither.push_back((k % 3 == 0) ? 1e-3 : 0.0);
  }
  const HoldFigures cycle = AnalyzeHold(t, sine, t, sine, 0.0, 1e-4, limits, 1e-3);
  EXPECT_TRUE(cycle.limit_cycle);
  EXPECT_FALSE(cycle.met);  // y moves by 0.4 against 1e-3
  EXPECT_NEAR(cycle.peak_to_peak_u, 0.4, 1e-3);
  EXPECT_NEAR(cycle.period_s, period, T);  // crossings are on the sample grid
  EXPECT_EQ(cycle.start_s, 20.0);
  const HoldFigures decaying = AnalyzeHold(t, decay, t, decay, 0.0, 0.0, limits, 1e-3);
  EXPECT_GT(decaying.peak_to_peak_u, 100.0 * decaying.dither_u);
  EXPECT_FALSE(decaying.limit_cycle);
  // One command step of 1e-3: within two steps of the arithmetic.
  EXPECT_FALSE(AnalyzeHold(t, dither, t, dither, 0.0, 1e-3, limits, 1e-3).limit_cycle);
  EXPECT_TRUE(AnalyzeHold(t, dither, t, dither, 0.0, 1e-4, limits, 1e-3).limit_cycle);
}

// The plant b / (s + a) at rest at y holds x = y with u = a y / b.
TEST(LinearPlantSimulator, RestsAtAnOutput) {
  LinearPlantSimulator p(FirstOrderPlant());
  ASSERT_TRUE(p.ResetToOutput(1.5));
  EXPECT_NEAR(p.Output(), 1.5, 1e-15);
  p.Advance(kA * 1.5 / kB, 0.3);
  EXPECT_NEAR(p.Output(), 1.5, 1e-12);
}

// The hand PI starts with its integrator at 0: at rest at y = 1 the plant
// needs u = a / b = 0.5, so the loop bumps; with x0 = u / Ki per unit y it
// does not.
TEST(VerifyDesign, BumplessStartFindsAMissingRestInput) {
  VerifyOptions o;
  o.require_unsaturated = false;
  o.bumpless_level = 1.0;
  o.duration_s = 20.0;
  const Verification bump = VerifyDesign(FirstOrderPlant(), HandPi({-5.0, 5.0}), {1.0}, {}, o);
  ASSERT_TRUE(bump.bumpless.has_value());
  EXPECT_FALSE(bump.bumpless->met);
  EXPECT_FALSE(bump.meets_specs);
  EXPECT_NEAR(bump.bumpless->first_u, 0.0, 1e-15);
  DiscreteController held = HandPi({-5.0, 5.0});
  held.init_per_y = Eigen::VectorXd::Constant(1, (kA / kB) / kKi);
  const Verification smooth = VerifyDesign(FirstOrderPlant(), held, {1.0}, {}, o);
  ASSERT_TRUE(smooth.bumpless.has_value());
  EXPECT_TRUE(smooth.bumpless->met);
  EXPECT_NEAR(smooth.bumpless->first_u, kA / kB, 1e-12);
  EXPECT_LT(smooth.bumpless->peak_deviation, 1e-12);
}

// The transition settles at `from`, then steps to `to`: its figures are those
// of a step of to - from timed from the switch. For this linear loop without
// saturation it is the step run from rest, shifted.
TEST(VerifyDesign, TransitionIsAStepFromTheSettledLevel) {
  VerifyOptions o;
  o.require_unsaturated = false;
  o.duration_s = 30.0;
  o.transition = VerifyOptions::Transition{-0.5, 0.5};
  const Verification v = VerifyDesign(FirstOrderPlant(), HandPi({-100.0, 100.0}), {1.0}, {}, o);
  ASSERT_EQ(v.runs.size(), 2u);
  const StepRun& step = v.runs[0];
  const StepRun& tr = v.runs[1];
  EXPECT_EQ(tr.kind, StepRun::Kind::kTransition);
  EXPECT_EQ(tr.step, 1.0);
  EXPECT_NEAR(tr.step_time_s, 30.0, 1e-12);
  EXPECT_NEAR(tr.response.overshoot_pct, step.response.overshoot_pct, 1e-6);
  EXPECT_NEAR(tr.response.settling_time_s, step.response.settling_time_s, 1e-6);
}

// x' = x + u with u = sat(-3 y) in [-1, 1]: the saturated loop's region of
// attraction is |x| < 1 (at x = 1 the saturated u = -1 only balances the
// plant), so the largest initial deviation it recovers from is 1, up to the
// sampling (T = 1 ms).
TEST(RecoveryLimits, UnstableFirstOrderPlantRecoversInsideItsRegion) {
  lti::StateSpace p;
  p.A = Eigen::MatrixXd::Constant(1, 1, 1.0);
  p.B = Eigen::MatrixXd::Constant(1, 1, 1.0);
  p.C = Eigen::MatrixXd::Constant(1, 1, 1.0);
  p.D = Eigen::MatrixXd::Zero(1, 1);
  const DiscreteController c = StaticGain(3.0, 1e-3, {-1.0, 1.0});
  Float64Implementation impl(c);
  RecoveryOptions o;
  o.run_s = 15.0;
  o.band = 0.02;
  o.deviation_scale = 1.0;
  o.pulse_scale = 2.0;
  o.pulse_durations_s = {1.0};
  o.sub_steps = 1;
  const RecoveryLimits r =
      MeasureRecoveryLimits([&] { return std::make_unique<LinearPlantSimulator>(p); }, impl, c.sample_time, o);
  ASSERT_TRUE(r.deviation_positive && r.deviation_negative);
  EXPECT_NEAR(r.deviation_positive->largest_recovered, 1.0, 5e-3);
  EXPECT_NEAR(r.deviation_negative->largest_recovered, 1.0, 5e-3);
  EXPECT_GT(r.deviation_positive->smallest_failed, r.deviation_positive->largest_recovered);
  // A pulse d = 1 for 1 s from rest: x' = -2x + 1 until u saturates at x = 1/3
  // (t = ln(3)/2 = 0.549 s), then x' = x, so x(1 s) = e^0.451 / 3 = 0.52 < 1
  // and the loop recovers after the pulse: the bound lies above 1.
  ASSERT_EQ(r.pulses.size(), 1u);
  EXPECT_GT(r.pulses[0].size.largest_recovered, 1.0);
}

}  // namespace
}  // namespace qlcc::verify
