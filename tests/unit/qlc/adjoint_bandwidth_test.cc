#include "compiler/qlc/adjoint_bandwidth.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "compiler/lti/numerical_error.h"

namespace qlcc::qlc {
namespace {

TEST(AdjointBandwidth, SeedPrototype) {
  // F_d = 34/(s^2+8s+34): wn = sqrt(34), zeta = 4/sqrt(34); qlc-theory.md
  // section 4 gives Omega_a = 3.82488 (the seed prints 3.828, a rounding:
  // sigma = 4, wd = sqrt(18), sqrt(2) sqrt(34) exp(-(4/wd) atan(wd/4)) =
  // 3.8248822, by hand in python3).
  const double wn = std::sqrt(34.0);
  EXPECT_NEAR(AdjointBandwidthOf(4.0 / wn, wn), 3.8248822, 1e-6);
}

TEST(AdjointBandwidth, OvershootAndSettlingClosedForm) {
  // 10 % overshoot, 0.5 s settling: zeta = -ln(0.1)/sqrt(pi^2 + ln(0.1)^2),
  // wn = 4/(zeta ts), Omega_a = sqrt(2) wn exp(-(sigma/wd) atan(wd/sigma)).
  const double l = std::log(0.1);
  const double zeta = -l / std::sqrt(std::numbers::pi * std::numbers::pi + l * l);
  const double wn = 4.0 / (zeta * 0.5);
  const double sigma = zeta * wn, wd = wn * std::sqrt(1 - zeta * zeta);
  const double omega_a = std::sqrt(2.0) * wn * std::exp(-(sigma / wd) * std::atan(wd / sigma));
  const AdjointBandwidth r = ComputeAdjointBandwidth(10.0, 0.5, std::nullopt);
  EXPECT_NEAR(r.zeta, zeta, 1e-14);
  EXPECT_NEAR(r.wn, wn, 1e-12);
  EXPECT_NEAR(r.omega_a, omega_a, 1e-12);
  EXPECT_EQ(r.binding, "settling_time");
  // Overshoot of the prototype is the spec.
  EXPECT_NEAR(std::exp(-zeta * std::numbers::pi / std::sqrt(1 - zeta * zeta)), 0.1, 1e-14);
}

TEST(AdjointBandwidth, OmegaOverSqrt2IsMaxSlopeOfStep) {
  // Independent check: sample the step response on a fine grid and take the
  // largest finite-difference slope.
  for (double zeta : {0.2, 0.5911550, 0.7, 0.95, 1.0}) {
    const double wn = 3.0;
    const double dt = 1e-5;
    double max_slope = 0.0;
    for (double t = 0.0; t < 10.0 / (zeta * wn); t += dt) {
      max_slope = std::max(max_slope, (SecondOrderStep(zeta, wn, t + dt) - SecondOrderStep(zeta, wn, t)) / dt);
    }
    EXPECT_NEAR(AdjointBandwidthOf(zeta, wn) / std::sqrt(2.0), max_slope, 1e-4 * max_slope)
        << "zeta " << zeta;
  }
}

TEST(AdjointBandwidth, RiseTimeIsExact) {
  // The 10-90 % crossings of the step response, found by scanning it.
  for (double zeta : {0.3, 0.7, 1.0}) {
    const double tau = NormalizedRiseTime(zeta);
    double t10 = -1, t90 = -1;
    for (double t = 0.0; t90 < 0; t += 1e-6) {
      const double y = SecondOrderStep(zeta, 1.0, t);
      if (t10 < 0 && y >= 0.1) t10 = t;
      if (y >= 0.9) t90 = t;
    }
    EXPECT_NEAR(tau, t90 - t10, 3e-6) << "zeta " << zeta;
  }
}

TEST(AdjointBandwidth, BindingSpecIsTheFasterOne) {
  // A rise time much shorter than the settling spec asks binds.
  const AdjointBandwidth r = ComputeAdjointBandwidth(5.0, 2.0, 0.05);
  EXPECT_EQ(r.binding, "rise_time");
  EXPECT_NEAR(r.wn, NormalizedRiseTime(r.zeta) / 0.05, 1e-12);
  EXPECT_GT(r.wn, r.wn_settling);
  // The prototype meets both specs: rise time equal, settling within 2 s.
  EXPECT_LE(4.0 / (r.zeta * r.wn), 2.0);
}

TEST(AdjointBandwidth, BadSpecsThrow) {
  EXPECT_THROW(ComputeAdjointBandwidth(10.0, std::nullopt, std::nullopt), NumericalError);
  EXPECT_THROW(ComputeAdjointBandwidth(120.0, 1.0, std::nullopt), NumericalError);
  EXPECT_THROW(ComputeAdjointBandwidth(10.0, -1.0, std::nullopt), NumericalError);
  EXPECT_THROW(ComputeAdjointBandwidth(10.0, std::nullopt, 0.0), NumericalError);
}

}  // namespace
}  // namespace qlcc::qlc
