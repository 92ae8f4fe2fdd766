#include "compiler/design/pole_selection.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

namespace qlcc::design {
namespace {

TEST(PoleSelection, DominantPairFromOvershootAndSettling) {
  PerformanceSpecs specs;
  specs.overshoot_pct = 5.0;
  specs.settling_time_s = 0.15;
  PoleSelectionOptions o;  // designs for 0.8 x 5 % = 4 %
  const DominantPair pair = DominantPairFromSpecs(specs, o);
  // Closed form: zeta = -ln(OS)/sqrt(pi^2 + ln^2 OS), wn = 4/(zeta ts).
  const double l = std::log(0.04);
  const double zeta = -l / std::sqrt(std::numbers::pi * std::numbers::pi + l * l);
  EXPECT_NEAR(pair.zeta, zeta, 1e-12);
  EXPECT_NEAR(pair.wn, 4.0 / (zeta * 0.15), 1e-9);
  EXPECT_EQ(pair.wn_from, "settling_time");
}

TEST(PoleSelection, PolesScaleAndMapToDiscrete) {
  DominantPair pair{0.6, 10.0, "settling_time"};
  PoleSelectionOptions o;
  o.far_pole_ratio = 3.0;
  const Eigen::VectorXcd p = SelectClosedLoopPoles(pair, 2.0, 4, o);
  ASSERT_EQ(p.size(), 4);
  EXPECT_NEAR(p(0).real(), -0.6 * 20.0, 1e-12);
  EXPECT_NEAR(p(0).imag(), 20.0 * 0.8, 1e-12);
  EXPECT_EQ(p(1), std::conj(p(0)));
  EXPECT_NEAR(p(2).real(), -60.0, 1e-12);
  EXPECT_NEAR(p(3).real(), -66.0, 1e-12);
  const Eigen::VectorXcd z = MapPolesToDiscrete(p, 0.01);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(std::abs(z(i) - std::exp(p(i) * 0.01)), 0.0, 1e-15);
}

}  // namespace
}  // namespace qlcc::design
