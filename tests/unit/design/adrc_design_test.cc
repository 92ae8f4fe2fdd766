#include "compiler/design/adrc_design.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "compiler/lti/numerical_error.h"
#include "compiler/lti/polynomial.h"
#include "compiler/lti/transfer_function.h"
#include "compiler/verify/sampled_loop_analysis.h"
#include "design_test_plants.h"

namespace qlcc::design {
namespace {

TEST(AdrcDesign, MaglevGainsAreTheBandwidthParameterization) {
  const auto g = testing::MaglevMm();
  const double wc = 120.0, T = 0.0002;
  AdrcOptions o;
  o.observer_bandwidth_ratio = 7.5;
  const AdrcDesign d = DesignAdrc(g, lti::ToStateSpace(g), T, {-1.2, 10.8}, wc, o);
  EXPECT_EQ(d.relative_degree, 3);
  // b0 = leading numerator / leading denominator coefficient (section 7).
  EXPECT_DOUBLE_EQ(d.b0, -3473120.0);
  // (s + wc)^3 = s^3 + 3 wc s^2 + 3 wc^2 s + wc^3.
  EXPECT_NEAR(d.k(0), wc * wc * wc, 1e-9 * wc * wc * wc);
  EXPECT_NEAR(d.k(1), 3 * wc * wc, 1e-9 * wc * wc);
  EXPECT_NEAR(d.k(2), 3 * wc, 1e-12 * wc);
  // (s + wo)^4 coefficients 4 wo, 6 wo^2, 4 wo^3, wo^4.
  const double wo = 7.5 * wc;
  EXPECT_NEAR(d.l_continuous(0), 4 * wo, 1e-9 * wo);
  EXPECT_NEAR(d.l_continuous(3), std::pow(wo, 4), 1e-9 * std::pow(wo, 4));
  // The discrete current observer: det(zI - (Phi - L C Phi)) = (z - exp(-wo T))^4,
  // compared through the polynomial of the achieved eigenvalues (a 4-fold
  // root is only determined to ~eps^(1/4) as roots, exactly as coefficients).
  const lti::Polynomial have = lti::PolyFromRoots(d.achieved_observer_poles_z);
  const double zo = std::exp(-wo * T);
  const double want[5] = {1, -4 * zo, 6 * zo * zo, -4 * zo * zo * zo, std::pow(zo, 4)};
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(have(i), want[i], 1e-9) << i;
  EXPECT_TRUE(d.stable);
}

// The poles the report gives twice, the design's (eigenvalues of
// SampledClosedLoop) and the verification's (of the loop AnalyzeSampledLoop
// assembles from the plant's ZOH and the controller), are those of one
// matrix assembled two ways: they must agree to 1e-12, each pole with its
// nearest. The ESO's states span 1e-3 to 1e7 here, so an eigensolver that
// does not balance the matrix gives 1e-9.
TEST(AdrcDesign, SampledLoopPolesAgreeWithTheDesignsTo1e12) {
  const auto g = testing::MaglevMm();
  AdrcOptions o;
  o.observer_bandwidth_ratio = 7.5;
  const AdrcDesign d = DesignAdrc(g, lti::ToStateSpace(g), 0.0002, {-1.2, 10.8}, 120.0, o);
  const Eigen::VectorXcd loop = verify::AnalyzeSampledLoop(lti::ToStateSpace(g), d.controller).closed_loop_poles;
  ASSERT_EQ(loop.size(), d.closed_loop_poles_z.size());
  std::vector<bool> used(static_cast<std::size_t>(loop.size()), false);
  for (Eigen::Index i = 0; i < d.closed_loop_poles_z.size(); ++i) {
    Eigen::Index best = -1;
    for (Eigen::Index j = 0; j < loop.size(); ++j)
      if (!used[static_cast<std::size_t>(j)] &&
          (best < 0 || std::abs(loop(j) - d.closed_loop_poles_z(i)) < std::abs(loop(best) - d.closed_loop_poles_z(i))))
        best = j;
    used[static_cast<std::size_t>(best)] = true;
    EXPECT_LT(std::abs(loop(best) - d.closed_loop_poles_z(i)), 1e-12) << d.closed_loop_poles_z(i);
  }
}

// With wc too small for the unstable pole at 31.3 and the ratio capped, the
// loop with the real plant is unstable and the error names the eigenvalue.
TEST(AdrcDesign, ReportsAnUnstableLoopWithTheRealPlant) {
  const auto g = testing::MaglevMm();
  AdrcOptions o;
  o.observer_bandwidth_ratio = 3.0;
  o.max_observer_bandwidth_ratio = 3.0;
  try {
    DesignAdrc(g, lti::ToStateSpace(g), 0.0002, {-1.2, 10.8}, 40.0, o);
    FAIL() << "expected NumericalError";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("does not stabilize the real plant"), std::string::npos);
  }
}

// The seed's b0 = 1 (instead of -3473) is the saturation-unaware design of
// the comparison; here only the sign of the parameterization is checked:
// b0 from the options overrides the high-frequency gain.
TEST(AdrcDesign, B0Override) {
  const auto g = testing::MaglevMm();
  AdrcOptions o;
  o.b0 = -2.0e6;
  o.observer_bandwidth_ratio = 10.0;
  const AdrcDesign d = DesignAdrc(g, lti::ToStateSpace(g), 0.0002, {-1.2, 10.8}, 120.0, o);
  EXPECT_EQ(d.b0, -2.0e6);
}

}  // namespace
}  // namespace qlcc::design
