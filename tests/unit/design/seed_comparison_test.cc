#include "compiler/design/seed_comparison.h"

#include <cmath>

#include <gtest/gtest.h>

#include "compiler/lti/transfer_function.h"
#include "design_test_plants.h"

namespace qlcc::design {
namespace {

TEST(SeedComparison, MaglevRowsMeasuredByTheSameSimulation) {
  const Problem p = testing::MaglevProblem(Architecture::kServo);
  const std::vector<ComparisonRow> rows = CompareWithSeed(p);
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0].name, "seed loop shaping");
  // The Tustin controller's first output is D r with D = G_C(s = 2/T) (the
  // bilinear map sends z = inf to s = 2/T): the seed's controller asks far
  // more than the limits allow, so its loop saturates.
  const auto gc = lti::MakeTransferFunction(
      lti::PolyScale(lti::PolyMultiply((Eigen::VectorXd(2) << 1, 1.705).finished(),
                                       (Eigen::VectorXd(2) << 1, 5.15).finished()),
                     -108.6),
      (Eigen::VectorXd(3) << 1, 7821, 0).finished());
  const double first_u = std::abs(lti::Evaluate(gc, {2.0 / 0.0002, 0.0}).real()) * 2.0;
  if (rows[0].stable) {
    EXPECT_GE(rows[0].max_abs_u, first_u * (1 - 1e-9));
    EXPECT_GT(rows[0].saturated_fraction, 0.0);
  }
  for (int i : {2, 3}) {
    EXPECT_TRUE(rows[i].stable) << rows[i].name;
    EXPECT_TRUE(rows[i].meets_specs) << rows[i].name << ": " << rows[i].note;
    EXPECT_EQ(rows[i].saturated_fraction, 0.0);
    EXPECT_LE(rows[i].max_abs_u, 0.9 * 1.2 + 1e-12);
  }
  const nlohmann::json j = ToJson(rows);
  EXPECT_EQ(j.size(), 4u);
}

}  // namespace
}  // namespace qlcc::design
