#include "compiler/spec/problem.h"

#include <cmath>

#include <gtest/gtest.h>

#include "compiler/spec/parse_spec.h"

namespace qlcc {
namespace {

Spec ParseOrDie(const std::string& plant_json) {
  const std::string text = R"({"qlcc": 1, "name": "t", "plant": )" + plant_json + R"(,
    "actuator": {"saturation": {"min": -1, "max": 1}},
    "reference": {"step": {"max": 0.5}}, "controller": {"architecture": "servo"}})";
  ParseResult r = ParseSpec(text);
  EXPECT_TRUE(r.spec.has_value()) << Render("t.json", r.diagnostics);
  return r.spec.value_or(Spec{});
}

TEST(Lower, TransferFunctionKeepsCoefficientsAndGivesDcGain) {
  LowerResult r = Lower(ParseOrDie(R"({"tf": {"num": [-3473.12], "den": [1, 212.615, -980, -208362.7]}})"));
  ASSERT_TRUE(r.problem.has_value());
  EXPECT_EQ(r.problem->plant_tf.den(3), -208362.7);
  EXPECT_EQ(r.problem->plant_ss.order(), 3);
  EXPECT_FALSE(r.problem->plant_dc.infinite);
  EXPECT_NEAR(r.problem->plant_dc.value, 3473.12 / 208362.7, 1e-15);
  // The realization has the same frequency response (at s = j).
  const std::complex<double> s(0, 1);
  EXPECT_NEAR(std::abs(lti::Evaluate(r.problem->plant_ss, s) - lti::Evaluate(r.problem->plant_tf, s)),
              0.0, 1e-12 * std::abs(lti::Evaluate(r.problem->plant_tf, s)));
}

TEST(Lower, ZpkIsExpanded) {
  // 4 (s + 1) / ((s + 2)(s^2 + 2 s + 10)): den = s^3 + 4 s^2 + 14 s + 20, num = 4 s + 4.
  LowerResult r = Lower(ParseOrDie(R"({"zpk": {"zeros": [-1], "poles": [-2, [-1, 3], [-1, -3]], "gain": 4}})"));
  ASSERT_TRUE(r.problem.has_value());
  const lti::TransferFunction& g = r.problem->plant_tf;
  ASSERT_EQ(g.den.size(), 4);
  ASSERT_EQ(g.num.size(), 2);
  const double den[4] = {1, 4, 14, 20};
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(g.den(i) / g.den(0), den[i], 1e-12);
  EXPECT_NEAR(g.num(0) / g.den(0), 4, 1e-12);
  EXPECT_NEAR(g.num(1) / g.den(0), 4, 1e-12);
  EXPECT_NEAR(r.problem->plant_dc.value, 4.0 / 20.0, 1e-14);
  // The spec copy carries the expanded form too.
  EXPECT_EQ(r.problem->spec.plant.tf.den.size(), 4);
}

TEST(Lower, StateSpaceIsConvertedAndKept) {
  // x1' = x2, x2' = -2 x1 - 3 x2 + u, y = x1: 1 / (s^2 + 3 s + 2), P0 = 1/2.
  LowerResult r = Lower(ParseOrDie(R"({"ss": {"A": [[0, 1], [-2, -3]], "B": [[0], [1]], "C": [[1, 0]]}})"));
  ASSERT_TRUE(r.problem.has_value());
  EXPECT_EQ(r.problem->plant_ss.A(1, 0), -2);
  EXPECT_NEAR(r.problem->plant_dc.value, 0.5, 1e-14);
  const lti::TransferFunction& g = r.problem->plant_tf;
  EXPECT_NEAR(g.den(1) / g.den(0), 3, 1e-12);
  EXPECT_NEAR(g.den(2) / g.den(0), 2, 1e-12);
}

TEST(Lower, IntegratorGivesInfiniteDcGain) {
  LowerResult r = Lower(ParseOrDie(R"({"tf": {"num": [10], "den": [1, 10, 0]}})"));
  ASSERT_TRUE(r.problem.has_value());
  EXPECT_TRUE(r.problem->plant_dc.infinite);
  EXPECT_EQ(r.problem->plant_dc.integrators, 1);
}

Spec ParseText(const std::string& text) {
  ParseResult r = ParseSpec(text);
  EXPECT_TRUE(r.spec.has_value()) << Render("t.json", r.diagnostics);
  return r.spec.value_or(Spec{});
}

