// Back-to-back on the maglev example's own designs: examples/maglev/maglev.json
// (servo, q31) and its variants tests/compile/cases/maglev-*.json (servo and
// ADRC in float32, float64, q15, q31), each compiled once by the pipeline
// qlcc compile runs (the fixture example_fixture.cc: the emitted files and
// the compiler's loop scenarios recorded on the plant sampled exactly). The
// emitted C, built strictly with gcc and clang, replays those scenarios:
//   float64  equals the design stage's update to 1e-9 relative, per sample;
//   float32  bit-identical to the C++ float32 model (codegen/float_step.h,
//            the arithmetic the verdict simulates), and within 1e-4 of the
//            actuator range of the float64 loop;
//   q15/q31  bit-identical to the C++ fixed-point model, and within the
//            worst deviation from float64 the codegen report states;
// and the fixed-point states stay bounded at the extreme declared inputs.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/codegen/codegen_harness.h"

namespace qlcc::codegen {
namespace {

using namespace qlcc::codegen::testing;

struct FixtureCase {
  Case c;
  double actuator_range = 0.0;
  double worst_u_deviation = 0.0;
};

Numeric NumericNamed(const std::string& name) {
  if (name == "float32") return Numeric::kFloat32;
  if (name == "float64") return Numeric::kFloat64;
  return name == "q15" ? Numeric::kQ15 : Numeric::kQ31;
}

// The fixture's replay of one variant (OUT/<name>/b2b/).
FixtureCase LoadFixtureCase(const std::string& name) {
  FixtureCase f;
  const fs::path dir = fs::path(CODEGEN_FIXTURE_DIR) / name / "b2b";
  const nlohmann::json e = nlohmann::json::parse(Read(dir / "expected.json"));
  f.c.prefix = e.at("prefix");
  f.c.numeric = NumericNamed(e.at("numeric"));
  f.c.dir = dir;
  f.c.expected = e.at("expected").get<std::vector<double>>();
  f.c.reference = e.at("reference").get<std::vector<double>>();
  f.c.model_real = e.at("model_real").get<std::vector<double>>();
  f.c.u_lsb = e.at("u_lsb");
  f.actuator_range = e.at("actuator_range");
  f.worst_u_deviation = e.at("worst_u_deviation");
  return f;
}

class MaglevBackToBack : public ::testing::TestWithParam<const char*> {};

TEST_P(MaglevBackToBack, EmittedCReproducesTheCompilersLoop) {
  RequireTool(TOOL_GCC, "gcc");
  RequireTool(TOOL_CLANG, "clang");
  const FixtureCase f = LoadFixtureCase(GetParam());
  const Case& c = f.c;
  ASSERT_FALSE(c.prefix.empty());
  ASSERT_FALSE(c.expected.empty());

  for (const char* cc : {TOOL_GCC, TOOL_CLANG}) {
    const fs::path exe = c.dir / ("driver_" + fs::path(cc).filename().string());
    // Strict, warnings as errors, and linked without -lm.
    const RunResult build = RunCommand(fmt::format("{} {} -O2 -I{} {} {} -o {}", cc, kStrict, c.dir.string(),
                                                   (c.dir / "driver.c").string(), (c.dir / (c.prefix + ".c")).string(),
                                                   exe.string()));
    ASSERT_EQ(build.status, 0) << GetParam() << " with " << cc << ":\n" << build.out;
    const RunResult run = RunCommand(exe.string());
    ASSERT_EQ(run.status, 0) << run.out.substr(0, 2000);
    std::string tail;
    const std::vector<double> got = ParseOutputs(run.out, IsFixed(c.numeric), &tail);
    ASSERT_EQ(tail, "end");
    ASSERT_EQ(got.size(), c.expected.size());
    const ReplayDeviation dev = CompareReplay(c, got);
    // float64: every sample within 1e-9 relative of the design stage's update.
    EXPECT_EQ(dev.first_float64_miss, -1) << GetParam() << " with " << cc << ": first sample beyond 1e-9 relative";
    switch (c.numeric) {
      case Numeric::kFloat64:
        break;  // per sample above
      case Numeric::kFloat32:
        // The verdict is the float32 model's (codegen/float_step.h): the C
        // must be it bit for bit on the same inputs.
        EXPECT_EQ(dev.worst_model, 0.0) << GetParam() << " with " << cc << ": not bit-identical to the float32 model";
        EXPECT_LE(dev.worst_reference, 1e-4 * f.actuator_range) << GetParam() << " with " << cc;
        break;
      case Numeric::kQ15:
      case Numeric::kQ31:
        EXPECT_EQ(dev.worst_model, 0.0) << GetParam() << " with " << cc << ": not bit-identical to the C++ model";
        EXPECT_LE(dev.worst_reference, f.worst_u_deviation) << GetParam() << " with " << cc;
        break;
    }
    // The loop must move: a controller stuck at one command proves nothing.
    std::vector<double> distinct = got;
    std::sort(distinct.begin(), distinct.end());
    EXPECT_GT(std::unique(distinct.begin(), distinct.end()) - distinct.begin(), 100) << GetParam();
    std::printf("[ b2b  ] %-24s %-5s %zu samples, worst |u - u_float64| = %.3g\n", GetParam(),
                fs::path(cc).filename().c_str(), got.size(), dev.worst_reference);
  }
}

INSTANTIATE_TEST_SUITE_P(Examples, MaglevBackToBack,
                         ::testing::Values("maglev", "maglev-servo-float32", "maglev-servo-float64", "maglev-servo-q15",
                                           "maglev-adrc-float32", "maglev-adrc-float64", "maglev-adrc-q15",
                                           "maglev-adrc-q31", "maglev-pid-float32", "maglev-pid-float64",
                                           "maglev-pid-q15", "maglev-pid-q31", "maglev-servo-delay-float32"),
                         [](const ::testing::TestParamInfo<const char*>& info) {
                           std::string name = info.param;
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

// The extreme declared inputs cause no overflow: the emitted fixed-point C is
// driven by r and y at the corners of their declared ranges (y0 +- max|r|,
// y0 +- max|y|, report.json's input_box_raw; extremes.c.in), held, alternated at several periods and switched
// at random, after bumpless starts at both ends of y. Every state whose
// bound is a peak-to-peak (l1) gain stays inside that bound (before the
// headroom, plus a few LSBs of quantization per step), and no state store
// reaches the rail of its word.
class MaglevFixedPointExtremes : public ::testing::TestWithParam<const char*> {};

TEST_P(MaglevFixedPointExtremes, StatesStayInsideTheirBounds) {
  RequireTool(TOOL_GCC, "gcc");
  const fs::path dir = fs::path(CODEGEN_FIXTURE_DIR) / GetParam();
  const nlohmann::json report = nlohmann::json::parse(Read(dir / "report.json"));
  const nlohmann::json model = nlohmann::json::parse(Read(dir / "codegen-model.json"));
  const std::string prefix = model.at("prefix"), type = model.at("c_type");
  const nlohmann::json& fx = report.at("codegen").at("fixed_point");
  const nlohmann::json& box = fx.at("input_box_raw");
  std::string driver = Read(fs::path(QLCC_SOURCE_DIR) / "tests/codegen/extremes.c.in");
  for (const auto& [from, to] : {std::pair<std::string, std::string>{"@PREFIX@", prefix}, {"@TYPE@", type}}) {
    for (size_t at = driver.find(from); at != std::string::npos; at = driver.find(from, at + to.size()))
      driver.replace(at, from.size(), to);
  }
  const fs::path work = dir / "extremes";
  Write(work / "extremes.c", driver);
  const fs::path exe = work / "extremes";
  const RunResult build =
      RunCommand(fmt::format("{} -std=c99 -O2 -DR_LO={} -DR_HI={} -DY_LO={} -DY_HI={} -I{} {} {} -o {}", TOOL_GCC,
                             box.at("r")[0].get<long long>(), box.at("r")[1].get<long long>(),
                             box.at("y")[0].get<long long>(), box.at("y")[1].get<long long>(), dir.string(),
                             (work / "extremes.c").string(), (dir / (prefix + ".c")).string(), exe.string()));
  ASSERT_EQ(build.status, 0) << build.out;
  const RunResult run = RunCommand(exe.string());
  ASSERT_EQ(run.status, 0) << run.out;
  std::istringstream out(run.out);
  const nlohmann::json& states = fx.at("states");
  for (const nlohmann::json& st : states) {
    long peak = 0, at_rail = 0;
    out >> peak >> at_rail;
    const std::string name = st.at("name");
    const int frac = st.at("frac_bits");
    EXPECT_EQ(at_rail, 0) << GetParam() << " " << name << ": a state store reached the rail";
    if (st.at("bound_source").get<std::string>().rfind("peak-to-peak gain", 0) != 0) continue;  // bounded by anti-windup
    const double real_peak = std::ldexp(static_cast<double>(peak), -frac);
    EXPECT_LE(real_peak, st.at("bound").get<double>() + 64 * std::ldexp(1.0, -frac)) << GetParam() << " " << name;
    std::printf("[ ext  ] %-22s %-6s peak %-10.4g bound %-10.4g\n", GetParam(), name.c_str(), real_peak,
                st.at("bound").get<double>());
  }
  long steps = 0;
  std::string end;
  out >> steps >> end;
  EXPECT_EQ(end, "end");
  EXPECT_EQ(steps, 2 * (4 * 3000 + 6 * 6000 + 20000)) << "the sequence ran whole";
}

INSTANTIATE_TEST_SUITE_P(Examples, MaglevFixedPointExtremes,
                         ::testing::Values("maglev", "maglev-servo-q15", "maglev-adrc-q15", "maglev-adrc-q31",
                                           "maglev-pid-q15", "maglev-pid-q31"),
                         [](const ::testing::TestParamInfo<const char*>& info) {
                           std::string name = info.param;
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

}  // namespace
}  // namespace qlcc::codegen
