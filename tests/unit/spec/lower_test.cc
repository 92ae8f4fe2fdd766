#include "compiler/spec/problem.h"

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

}  // namespace
}  // namespace qlcc
