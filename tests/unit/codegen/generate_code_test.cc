#include <cmath>
#include "compiler/codegen/generate_code.h"

#include <regex>

#include <gtest/gtest.h>

#include "compiler/codegen/fixed_point_step.h"
#include "compiler/codegen/float_step.h"
#include "compiler/codegen/manifest.h"
#include "tests/unit/codegen/golden_files.h"
#include "tests/unit/codegen/test_controllers.h"

namespace qlcc::codegen {
namespace {

using namespace qlcc::codegen::testing;

const Numeric kAllNumerics[] = {Numeric::kFloat32, Numeric::kFloat64, Numeric::kQ15, Numeric::kQ31};

std::string ErrorsOf(const CodegenResult& r) {
  std::string s;
  for (const auto& d : r.diagnostics.items()) s += d.pointer + ": " + d.code + ": " + d.message + "\n";
  return s;
}

// Golden files of every hand-made controller in every numeric type and
// fixed-point layout (the prefix names the case: tests/golden/codegen/<prefix>/).
TEST(GenerateCode, GoldenFiles) {
  for (const TestCase& tc : AllTestCases()) {
    const CodegenResult r = GenerateCode(tc.Input());
    ASSERT_FALSE(r.diagnostics.HasErrors()) << tc.prefix << "\n" << ErrorsOf(r);
    const std::string diff =
        CompareGolden(std::filesystem::path(QLCC_SOURCE_DIR) / "tests/golden/codegen" / tc.prefix, r.files);
    EXPECT_TRUE(diff.empty()) << tc.prefix << "\n" << diff;
  }
}

TEST(GenerateCode, TwoRendersAreByteIdentical) {
  for (Numeric numeric : kAllNumerics) {
    const auto a = GenerateCode(TestInput(AdrcFirstOrder(), "ctl", numeric));
    const auto b = GenerateCode(TestInput(AdrcFirstOrder(), "ctl", numeric));
    ASSERT_FALSE(a.diagnostics.HasErrors()) << ErrorsOf(a);
    EXPECT_EQ(a.files, b.files);
  }
}

TEST(GenerateCode, FilesOfTheManifest) {
  const auto f = GenerateCode(TestInput(PiBackCalculation(), "pi", Numeric::kFloat64));
  std::vector<std::string> names;
  for (const auto& [n, t] : f.files) names.push_back(n);
  EXPECT_EQ(names, (std::vector<std::string>{"CMakeLists.txt", "README.md", "codegen-model.json", "pi.c", "pi.h"}));
  const auto q = GenerateCode(TestInput(PiBackCalculation(), "pi", Numeric::kQ15));
  EXPECT_TRUE(q.files.count("qlcc_fixed.h"));
  EXPECT_EQ(q.files.at("codegen-model.json"), q.view_model.dump(2) + "\n");
  EXPECT_NE(q.files.at("CMakeLists.txt").find("add_library(pi STATIC pi.c)"), std::string::npos);
}

// plant.units label the signals' ranges in the README's table and the
// header's comment; without them the ranges are bare numbers.
TEST(GenerateCode, SignalRangesCarryThePlantUnits) {
  CodegenInput in = TestInput(PiBackCalculation(), "pi", Numeric::kQ15);
  const auto bare = GenerateCode(in);
  in.spec.plant.units = {"V", "mm"};
  const auto with = GenerateCode(in);
  const std::regex y_range(R"(`y` \| measurement \(input\) \| `int16_t` \| \[[-0-9.e+]+, [-0-9.e+]+\] mm \()");
  const std::regex u_range(R"(\[[-0-9.e+]+, [-0-9.e+]+\] V \(actuator limits\))");
  EXPECT_TRUE(std::regex_search(with.files.at("README.md"), y_range)) << with.files.at("README.md");
  for (const char* file : {"README.md", "pi.h"}) {
    EXPECT_TRUE(std::regex_search(with.files.at(file), u_range)) << file << ":\n" << with.files.at(file);
    EXPECT_FALSE(std::regex_search(bare.files.at(file), std::regex(R"(\] (mm|V) \()"))) << file;
  }
}

// Every symbol defined at file scope and every macro carries the prefix.
TEST(GenerateCode, EverySymbolCarriesThePrefix) {
  for (Numeric numeric : kAllNumerics) {
    const auto r = GenerateCode(TestInput(AdrcFirstOrder(), "ctl", numeric));
    for (const char* file : {"ctl.h", "ctl.c"}) {
      const std::string& text = r.files.at(file);
      std::smatch m;
      const std::regex define(R"(#define\s+(\w+))");
      for (auto it = std::sregex_iterator(text.begin(), text.end(), define); it != std::sregex_iterator(); ++it) {
        EXPECT_EQ((*it)[1].str().rfind("CTL_", 0), 0u) << file << ": " << (*it)[1];
      }
      // File-scope definitions start at column 0 with a type.
      const std::regex definition(R"(\n(?:static const |typedef struct|void |float |double |int16_t |int32_t )\s*(?:\w+ )?(\w+)[\[\( =])");
      for (auto it = std::sregex_iterator(text.begin(), text.end(), definition); it != std::sregex_iterator(); ++it) {
        EXPECT_EQ((*it)[1].str().rfind("ctl_", 0), 0u) << file << ": " << (*it)[0];
      }
      EXPECT_EQ(text.find("malloc"), std::string::npos);
    }
  }
}

TEST(GenerateCode, ForcedEmissionSaysSoInTheFirstLine) {
  CodegenInput in = TestInput(PiBackCalculation(), "pi", Numeric::kFloat32);
  in.forced = true;
  const auto r = GenerateCode(in);
  for (const char* file : {"pi.h", "pi.c"}) {
    EXPECT_EQ(r.files.at(file).rfind("/* WARNING: FORCED EMISSION", 0), 0u) << file;
  }
}

TEST(GenerateCode, Q15RefusesRangesThatDoNotFit) {
  CodegenInput in = TestInput(PiBackCalculation(), "pi", Numeric::kQ15);
  // 0.25 * 1e-4 * 1.0 = 2.5e-5 resolution over |y| <= 2: log2(2 / 2.5e-5) = 16.3 -> 18 bits.
  in.spec.specs.steady_state_error = 1e-4;
  const auto r = GenerateCode(in);
  ASSERT_TRUE(r.diagnostics.HasErrors());
  EXPECT_TRUE(r.files.empty());
  const auto& d = r.diagnostics.items().front();
  EXPECT_EQ(d.code, "range-does-not-fit");
  EXPECT_NE(d.message.find("y range [-2, 2] needs 18 bits"), std::string::npos) << d.message;
  EXPECT_NE(d.hint.find("q31"), std::string::npos);
  in.spec.implementation->numeric = Numeric::kQ31;
  in.spec.implementation->prefix = "pi";
  EXPECT_FALSE(GenerateCode(in).diagnostics.HasErrors());
}

// The deviation from the float64 loop is a figure, not a verdict: the
// shipped loop is judged by its own step figures (driver verification), so a
// q15 loop that follows float64 only to 1e-3 is realized and emitted.
TEST(GenerateCode, CommandDeviationIsReportedNotJudged) {
  const auto r = GenerateCode(TestInput(AdrcFirstOrder(), "adrc", Numeric::kQ15));
  ASSERT_FALSE(r.diagnostics.HasErrors());
  ASSERT_TRUE(r.loop.has_value());
  EXPECT_GT(r.loop->worst_u_deviation, 0.0);
  EXPECT_TRUE(r.loop->passed);
  EXPECT_FALSE(r.files.empty());
}

TEST(GenerateCode, FixedPointNeedsTheLoop) {
  CodegenInput in = TestInput(AdrcFirstOrder(), "adrc", Numeric::kQ31);
  in.plant.reset();
  const auto r = GenerateCode(in);
  ASSERT_TRUE(r.diagnostics.HasErrors());
  EXPECT_EQ(r.diagnostics.items().front().code, "codegen-needs-loop");
}

TEST(GenerateCode, BadPrefixes) {
  for (const char* bad : {"int", "9lives", "qlcc_ctl", "has space", "", "a_very_long_prefix_name_x"}) {
    const auto r = GenerateCode(TestInput(PiBackCalculation(), bad, Numeric::kFloat64));
    ASSERT_TRUE(r.diagnostics.HasErrors()) << bad;
    EXPECT_EQ(r.diagnostics.items().front().pointer, "/implementation/prefix");
  }
}

// The float64 step in C++ is bit-identical to the design stage's update (the
// contract of discrete_controller.h), which the C mirrors.
TEST(FloatStep, Float64IsTheDesignUpdateBitForBit) {
  for (const auto& tc : AllTestControllers()) {
    const auto c = tc.make();
    FloatStateSpaceStep<double> mine(c);
    ControllerState ref = InitControllerState(c, 0.3);
    mine.Init(0.3);
    for (int k = 0; k < 500; ++k) {
      const double r = k < 250 ? 1.0 : -0.7, y = 0.2 * std::sin(0.05 * k);
      ASSERT_EQ(mine.Step(r, y), ControllerUpdate(c, &ref, r, y).v) << tc.name << " " << k;
    }
  }
}

// The controller with an operating point: the emitted C's absolute r, y and
// command around u0 = 0.7, y0 = 3.25.
DiscreteController WithOperatingPoint(DiscreteController c) {
  c.offsets.u0 = 0.7;
  c.offsets.y0 = 3.25;
  c.offsets.u_min = c.limits.min + 0.7;
  c.offsets.u_max = c.limits.max + 0.7;
  return c;
}

// With an operating point the float step takes absolute values and returns
// the absolute command: the design's update shifted by the offsets, up to
// the rounding of the three additions (a few ulp of the absolute values), and
// u0 itself on a NaN.
TEST(FloatStep, WithAnOperatingPointIsTheDeviationUpdateShifted) {
  for (const auto& tc : AllTestControllers()) {
    const auto c = WithOperatingPoint(tc.make());
    FloatStateSpaceStep<double> mine(c);
    ControllerState ref = InitControllerState(c, 0.3);
    mine.Init(0.3 + 3.25);
    for (int k = 0; k < 500; ++k) {
      const double r = k < 250 ? 1.0 : -0.7, y = 0.2 * std::sin(0.05 * k);
      const double expected = ControllerUpdate(c, &ref, r, y).v + 0.7;
      ASSERT_NEAR(mine.Step(r + 3.25, y + 3.25), expected, 1e-12) << tc.name << " " << k;
    }
    EXPECT_EQ(mine.Step(std::nan(""), 3.25), 0.7) << tc.name;
    EXPECT_TRUE(mine.fault());
  }
}

// The fixed-point step with an operating point: at rest at y0 (r = y = y0)
// it returns u0 to the resolution of u, and over a run it follows the
// float64 update shifted by u0 as closely as the quantized loop check allows.
TEST(FixedPointStep, WithAnOperatingPointReturnsTheAbsoluteCommand) {
  for (Numeric numeric : {Numeric::kQ15, Numeric::kQ31}) {
    const auto c = WithOperatingPoint(AdrcFirstOrder());
    const CodegenResult r = GenerateCode(TestInput(c, "adrc", numeric));
    ASSERT_FALSE(r.diagnostics.HasErrors()) << ErrorsOf(r);
    ASSERT_TRUE(r.fixed_point && r.fixed_point->has_offsets);
    const double lsb = std::ldexp(1.0, -r.fixed_point->u.frac_bits);
    FixedPointStep model(*r.fixed_point);
    model.InitReal(3.25);
    EXPECT_NEAR(model.StepReal(3.25, 3.25), 0.7, 2 * lsb) << NumericName(numeric);
    // The absolute formats hold y0 plus the declared ranges.
    EXPECT_GE(std::ldexp(std::ldexp(1.0, r.fixed_point->word_bits - 1), -r.fixed_point->y.frac_bits), 3.25);
    EXPECT_NE(r.files.at("adrc.h").find("#define ADRC_U0_RAW"), std::string::npos);
    ASSERT_TRUE(r.loop);
    EXPECT_TRUE(r.loop->passed) << r.loop->failure;
  }
}

TEST(GenerateCode, ReportFiguresForTheLoop) {
  const auto r = GenerateCode(TestInput(AdrcFirstOrder(), "adrc", Numeric::kQ31));
  ASSERT_TRUE(r.loop);
  EXPECT_TRUE(r.loop->passed);
  EXPECT_TRUE(r.loop->poles_checked);
  // q31 coefficients move the poles by ~1e-9: the radii agree to 1e-6.
  EXPECT_NEAR(r.loop->spectral_radius_quantized, r.loop->spectral_radius_reference, 1e-6);
  EXPECT_LT(r.loop->spectral_radius_reference, 1.0);
  EXPECT_EQ(r.view_model["numeric"], "q31");
  EXPECT_EQ(r.state_bytes, 8);
}

// Every signal's format with its bound in the report: r, y and u from the
// declared ranges (TestSpec: a step of 1, no implementation ranges) and the
// actuator limits [-1.5, 1.5]; each format the largest f with bound 2^f
// inside the word (FracBitsForBound).
TEST(GenerateCode, EverySignalHasItsBound) {
  const auto r = GenerateCode(TestInput(AdrcFirstOrder(), "adrc", Numeric::kQ31));
  ASSERT_TRUE(r.fixed_point);
  const FixedSignal signals[3] = {r.fixed_point->r, r.fixed_point->y, r.fixed_point->u};
  const SignalRanges ranges =
      ResolveSignalRanges(TestSpec("adrc", Numeric::kQ31).implementation, TestSpec("adrc", Numeric::kQ31).reference, Limits());
  const double expected[3] = {ranges.r.max_abs(), ranges.y.max_abs(), 1.5};
  const char* names[3] = {"r", "y", "u"};
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(signals[i].name, names[i]);
    EXPECT_DOUBLE_EQ(signals[i].bound, expected[i]) << names[i];
    const int f = signals[i].frac_bits;
    EXPECT_EQ(f, FracBitsForBound(expected[i], 1.0, 32)) << names[i];
    EXPECT_LE(expected[i] * std::ldexp(1.0, f), 2147483647.0) << names[i];
    EXPECT_GT(expected[i] * std::ldexp(1.0, f + 1), 2147483647.0) << names[i];
  }
}

// A controller with empty limits is refused at the spec's field of the limits.
TEST(GenerateCode, EmptyLimitsAreReportedAtTheActuatorSaturation) {
  CodegenInput input = TestInput(AdrcFirstOrder(), "adrc", Numeric::kFloat64);
  input.controller.limits = {1.0, 1.0};
  const CodegenResult r = GenerateCode(input);
  ASSERT_TRUE(r.diagnostics.HasErrors());
  bool found = false;
  for (const Diagnostic& d : r.diagnostics.items())
    if (d.code == "codegen-limits") found = d.pointer == "/actuator/saturation";
  EXPECT_TRUE(found) << ErrorsOf(r);
  EXPECT_TRUE(r.files.empty());
}

}  // namespace
}  // namespace qlcc::codegen
