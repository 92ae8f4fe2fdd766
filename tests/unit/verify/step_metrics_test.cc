#include "compiler/verify/step_metrics.h"

#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

namespace qlcc::verify {
namespace {

// Unit step response of wn^2 / (s^2 + 2 zeta wn s + wn^2), 0 < zeta < 1.
double SecondOrderStep(double t, double zeta, double wn) {
  const double wd = wn * std::sqrt(1.0 - zeta * zeta);
  return 1.0 - std::exp(-zeta * wn * t) *
                   (std::cos(wd * t) + zeta / std::sqrt(1.0 - zeta * zeta) * std::sin(wd * t));
}

struct Grid {
  std::vector<double> t, y;
};
Grid Sample(double zeta, double wn, double t_end, double dt, double y0, double step) {
  Grid g;
  const long n = std::lround(t_end / dt);
  for (long i = 0; i <= n; ++i) {
    g.t.push_back(i * dt);
    g.y.push_back(y0 + step * SecondOrderStep(i * dt, zeta, wn));
  }
  return g;
}

// Independent reference figures by brute force on a much denser grid of the
// closed form (no interpolation, 500 times denser): the last time outside the 2 % band, and the
// first times reaching 10 % and 90 %.
struct Dense {
  double settling = 0.0, t10 = 0.0, t90 = 0.0;
};
Dense DenseFigures(double zeta, double wn, double t_end) {
  const double dt = 2e-6;
  Dense d;
  bool have10 = false, have90 = false;
  for (long i = 0; i * dt <= t_end; ++i) {
    const double t = i * dt, y = SecondOrderStep(t, zeta, wn);
    if (!have10 && y >= 0.1) { d.t10 = t; have10 = true; }
    if (!have90 && y >= 0.9) { d.t90 = t; have90 = true; }
    if (std::abs(y - 1.0) > 0.02) d.settling = t;
  }
  return d;
}

TEST(StepMetricsTest, SecondOrderResponseMatchesClosedFormAndDenseSampling) {
  for (double zeta : {0.2, 0.5, 0.7}) {
    const double wn = 2.0;
    const double t_end = 40.0 / (zeta * wn);  // e^-40 left: final value exact
    const Grid g = Sample(zeta, wn, t_end, 1e-3, 0.0, 1.0);
    const StepResponseMetrics m = ComputeStepResponseMetrics(g.t, g.y, 0.0, 1.0);
    // Overshoot exp(-zeta pi / sqrt(1 - zeta^2)) (qlc-theory.md section 4).
    // The sampled peak misses the true one by at most y''(tp) dt^2 / 8 ~ 2e-6.
    const double os = 100.0 * std::exp(-zeta * std::numbers::pi / std::sqrt(1.0 - zeta * zeta));
    EXPECT_NEAR(m.overshoot_pct, os, 1e-3) << "zeta " << zeta;
    EXPECT_NEAR(m.peak_time_s, std::numbers::pi / (wn * std::sqrt(1.0 - zeta * zeta)), 1e-3);
    EXPECT_NEAR(m.final_value, 1.0, 1e-12);
    EXPECT_NEAR(m.steady_state_error, 0.0, 1e-12);
    // The envelope is below 2 % after 4 / (zeta wn) (times 1.02 for the
    // sine term): scanning 8 / (zeta wn) covers the settling time.
    const Dense d = DenseFigures(zeta, wn, 8.0 / (zeta * wn));
    // Linear interpolation on the 1e-3 grid against a 2e-6 brute-force scan.
    EXPECT_TRUE(m.settled);
    EXPECT_NEAR(m.settling_time_s, d.settling, 1e-5) << "zeta " << zeta;
    EXPECT_NEAR(m.rise_time_s, d.t90 - d.t10, 1e-5) << "zeta " << zeta;
  }
}

TEST(StepMetricsTest, NegativeStepFromNonZeroRestGivesTheSameFigures) {
  const double zeta = 0.5, wn = 2.0, t_end = 40.0;
  const Grid up = Sample(zeta, wn, t_end, 1e-3, 0.0, 1.0);
  const Grid down = Sample(zeta, wn, t_end, 1e-3, 2.0, -0.5);
  const StepResponseMetrics a = ComputeStepResponseMetrics(up.t, up.y, 0.0, 1.0);
  const StepResponseMetrics b = ComputeStepResponseMetrics(down.t, down.y, 2.0, -0.5);
  EXPECT_NEAR(a.overshoot_pct, b.overshoot_pct, 1e-9);
  EXPECT_NEAR(a.settling_time_s, b.settling_time_s, 1e-9);
  EXPECT_NEAR(a.rise_time_s, b.rise_time_s, 1e-9);
}

TEST(StepMetricsTest, SteadyStateErrorIsRelativeToTheStep) {
  // y = 0.9 (1 - e^-t) for a step of 2 from rest at 1: yn_f = 0.9, e_ss = 0.1,
  // no overshoot; the rise time of a first-order lag is ln 9 (10 % to 90 %
  // of its final value).
  std::vector<double> t, y;
  for (int i = 0; i <= 40000; ++i) {
    t.push_back(i * 1e-3);
    y.push_back(1.0 + 2.0 * 0.9 * (1.0 - std::exp(-i * 1e-3)));
  }
  const StepResponseMetrics m = ComputeStepResponseMetrics(t, y, 1.0, 2.0);
  EXPECT_NEAR(m.steady_state_error, 0.1, 1e-9);
  EXPECT_NEAR(m.overshoot_pct, 0.0, 1e-9);
  EXPECT_NEAR(m.rise_time_s, std::log(9.0), 1e-6);
  EXPECT_NEAR(m.settling_time_s, std::log(50.0), 1e-6);  // e^-t = 0.02
}

TEST(StepMetricsTest, SustainedOscillationIsNotSettled) {
  std::vector<double> t, y;
  for (int i = 0; i <= 10000; ++i) {
    t.push_back(i * 1e-2);
    y.push_back(1.0 - std::cos(i * 1e-2));
  }
  const StepResponseMetrics m = ComputeStepResponseMetrics(t, y, 0.0, 1.0);
  EXPECT_FALSE(m.settled);
  EXPECT_TRUE(std::isinf(m.settling_time_s));
}

TEST(StepMetricsTest, EffortFiguresFromSamples) {
  const std::vector<double> u{0.5, 2.5, -1.2, 0.0, -0.8};
  const EffortMetrics e = ComputeEffortMetrics(u, Saturation{-1.0, 2.0});
  EXPECT_EQ(e.max_abs_u, 2.5);
  EXPECT_EQ(e.min_u, -1.2);
  EXPECT_EQ(e.max_u, 2.5);
  EXPECT_DOUBLE_EQ(e.saturated_fraction, 2.0 / 5.0);  // 2.5 and -1.2
  EXPECT_DOUBLE_EQ(e.limit_usage, 1.25);              // 2.5 / 2 > 1.2 / 1
}

}  // namespace
}  // namespace qlcc::verify
