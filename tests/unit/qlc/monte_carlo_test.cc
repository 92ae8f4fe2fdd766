#include "compiler/qlc/monte_carlo.h"

#include <cmath>
#include <numeric>

#include <gtest/gtest.h>

#include "compiler/lti/h2_norm.h"
#include "compiler/lti/numerical_error.h"
#include "compiler/lti/transfer_function.h"
#include "compiler/qlc/coloring_filter.h"

namespace qlcc::qlc {
namespace {

using lti::MakeTransferFunction;
using lti::Polynomial;
using lti::TransferFunction;

// The seed's loop (qlc-theory.md sections 9 and 10).
TransferFunction SeedPlant() { return MakeTransferFunction(Polynomial{{10.0}}, Polynomial{{1.0, 10.0, 0.0}}); }
TransferFunction SeedProportionalController() { return lti::Constant(5.0); }

// Linear theory (qlc-theory.md section 2 with N = 1):
// sigma_u = sigma_r ||F G_C / (1 + G_C G_P)||_2, sigma_e = sigma_r ||F / (1 + G_C G_P)||_2.
double LinearSigmaU(const TransferFunction& p, const TransferFunction& c, double omega) {
  return lti::H2Norm(lti::Series(ColoringFilter(omega), lti::Feedback(c, p)));
}
double LinearSigmaE(const TransferFunction& p, const TransferFunction& c, double omega) {
  return lti::H2Norm(
      lti::Series(ColoringFilter(omega), lti::Feedback(lti::Constant(1.0), lti::Series(c, p))));
}

// The default horizon (20000 time constants) with a coarser step (0.05 of
// the fastest time constant instead of 0.02) to keep the suite fast, or a
// shorter horizon where the statistical error needed is larger; the
// half-widths achieved are asserted wherever a tolerance relies on them.
MonteCarloOptions TestOptions(double horizon = 4000.0) {
  MonteCarloOptions o;
  o.horizon_time_constants = horizon;
  o.step_fraction = 0.05;
  return o;
}

void ExpectAgreesWithLinearTheory(const TransferFunction& p, const TransferFunction& c) {
  const double omega = 1.0;
  const double sigma_u = LinearSigmaU(p, c, omega), sigma_e = LinearSigmaE(p, c, omega);
  // Saturation 100 sigma_u away: never reached (P(|u| > 100 sigma) ~ 0).
  const Saturation far{-100.0 * sigma_u, 100.0 * sigma_u};
  const RandomSignal r{1.0, 0.0, omega};
  const MonteCarloResult mc = SimulateSaturatedLoop(p, c, far, r, std::nullopt, TestOptions(20000.0));
  // The 3 % tolerance of the brief only means something when the statistical
  // error is well below it.
  EXPECT_LT(mc.sigma_u.half_width_95, 0.015 * sigma_u);
  EXPECT_LT(mc.sigma_e.half_width_95, 0.015 * sigma_e);
  EXPECT_NEAR(mc.sigma_u.mean, sigma_u, 0.03 * sigma_u);
  EXPECT_NEAR(mc.sigma_e.mean, sigma_e, 0.03 * sigma_e);
  EXPECT_EQ(mc.saturated_fraction, 0.0);
  EXPECT_EQ(mc.N_effective, 1.0);
  // Zero-mean reference: the means are zero within their confidence intervals
  // (3 half-widths: a 95 % interval alone would fail one case in 20).
  EXPECT_LT(std::abs(mc.mu_u.mean), 3.0 * mc.mu_u.half_width_95 + 1e-12);
  EXPECT_LT(std::abs(mc.mu_e.mean), 3.0 * mc.mu_e.half_width_95 + 1e-12);
}

TEST(MonteCarloTest, SeedLoopFarFromSaturationMatchesLinearH2Norms) {
  // sigma_u = 0.711 (qlc-theory.md section 9: "0.706 simulated vs 0.711 predicted").
  EXPECT_NEAR(LinearSigmaU(SeedPlant(), SeedProportionalController(), 1.0), 0.711, 0.001);
  ExpectAgreesWithLinearTheory(SeedPlant(), SeedProportionalController());
}

TEST(MonteCarloTest, DynamicControllerWithFeedthroughMatchesLinearH2Norms) {
  // A lead controller with D != 0 and a type-0 plant: exercises the
  // controller's states and the algebraic ordering u = C x + D (r - y).
  const TransferFunction p =
      MakeTransferFunction(Polynomial{{2.0}}, Polynomial{{1.0, 4.0, 3.0}});  // 2/((s+1)(s+3))
  const TransferFunction c =
      MakeTransferFunction(Polynomial{{3.0, 6.0}}, Polynomial{{1.0, 10.0}});  // 3(s+2)/(s+10)
  ExpectAgreesWithLinearTheory(p, c);
}

TEST(MonteCarloTest, SeedLoopSaturatedReproducesMeasuredFigures) {
  // qlc-theory.md section 9 (measured): sigma_u = 1.55, N = 0.76, where the
  // quasilinear equations predict sigma_u = 1.056, N = 0.656 (section 10).
  // The tolerance (10 % on sigma_u, 0.05 on N) covers the unknown length and
  // step of that measurement and our own statistical error (u is far from
  // Gaussian and slowly correlated here: the 95 % half-width is ~4 % at
  // 10000 time constants, asserted below 5 %); the assertion that matters is
  // the distance from the prediction (sigma_u > 1.3).
  MonteCarloOptions o = TestOptions(10000.0);
  const MonteCarloResult mc = SimulateSaturatedLoop(SeedPlant(), SeedProportionalController(), {-1.0, 1.0},
                                                    RandomSignal{1.0, 0.0, 1.0}, std::nullopt, o);
  EXPECT_NEAR(mc.sigma_u.mean, 1.55, 0.155);
  EXPECT_NEAR(mc.N_effective, 0.76, 0.05);
  EXPECT_GT(mc.sigma_u.mean, 1.3);
  EXPECT_LT(mc.sigma_u.half_width_95, 0.05 * mc.sigma_u.mean);
  EXPECT_DOUBLE_EQ(mc.N_effective + mc.saturated_fraction, 1.0);
  // Histogram: counts add up to the samples, edges increase.
  EXPECT_EQ(std::accumulate(mc.u_histogram_counts.begin(), mc.u_histogram_counts.end(),
                            std::int64_t{0}),
            mc.samples);
  ASSERT_EQ(mc.u_histogram_edges.size(), mc.u_histogram_counts.size() + 1);
  for (std::size_t i = 1; i < mc.u_histogram_edges.size(); ++i)
    EXPECT_LT(mc.u_histogram_edges[i - 1], mc.u_histogram_edges[i]);
}

TEST(MonteCarloTest, SameSeedGivesIdenticalNumbersOtherSeedDoesNot) {
  MonteCarloOptions o;
  o.horizon_time_constants = 200.0;
  o.step_fraction = 0.1;
  const RandomSignal r{1.0, 0.0, 1.0};
  const MonteCarloResult a =
      SimulateSaturatedLoop(SeedPlant(), SeedProportionalController(), {-1, 1}, r, std::nullopt, o);
  const MonteCarloResult b =
      SimulateSaturatedLoop(SeedPlant(), SeedProportionalController(), {-1, 1}, r, std::nullopt, o);
  EXPECT_EQ(a.sigma_u.mean, b.sigma_u.mean);
  EXPECT_EQ(a.sigma_u.half_width_95, b.sigma_u.half_width_95);
  EXPECT_EQ(a.mu_u.mean, b.mu_u.mean);
  EXPECT_EQ(a.sigma_e.mean, b.sigma_e.mean);
  EXPECT_EQ(a.saturated_fraction, b.saturated_fraction);
  EXPECT_EQ(a.u_histogram_counts, b.u_histogram_counts);
  EXPECT_EQ(a.seed, o.seed);
  o.seed += 1;
  const MonteCarloResult c =
      SimulateSaturatedLoop(SeedPlant(), SeedProportionalController(), {-1, 1}, r, std::nullopt, o);
  EXPECT_NE(a.sigma_u.mean, c.sigma_u.mean);
}

TEST(MonteCarloTest, ReferenceMeanPropagatesThroughTypeZeroLoop) {
  // G_P = 1/(s+1), G_C = 5, no saturation: the means obey the DC gains,
  // mu_e = mu_r / (1 + C0 P0) = mu_r / 6, mu_u = C0 mu_e = 5 mu_r / 6.
  const TransferFunction p = MakeTransferFunction(Polynomial{{1.0}}, Polynomial{{1.0, 1.0}});
  const TransferFunction c = lti::Constant(5.0);
  const double mu_r = 0.3;
  const MonteCarloResult mc = SimulateSaturatedLoop(p, c, {-100.0, 100.0}, RandomSignal{0.2, mu_r, 1.0},
                                                    std::nullopt, TestOptions());
  EXPECT_NEAR(mc.mu_e.mean, mu_r / 6.0, 3.0 * mc.mu_e.half_width_95 + 1e-9);
  EXPECT_NEAR(mc.mu_u.mean, 5.0 * mu_r / 6.0, 3.0 * mc.mu_u.half_width_95 + 1e-9);
  EXPECT_LT(mc.mu_u.half_width_95, 0.05 * 5.0 * mu_r / 6.0);
}

TEST(MonteCarloTest, ConstantDisturbanceOnIntegratingPlantIsRejected) {
  // Integrator plant: in steady state the mean plant input is zero, so the
  // controller cancels the mean disturbance, mu_u = -mu_d, and with
  // u = 5 e, mu_e = -mu_d / 5.
  const double mu_d = 0.2;
  const MonteCarloResult mc =
      SimulateSaturatedLoop(SeedPlant(), SeedProportionalController(), {-100.0, 100.0}, RandomSignal{1.0, 0.0, 1.0},
                            RandomSignal{0.0, mu_d, 2.0}, TestOptions());
  EXPECT_NEAR(mc.mu_u.mean, -mu_d, 3.0 * mc.mu_u.half_width_95 + 1e-9);
  EXPECT_NEAR(mc.mu_e.mean, -mu_d / 5.0, 3.0 * mc.mu_e.half_width_95 + 1e-9);
}

TEST(MonteCarloTest, AsymmetricSaturationGivesNegativeMeanEffort) {
  // Sat [-0.5, 1.5] (qlc-theory.md section 10: predicted mu_u = -0.886,
  // N = 0.309): the lower limit is the tighter, so u is pushed below zero on
  // average. With the integrating plant the mean of v = sat(u) must vanish,
  // which forces E[u] < 0; and u = 5 e makes mu_e = mu_u / 5 sample by sample.
  const MonteCarloResult mc = SimulateSaturatedLoop(SeedPlant(), SeedProportionalController(), {-0.5, 1.5},
                                                    RandomSignal{1.0, 0.0, 1.0}, std::nullopt, TestOptions());
  EXPECT_LT(mc.mu_u.mean + mc.mu_u.half_width_95, 0.0);
  EXPECT_NEAR(mc.mu_e.mean, mc.mu_u.mean / 5.0, 1e-9);
  EXPECT_GT(mc.N_effective, 0.0);
  EXPECT_LT(mc.N_effective, 1.0);
}

TEST(MonteCarloTest, DivergingLoopThrows) {
  // 1/(s - 1) with G_C = 0.5: the linear loop has its pole at +0.5, and the
  // far-away saturation does not bound the growth.
  const TransferFunction p = MakeTransferFunction(Polynomial{{1.0}}, Polynomial{{1.0, -1.0}});
  MonteCarloOptions o;
  o.horizon_time_constants = 2000.0;
  o.step_fraction = 0.1;
  try {
    SimulateSaturatedLoop(p, lti::Constant(0.5), {-1e300, 1e300}, RandomSignal{1.0, 0.0, 1.0},
                          std::nullopt, o);
    FAIL() << "expected NumericalError";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("diverged"), std::string::npos) << e.what();
  }
}

TEST(MonteCarloTest, FeedthroughPlantIsRejected) {
  const TransferFunction p = MakeTransferFunction(Polynomial{{1.0, 2.0}}, Polynomial{{1.0, 1.0}});
  EXPECT_THROW(SimulateSaturatedLoop(p, lti::Constant(1.0), {-1, 1}, RandomSignal{1.0, 0.0, 1.0},
                                     std::nullopt, TestOptions()),
               NumericalError);
}

}  // namespace
}  // namespace qlcc::qlc
