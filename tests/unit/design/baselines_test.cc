// The baselines of a spec, each measured by the same simulation as the design,
// on the maglev (mm) with the seed's loop-shaping controller, the seed's
// saturation-unaware ADRC and qlcc's servo and ADRC designs.
#include "compiler/design/baselines.h"

#include <cmath>

#include <gtest/gtest.h>

#include "compiler/lti/transfer_function.h"
#include "design_test_plants.h"

namespace qlcc::design {
namespace {

// The seed's loop-shaping controller (qlc-theory.md section 8), per mm:
// G_C = -108.6 (s + 1.705)(s + 5.15) / (s (s + 7821)).
lti::TransferFunction SeedLoopShaping() {
  return lti::MakeTransferFunction(
      lti::PolyScale(lti::PolyMultiply((Eigen::VectorXd(2) << 1, 1.705).finished(),
                                       (Eigen::VectorXd(2) << 1, 5.15).finished()),
                     -108.6),
      (Eigen::VectorXd(3) << 1, 7821, 0).finished());
}

std::vector<BaselineSpec> SeedBaselines() {
  BaselineSpec shaping;
  shaping.kind = BaselineSpec::Kind::kTransferFunction;
  shaping.name = "seed loop shaping";
  shaping.note = "the seed's controller";
  shaping.tf = SeedLoopShaping();
  BaselineSpec adrc;
  adrc.kind = BaselineSpec::Kind::kAdrc;
  adrc.name = "seed ADRC, b0 = 1";
  adrc.note = "b0 = 1 per metre";
  adrc.b0 = 1000.0;
  BaselineSpec servo;
  servo.name = "qlcc servo";
  servo.architecture = Architecture::kServo;
  BaselineSpec qlcc_adrc;
  qlcc_adrc.name = "qlcc ADRC";
  qlcc_adrc.architecture = Architecture::kAdrc;
  return {shaping, adrc, servo, qlcc_adrc};
}

TEST(Baselines, MaglevRowsMeasuredByTheSameSimulation) {
  Problem p = testing::MaglevProblem(Architecture::kServo);
  p.spec.baselines = SeedBaselines();
  const DesignResult main = DesignController(p);
  ASSERT_TRUE(main.controller.has_value()) << main.reason;
  const std::vector<BaselineRow> rows = MeasureBaselines(p, main);
  ASSERT_EQ(rows.size(), 5u);  // the four asked for, then qlcc's PID
  EXPECT_EQ(rows[0].name, "seed loop shaping");
  EXPECT_EQ(rows[0].note, "the seed's controller");
  // The Tustin controller's first output is D r with D = G_C(s = 2/T) (the
  // bilinear map sends z = inf to s = 2/T): the seed's controller asks far
  // more than the limits allow, so its loop saturates.
  const double first_u = std::abs(lti::Evaluate(SeedLoopShaping(), {2.0 / 0.0002, 0.0}).real()) * 2.0;
  if (rows[0].stable) {
    EXPECT_GE(rows[0].max_abs_u, first_u * (1 - 1e-9));
    EXPECT_GT(rows[0].saturated_fraction, 0.0);
  }
  EXPECT_EQ(rows[4].name, "qlcc PID");
  for (int i : {2, 3, 4}) {
    EXPECT_TRUE(rows[i].stable) << rows[i].name;
    EXPECT_TRUE(rows[i].meets_specs) << rows[i].name << ": " << rows[i].note;
    EXPECT_EQ(rows[i].saturated_fraction, 0.0);
    EXPECT_LE(rows[i].max_abs_u, 0.9 * 1.2 + 1e-12);
    EXPECT_NE(rows[i].note.find("limited by "), std::string::npos) << rows[i].note;
  }
}

// Without baselines in the spec the table still has qlcc's PID; a spec that
// lists a pid row gets it once, under its own name.
TEST(Baselines, ThePidRowIsAlwaysThereOnce) {
  Problem p = testing::MaglevProblem(Architecture::kServo);
  const std::vector<BaselineRow> rows = MeasureBaselines(p, DesignResult{});
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].name, "qlcc PID");
  BaselineSpec pid;
  pid.name = "my PID";
  pid.architecture = Architecture::kPid;
  p.spec.baselines = {pid};
  const std::vector<BaselineRow> asked = MeasureBaselines(p, DesignResult{});
  ASSERT_EQ(asked.size(), 1u);
  EXPECT_EQ(asked[0].name, "my PID");
}

}  // namespace
}  // namespace qlcc::design
