#include "compiler/spec/uncertain_plants.h"

#include <cmath>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "compiler/spec/parse_spec.h"

namespace qlcc {
namespace {

Problem LowerOrDie(const std::string& plant_json) {
  const std::string text = R"({"qlcc": 1, "name": "t", "plant": )" + plant_json + R"(,
    "actuator": {"saturation": {"min": -1, "max": 1}},
    "reference": {"step": {"max": 0.5}}, "controller": {"architecture": "servo"}})";
  ParseResult r = ParseSpec(text);
  EXPECT_TRUE(r.spec.has_value()) << Render("t.json", r.diagnostics);
  LowerResult l = Lower(r.spec.value_or(Spec{}));
  EXPECT_TRUE(l.problem.has_value());
  return l.problem.value_or(Problem{});
}

// The corners, then the seeded samples inside the range, each plant k G: its
// transfer function, realization and DC gain scaled by k (the realization's
// DC gain -C A^-1 B computed here from the matrices, not from the code).
TEST(UncertainPlants, CornersThenSeededSamplesEachScaledByItsGain) {
  const Problem p = LowerOrDie(R"({"ss": {"A": [[0, 1], [-2, -3]], "B": [[0], [1]], "C": [[4, 0]]},
                                   "uncertainty": {"gain": [0.7, 1.3]}})");
  ASSERT_TRUE(p.spec.plant.gain_range.has_value());
  const std::vector<UncertainPlant> plants = UncertainPlants(p);
  ASSERT_EQ(plants.size(), 2u + kGainSamples);
  EXPECT_EQ(plants[0].gain, 0.7);
  EXPECT_EQ(plants[0].kind, "corner");
  EXPECT_EQ(plants[1].gain, 1.3);
  for (int i = 0; i < kGainSamples; ++i) {
    const UncertainPlant& s = plants[2 + i];
    EXPECT_EQ(s.kind, "sample");
    EXPECT_GT(s.gain, 0.7);
    EXPECT_LT(s.gain, 1.3);
  }
  EXPECT_NE(plants[2].gain, plants[3].gain);
  for (const UncertainPlant& u : plants) {
    EXPECT_FALSE(u.problem.spec.plant.gain_range.has_value());
    const lti::StateSpace& ss = u.problem.plant_ss;
    const double dc = -(ss.C * ss.A.inverse() * ss.B)(0, 0);
    EXPECT_NEAR(dc, u.gain * 2.0, 1e-12);  // 4 / 2 at s = 0
    EXPECT_NEAR(u.problem.plant_dc.value, u.gain * 2.0, 1e-12);
    EXPECT_NEAR(u.problem.plant_tf.num(u.problem.plant_tf.num.size() - 1), 4.0 * u.gain, 1e-12);
  }
  // The same draws on every run.
  const std::vector<UncertainPlant> again = UncertainPlants(p);
  for (std::size_t i = 0; i < plants.size(); ++i) EXPECT_EQ(plants[i].gain, again[i].gain);
}

TEST(UncertainPlants, NoneWithoutUncertaintyAndNoCornerAtOne) {
  EXPECT_TRUE(UncertainPlants(LowerOrDie(R"({"tf": {"num": [1], "den": [1, 1]}})")).empty());
  const std::vector<UncertainPlant> upper =
      UncertainPlants(LowerOrDie(R"({"tf": {"num": [1], "den": [1, 1]}, "uncertainty": {"gain": [1, 2]}})"));
  ASSERT_EQ(upper.size(), 1u + kGainSamples);  // the corner at 1 is the nominal plant
  EXPECT_EQ(upper[0].gain, 2.0);
}

TEST(UncertainPlants, TheRangeIsCheckedAtItsField) {
  auto errors = [](const std::string& plant) {
    const std::string text = R"({"qlcc": 1, "name": "t", "plant": )" + plant + R"(,
      "actuator": {"saturation": {"min": -1, "max": 1}},
      "reference": {"step": {"max": 0.5}}, "controller": {"architecture": "servo"}})";
    std::vector<std::string> out;
    const ParseResult r = ParseSpec(text);
    for (const Diagnostic& d : r.diagnostics.items())
      if (d.severity == Severity::kError) out.push_back(d.pointer + " " + d.code);
    return out;
  };
  using V = std::vector<std::string>;
  EXPECT_EQ(errors(R"({"tf": {"num": [1], "den": [1, 1]}, "uncertainty": {"gain": [1.1, 2]}})"),
            (V{"/plant/uncertainty/gain range"}));
  EXPECT_EQ(errors(R"({"tf": {"num": [1], "den": [1, 1]}, "uncertainty": {"gain": [-1, 2]}})"),
            (V{"/plant/uncertainty/gain range"}));
  EXPECT_EQ(errors(R"({"tf": {"num": [1], "den": [1, 1]}, "uncertainty": {"gain": [2, 1]}})"),
            (V{"/plant/uncertainty/gain range"}));
  EXPECT_EQ(errors(R"({"tf": {"num": [1], "den": [1, 1]}, "uncertainty": {"poles": [1, 2]}})"),
            (V{"/plant/uncertainty/poles unknown-key", "/plant/uncertainty missing-field"}));
  EXPECT_EQ(errors(R"({"nonlinear": {"states": ["x"], "input": "u", "output": "x", "equations": ["-x + u"]},
                       "uncertainty": {"gain": [0.5, 2]}})"),
            (V{"/plant/uncertainty/gain not-applicable"}));
}

}  // namespace
}  // namespace qlcc
