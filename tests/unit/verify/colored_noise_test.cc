#include "compiler/verify/colored_noise.h"

#include <cmath>

#include <gtest/gtest.h>

namespace qlcc::verify {
namespace {

TEST(GaussianGeneratorTest, MomentsOfAStandardNormal) {
  // 1e6 deviates: the sample mean has sd 1e-3, the variance sd 1.4e-3.
  GaussianGenerator g(7);
  double s = 0.0, s2 = 0.0, s4 = 0.0;
  const int n = 1000000;
  for (int i = 0; i < n; ++i) {
    const double x = g.Next();
    s += x;
    s2 += x * x;
    s4 += x * x * x * x;
  }
  EXPECT_NEAR(s / n, 0.0, 5e-3);
  EXPECT_NEAR(s2 / n, 1.0, 7e-3);
  EXPECT_NEAR(s4 / n, 3.0, 0.05);  // kurtosis of a normal
}

TEST(ColoredNoiseTest, StationaryMeanAndSigma) {
  // Unit-H2 coloring: the variance of d is sigma^2 (qlc-theory.md section 2)
  // from the first step on (stationary start). 1e4 s at Omega = 1 holds
  // ~5000 correlation times: sigma within ~1 % (3 % asserted).
  const RandomSignal s{0.5, 0.2, 1.0};
  ColoredNoise noise(s, 0.05, 42);
  double sum = 0.0, sum2 = 0.0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double d = noise.Value();
    sum += d;
    sum2 += d * d;
    noise.Advance();
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.2, 0.03);
  EXPECT_NEAR(sd, 0.5, 0.015);
}

}  // namespace
}  // namespace qlcc::verify