// A heater held at 60 % (u0 = 60) whose command is 0-100 %: the range gives
// the design's deviation limits [-60, 40], and the C's absolute ones.
TEST(Lower, OperatingPointAndAbsoluteRange) {
  LowerResult r = Lower(ParseText(R"({"qlcc": 1, "name": "t",
    "plant": {"tf": {"num": [2], "den": [10, 1]}, "operating_point": {"u0": 60, "y0": 120}},
    "actuator": {"range": {"min": 0, "max": 100}},
    "reference": {"step": {"max": 5}}, "controller": {"architecture": "servo"}})"));
  ASSERT_TRUE(r.problem.has_value()) << Render("t.json", r.diagnostics);
  const Problem& p = *r.problem;
  EXPECT_EQ(p.spec.saturation.min, -60.0);
  EXPECT_EQ(p.spec.saturation.max, 40.0);
  EXPECT_EQ(p.offsets.u0, 60.0);
  EXPECT_EQ(p.offsets.y0, 120.0);
  EXPECT_EQ(p.offsets.u_min, 0.0);
  EXPECT_EQ(p.offsets.u_max, 100.0);
}

// Deviation limits with an operating point: the absolute limits are u0 + them.
TEST(Lower, OperatingPointWithDeviationLimits) {
  LowerResult r = Lower(ParseText(R"({"qlcc": 1, "name": "t",
    "plant": {"tf": {"num": [2], "den": [10, 1]}, "operating_point": {"u0": 1.5, "y0": 3}},
    "actuator": {"saturation": {"min": -1, "max": 2}},
    "reference": {"step": {"max": 1}}, "controller": {"architecture": "servo"}})"));
  ASSERT_TRUE(r.problem.has_value());
  EXPECT_EQ(r.problem->offsets.u_min, 0.5);
  EXPECT_EQ(r.problem->offsets.u_max, 3.5);
}

TEST(Lower, OperatingPointInputOutsideTheRangeIsRefusedAtPlant) {
  LowerResult r = Lower(ParseText(R"({"qlcc": 1, "name": "t",
    "plant": {"tf": {"num": [2], "den": [10, 1]}, "operating_point": {"u0": 120, "y0": 240}},
    "actuator": {"range": {"min": 0, "max": 100}},
    "reference": {"step": {"max": 5}}, "controller": {"architecture": "servo"}})"));
  EXPECT_FALSE(r.problem.has_value());
  const std::string text = Render("t.json", r.diagnostics);
  EXPECT_NE(text.find("t.json: /plant: error: the operating point needs the input u0 = 120, outside the actuator "
                      "range [0, 100]"),
            std::string::npos)
      << text;
}

// The maglev's equations hold the ball at h0 = 2 cm with i0 = h0 sqrt(m g / kL)
// = 0.02 A (m g / kL = 1 with these parameters), so v0 = R i0 = 1.2 V; the
// output is h in mm: y0 = 20.
TEST(Lower, NonlinearPlantOperatingPointIsItsEquilibrium) {
  LowerResult r = Lower(ParseText(R"({"qlcc": 1, "name": "t",
    "plant": {"nonlinear": {"states": ["h", "w", "i"], "input": "v", "output": "h", "output_scale": 1000,
      "parameters": {"m": 0.00564, "R": 60, "L": 0.2822, "kL": 0.055272, "g": 9.8},
      "equations": {"h": "w", "w": "g - kL*(i/h)^2/m", "i": "(v - R*i)/L"}, "operating_point": {"h": 0.02}}},
    "actuator": {"range": {"min": 0, "max": 12}},
    "reference": {"step": {"max": 2}}, "controller": {"architecture": "servo"}})"));
  ASSERT_TRUE(r.problem.has_value()) << Render("t.json", r.diagnostics);
  const double v0 = 60.0 * 0.02 * std::sqrt(0.00564 * 9.8 / 0.055272);
  EXPECT_NEAR(r.problem->offsets.u0, v0, 1e-12);
  EXPECT_NEAR(r.problem->offsets.y0, 20.0, 1e-12);
  EXPECT_NEAR(r.problem->spec.saturation.min, -v0, 1e-12);
  EXPECT_NEAR(r.problem->spec.saturation.max, 12.0 - v0, 1e-12);
}

}  // namespace
}  // namespace qlcc
