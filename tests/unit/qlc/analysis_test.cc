#include "compiler/qlc/analysis.h"

#include <cmath>

#include <gtest/gtest.h>

#include "tests/unit/transfer_function_literal.h"

namespace qlcc::qlc {
namespace {

TEST(Analysis, SeedLoopJsonRoundTrips) {
  Saturation sat;
  sat.min = -1.0;
  sat.max = 1.0;
  RandomSignal ref;
  ref.sigma = 1.0;
  ref.bandwidth = 1.0;
  PerformanceSpecs specs;
  specs.overshoot_pct = 10.0;
  specs.settling_time_s = 0.5;
  AnalysisOptions o;
  o.free_gain = true;
  o.root_locus.gains = 20;
  o.root_locus.gain_min = 0.1;
  o.root_locus.gain_max = 100.0;
  o.monte_carlo = false;
  const Analysis a = AnalyzeLoop(Tf({10.0}, {1.0, 10.0, 0.0}), Tf({5.0}, {1.0}), sat, ref, std::nullopt, specs, o);
  const nlohmann::json j = ToJson(a);
  ASSERT_EQ(j["quasilinear"]["solutions"].size(), 1u);
  const nlohmann::json& s = j["quasilinear"]["solutions"][0];
  // qlc-theory.md section 10, first row.
  EXPECT_NEAR(s["N"].get<double>(), 0.6562, 5e-4 * 0.6562);
  EXPECT_NEAR(s["sigma_u"].get<double>(), 1.0562, 5e-4 * 1.0562);
  for (const char* key : {"N", "mu_u", "sigma_u", "m", "asymmetry", "sigma_e", "mu_e", "srs", "i0", "residual"})
    EXPECT_TRUE(s.contains(key)) << key;
  // srs = sigma_e / sigma_r; P0 = inf so I0 = 0.
  EXPECT_EQ(s["srs"].get<double>(), a.quasilinear.solutions[0].sigma_e);
  EXPECT_EQ(s["i0"].get<double>(), 0.0);
  // Round trip through text: every double comes back bit for bit.
  const nlohmann::json back = nlohmann::json::parse(j.dump());
  EXPECT_EQ(back["quasilinear"]["solutions"][0]["N"].get<double>(), a.quasilinear.solutions[0].N);
  EXPECT_EQ(back["quasilinear"]["solutions"][0]["sigma_e"].get<double>(), a.quasilinear.solutions[0].sigma_e);
  EXPECT_EQ(back["adjoint_bandwidth"]["omega_a"].get<double>(), a.adjoint_bandwidth->omega_a);
  EXPECT_EQ(back, j);
  // Infinite DC gain of the plant and an infinite trackable domain as "inf".
  EXPECT_EQ(j["dc_gains"]["P0"], "inf");
  EXPECT_EQ(j["trackable_domain"]["max"], "inf");
  EXPECT_TRUE(j["quasilinear"]["stability"]["critical_N"].empty());
  ASSERT_EQ(j["root_locus"]["points"].size(), 20u);
  // K_e* is a number, or "inf" when there is no positive root.
  if (std::isinf(a.root_locus->termination_gain)) EXPECT_EQ(j["root_locus"]["termination_gain"], "inf");
  else EXPECT_EQ(j["root_locus"]["termination_gain"].get<double>(), a.root_locus->termination_gain);
  EXPECT_TRUE(j["root_locus"]["truncation"].is_null());
  EXPECT_FALSE(j.contains("monte_carlo"));
}

TEST(Analysis, MonteCarloBesideThePrediction) {
  Saturation sat;
  sat.min = -1.0;
  sat.max = 1.0;
  RandomSignal ref;
  ref.sigma = 1.0;
  ref.bandwidth = 1.0;
  AnalysisOptions o;
  o.monte_carlo_options.horizon_time_constants = 2000.0;
  const Analysis a = AnalyzeLoop(Tf({10.0}, {1.0, 10.0, 0.0}), Tf({5.0}, {1.0}), sat, ref, std::nullopt, std::nullopt, o);
  ASSERT_TRUE(a.monte_carlo.has_value()) << (a.notes.empty() ? "" : a.notes.back());
  ASSERT_EQ(a.monte_carlo_errors.size(), 1u);
  const double predicted = a.quasilinear.solutions[0].sigma_u;
  EXPECT_DOUBLE_EQ(a.monte_carlo_errors[0].sigma_u, (a.monte_carlo->sigma_u.mean - predicted) / predicted);
  const nlohmann::json j = ToJson(a);
  EXPECT_TRUE(j["monte_carlo"]["figures"].contains("sigma_u"));
  EXPECT_EQ(j["monte_carlo"]["seed"].get<std::uint64_t>(), a.monte_carlo->seed);
  EXPECT_GT(j["monte_carlo"]["samples"].get<std::int64_t>(), 0);
}

}  // namespace
}  // namespace qlcc::qlc
