// The quasilinear gain equations against the reproduced seed examples
// (qlc-theory.md section 10, re-derived there), properties of the solutions
// (residuals, stability) and bad inputs.
#include "compiler/qlc/quasilinear_gain.h"

#include <chrono>
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "compiler/lti/numerical_error.h"
#include "compiler/qlc/stochastic_linearization.h"
#include "tests/unit/transfer_function_literal.h"

namespace qlcc::qlc {
namespace {

const lti::TransferFunction kSeedPlant = Tf({10.0}, {1.0, 10.0, 0.0});  // 10/(s(s+10))
const lti::TransferFunction kSeedController = Tf({5.0}, {1.0});

RandomSignal Signal(double sigma, double bandwidth, double mean = 0.0) {
  RandomSignal s;
  s.sigma = sigma;
  s.bandwidth = bandwidth;
  s.mean = mean;
  return s;
}

// Relative agreement to 3 significant digits (half a unit of the 4th).
void ExpectSig3(double actual, double expected, const char* what) {
  EXPECT_NEAR(actual, expected, 5e-4 * std::abs(expected)) << what;
}

struct Row {
  double lo, hi;
  bool disturbance;
  double N, mu_u, sigma_u, A;  // NaN = not in the table
};

class SeedTable : public ::testing::TestWithParam<Row> {};

TEST_P(SeedTable, MatchesQlcTheorySection10) {
  const Row row = GetParam();
  Saturation sat;
  sat.min = row.lo;
  sat.max = row.hi;
  std::optional<RandomSignal> ref, dist;
  if (row.disturbance) dist = Signal(1.0, 2.0);
  else ref = Signal(1.0, 1.0);
  const QuasilinearGainResult r = SolveQuasilinearGain(kSeedPlant, kSeedController, sat, ref, dist);
  ASSERT_EQ(r.solutions.size(), 1u) << r.note;
  const QuasilinearSolution& s = r.solutions[0];
  ExpectSig3(s.N, row.N, "N");
  if (!std::isnan(row.mu_u)) ExpectSig3(s.mu_u, row.mu_u, "mu_u");
  if (!std::isnan(row.sigma_u)) ExpectSig3(s.sigma_u, row.sigma_u, "sigma_u");
  if (!std::isnan(row.A)) {
    if (row.A == 0.0) EXPECT_NEAR(s.asymmetry, 0.0, 1e-12);
    else ExpectSig3(s.asymmetry, row.A, "asymmetry");
  }
  EXPECT_LE(s.residual, 1e-10);
  // The solution satisfies the equations as written, recomputed here from
  // its sigma_u and mu_u: N = F_N, and (free integrator in the plant) M = 0.
  const StochasticLinearization sl = LinearizeSaturation(row.lo, row.hi, s.mu_u, s.sigma_u);
  EXPECT_NEAR(sl.N, s.N, 1e-10);
  EXPECT_NEAR(sl.M, 0.0, 1e-10);
  EXPECT_NEAR(sl.asymmetry, s.asymmetry, 1e-12);
  // The loop is stable everywhere in (0, 1] for this plant.
  ASSERT_EQ(r.stability.stable_intervals.size(), 1u);
  EXPECT_TRUE(r.stability.critical_gains.empty());
}

constexpr double kNo = std::numeric_limits<double>::quiet_NaN();
INSTANTIATE_TEST_SUITE_P(
    Rows, SeedTable,
    ::testing::Values(Row{-1.0, 1.0, false, 0.6562, 0.0, 1.0562, 0.0},
                      Row{-0.5, 1.5, false, 0.3094, -0.8862, 1.9705, -0.4647},
                      Row{-0.2, 1.8, false, 0.0957, -3.9003, 3.6218, -0.7888},
                      Row{-2.0, 2.0, true, 0.9416, 0.0, 1.0568, 0.0},
                      Row{-1.0, 3.0, true, 0.6863, -0.2688, kNo, -0.2925},
                      Row{-0.5, 3.5, true, 0.2290, -2.6423, kNo, -0.6995}));

}  // namespace
}  // namespace qlcc::qlc
