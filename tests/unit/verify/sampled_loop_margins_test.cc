// The margins of verify/sampled_loop_analysis.h against closed forms of a
// first-order loop and against dense scans of L written out in the test.
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>

#include <gtest/gtest.h>

#include "compiler/verify/sampled_loop_analysis.h"
#include "tests/unit/first_order_plant.h"
#include "tests/unit/static_gain_controller.h"

namespace qlcc::verify {
namespace {

// Plant b / (s + a): sampled by ZOH at T, P(z) = g / (z - phi) with
// phi = e^{-a T}, g = (b / a)(1 - phi).
constexpr double kA = 1.0, kB = 2.0;

lti::StateSpace FirstOrderPlant() { return FirstOrderStateSpace(kA, kB); }

double Degrees(double rad) { return rad * 180.0 / std::numbers::pi; }

// u = k (r - y) on g / (z - phi): L(z) = k g / (z - phi). With c = phi - k g
// and d = phi + k g,
//   |1 + L|^2 = (1 - 2 c cos wT + c^2) / (1 - 2 phi cos wT + phi^2),
//   (2 |1 + L| / |1 - L|)^2 = 4 (1 - 2 c cos wT + c^2) / (1 - 2 d cos wT + d^2):
// ratios of functions linear in cos wT, so monotone in it, their least values
// at wT = 0 or pi. The gain crossover: |e^{j wT} - phi| = k g, that is
// cos wT = (1 + phi^2 - k^2 g^2) / (2 phi), PM = 180 deg - arg(e^{j wT} - phi),
// and the delay margin PM / w.
TEST(SampledLoopMarginsTest, ProportionalLoopMarginsInClosedForm) {
  const double T = 0.2, phi = std::exp(-kA * T), g = kB / kA * (1.0 - phi);
  for (double k : {1.0, 3.0, 5.0}) {
    SCOPED_TRACE(k);
    const SampledLoopAnalysis a = AnalyzeSampledLoop(FirstOrderPlant(), StaticGain(k, T, {-1, 1}));
    ASSERT_TRUE(a.stable);
    const double c = phi - k * g, d = phi + k * g;
    const double modulus = std::min(std::abs(1.0 - c) / (1.0 - phi), std::abs(1.0 + c) / (1.0 + phi));
    EXPECT_NEAR(a.modulus_margin, modulus, 1e-8 * modulus);
    const double alpha = 2.0 * std::min(std::abs(1.0 - c) / std::abs(1.0 - d), std::abs(1.0 + c) / (1.0 + d));
    EXPECT_NEAR(a.disk_margin, alpha, 1e-8 * alpha);
    EXPECT_NEAR(a.disk_phase_margin_deg, Degrees(2.0 * std::atan(alpha / 2.0)), 1e-7);
    if (alpha < 2.0) {
      EXPECT_NEAR(a.disk_gain_margin_upper_db, 20.0 * std::log10((2.0 + alpha) / (2.0 - alpha)), 1e-7);
      EXPECT_NEAR(a.disk_gain_margin_lower_db, -a.disk_gain_margin_upper_db, 1e-12);
    }
    const double cos_c = (1.0 + phi * phi - k * k * g * g) / (2.0 * phi);
    ASSERT_LT(std::abs(cos_c), 1.0);
    const double wc = std::acos(cos_c) / T;
    const double pm = 180.0 - Degrees(std::arg(std::polar(1.0, wc * T) - phi));
    ASSERT_EQ(a.gain_crossovers.size(), 1u);
    EXPECT_NEAR(a.gain_crossovers[0].w_rad_s, wc, 1e-9 * wc);
    EXPECT_NEAR(a.phase_margin_deg, pm, 1e-7);
    EXPECT_NEAR(a.delay_margin_s, pm * std::numbers::pi / 180.0 / wc, 1e-9);
    EXPECT_EQ(a.delay_margin_rad_s, a.gain_crossovers[0].w_rad_s);
    // The disk margin never promises more than the classical margins.
    EXPECT_LE(a.disk_gain_margin_upper_db, a.gain_margin_db + 1e-9);
    EXPECT_LE(a.disk_phase_margin_deg, a.phase_margin_deg + 1e-9);
    EXPECT_EQ(a.response_w_rad_s.size(), 400u);
    EXPECT_EQ(a.response_w_rad_s.back(), a.nyquist_rad_s);
  }
}

// A loop whose modulus and disk margins sit between grid points: the
// minimum over a scan 30 times denser than the analysis' grid, in the test.
TEST(SampledLoopMarginsTest, PiLoopMinimaAgainstADenseScan) {
  constexpr double T = 0.1, kp = 1.0, ki = 2.0;
  const double phi = std::exp(-kA * T), g = kB / kA * (1.0 - phi);
  const SampledLoopAnalysis a = AnalyzeSampledLoop(FirstOrderPlant(), DiscretePi(kp, ki, T, {-1, 1}));
  auto L = [&](double w) {
    const std::complex<double> z = std::polar(1.0, w * T);
    return (kp + ki * T / (z - 1.0)) * g / (z - phi);
  };
  double modulus = std::numeric_limits<double>::infinity(), alpha = modulus, w_modulus = 0.0;
  const double nyquist = std::numbers::pi / T;
  for (int i = 0; i <= 120000; ++i) {
    const double w = 1e-5 * nyquist * std::pow(1e5, i / 120000.0);
    const std::complex<double> l = L(w);
    if (std::abs(1.0 + l) < modulus) {
      modulus = std::abs(1.0 + l);
      w_modulus = w;
    }
    alpha = std::min(alpha, 2.0 * std::abs(1.0 + l) / std::abs(1.0 - l));
  }
  // Between points 1e-4 apart in log w the scan's minimum is within about
  // 1e-8 relative of the true one; the refined value is no larger.
  EXPECT_NEAR(a.modulus_margin, modulus, 1e-8 * modulus);
  EXPECT_LE(a.modulus_margin, modulus * (1.0 + 1e-14));
  EXPECT_NEAR(a.modulus_margin_rad_s, w_modulus, 1e-3 * w_modulus);
  EXPECT_NEAR(a.disk_margin, alpha, 1e-8 * alpha);
  EXPECT_LE(a.disk_margin, alpha * (1.0 + 1e-14));
}

// A delay of one sample adds the phase lag w T: at the same single gain
// crossover the delay margin falls by exactly T.
TEST(SampledLoopMarginsTest, OneSampleDelayTakesTFromTheDelayMargin) {
  constexpr double T = 0.1;
  const DiscreteController pi = DiscretePi(1.0, 2.0, T, {-1, 1});
  const SampledLoopAnalysis a = AnalyzeSampledLoop(FirstOrderPlant(), pi);
  SampledLoopOptions o;
  o.computation_delay = 1;
  const SampledLoopAnalysis d = AnalyzeSampledLoop(FirstOrderPlant(), pi, o);
  ASSERT_TRUE(a.stable && d.stable);
  ASSERT_EQ(a.gain_crossovers.size(), 1u);
  ASSERT_EQ(d.gain_crossovers.size(), 1u);
  ASSERT_GT(a.delay_margin_s, T);
  EXPECT_NEAR(d.delay_margin_s, a.delay_margin_s - T, 1e-9);
}

// K g > 1 + phi: L(-1) = -k g / (1 + phi) lies left of -1, the loop is
// unstable, and the lower gain margin sits at the Nyquist frequency; no
// delay or disk margin is claimed for it.
TEST(SampledLoopMarginsTest, UnstableLoopHasItsLowerMarginAndNoDiskMargin) {
  const double T = 0.2, phi = std::exp(-kA * T), g = kB / kA * (1.0 - phi);
  const double k = 2.0 * (1.0 + phi) / g;
  const SampledLoopAnalysis a = AnalyzeSampledLoop(FirstOrderPlant(), StaticGain(k, T, {-1, 1}));
  ASSERT_FALSE(a.stable);
  EXPECT_NEAR(a.lower_gain_margin_db, 20.0 * std::log10(0.5), 1e-9);
  EXPECT_NEAR(a.lower_phase_crossover_rad_s, std::numbers::pi / T, 1e-9);
  ASSERT_EQ(a.phase_crossovers.size(), 1u);
  EXPECT_EQ(a.phase_crossovers[0].gain_margin_db, a.lower_gain_margin_db);
  EXPECT_TRUE(std::isnan(a.delay_margin_s));
  EXPECT_TRUE(std::isnan(a.disk_margin));
}

}  // namespace
}  // namespace qlcc::verify
