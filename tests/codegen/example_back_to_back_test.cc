// Back-to-back on the maglev example's own designs: examples/maglev/maglev.json
// (servo, q31) and its variants tests/compile/cases/maglev-*.json (servo and
// ADRC in float32, float64, q15, q31). Each case runs the pipeline `qlcc
// compile` runs (driver::RunCompilePipeline), compiles the emitted C strictly
// with gcc and clang, and replays the compiler's loop scenarios, on the plant
// discretized exactly by zero-order hold, through it:
//   float64  equals the design stage's update to 1e-9 relative, per sample;
//   float32  within 1e-4 of the actuator range of the float64 loop;
//   q15/q31  bit-identical to the C++ fixed-point model, and within the
//            worst deviation from float64 the codegen report states;
// and the fixed-point states at the extreme declared inputs (below).
#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "compiler/driver/compile_pipeline.h"
#include "compiler/lti/discretize.h"
#include "compiler/spec/parse_spec.h"
#include "compiler/spec/problem.h"
#include "tests/codegen/codegen_harness.h"

namespace qlcc::codegen {
namespace {

using namespace qlcc::codegen::testing;

struct ExampleCase {
  Case c;
  double actuator_range = 0.0;
};

// The spec compiled by the pipeline qlcc compile runs, its C written and its
// loop scenarios recorded against the plant sampled exactly.
ExampleCase MakeExampleCase(const std::string& spec_path) {
  ExampleCase e;
  const std::string text = Read(fs::path(QLCC_SOURCE_DIR) / spec_path);
  const ParseResult parsed = ParseSpec(text);
  EXPECT_TRUE(parsed.spec.has_value()) << spec_path;
  if (!parsed.spec) return e;
  const LowerResult lowered = Lower(*parsed.spec);
  EXPECT_TRUE(lowered.problem.has_value()) << spec_path;
  if (!lowered.problem) return e;
  const Problem& problem = *lowered.problem;
  driver::CompileOptions options;
  options.spec_text = text;
  options.measure_target_size = false;
  const driver::CompileRun run = driver::RunCompilePipeline(problem, options);
  EXPECT_EQ(run.exit_code(), 0) << spec_path;
  if (!run.results.code_emitted) return e;
  const DiscreteController& controller = *run.results.design->controller;
  const lti::DiscreteStateSpace zoh = lti::DiscretizeZoh(problem.plant_ss, controller.sample_time);
  const std::string prefix = parsed.spec->implementation->prefix;
  const std::string name = fs::path(spec_path).stem().string();
  e.c = MakeCaseFromGenerated(*run.results.codegen, controller, parsed.spec->reference,
                              parsed.spec->implementation->numeric, DiscretePlant{zoh.A, zoh.B.col(0), zoh.C.row(0)},
                              prefix, fs::path(CODEGEN_WORK_DIR) / "examples" / name);
  e.actuator_range = parsed.spec->saturation.max - parsed.spec->saturation.min;
  return e;
}

class MaglevBackToBack : public ::testing::TestWithParam<const char*> {};

TEST_P(MaglevBackToBack, EmittedCReproducesTheCompilersLoop) {
  RequireTool(TOOL_GCC, "gcc");
  RequireTool(TOOL_CLANG, "clang");
  const ExampleCase e = MakeExampleCase(GetParam());
  const Case& c = e.c;
  ASSERT_FALSE(c.prefix.empty());
  ASSERT_FALSE(c.generated.diagnostics.HasErrors()) << GetParam();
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
    const double worst_model = dev.worst_model, worst_reference = dev.worst_reference;
    // float64: every sample within 1e-9 relative of the design stage's update.
    EXPECT_EQ(dev.first_float64_miss, -1) << GetParam() << " with " << cc << ": first sample beyond 1e-9 relative";
    switch (c.numeric) {
      case Numeric::kFloat64:
        break;  // per sample above
      case Numeric::kFloat32:
        EXPECT_LE(worst_reference, 1e-4 * e.actuator_range) << GetParam() << " with " << cc;
        break;
      case Numeric::kQ15:
      case Numeric::kQ31:
        EXPECT_EQ(worst_model, 0.0) << GetParam() << " with " << cc << ": not bit-identical to the C++ model";
        ASSERT_TRUE(c.generated.loop.has_value());
        EXPECT_LE(worst_reference, c.generated.loop->worst_u_deviation) << GetParam() << " with " << cc;
        break;
    }
    // The loop must move: a controller stuck at one command proves nothing.
    std::vector<double> distinct = got;
    std::sort(distinct.begin(), distinct.end());
    EXPECT_GT(std::unique(distinct.begin(), distinct.end()) - distinct.begin(), 100) << GetParam();
    std::printf("[ b2b  ] %-40s %-5s %zu samples, worst |u - u_float64| = %.3g\n", GetParam(),
                fs::path(cc).filename().c_str(), got.size(), worst_reference);
  }
}

// The extreme declared inputs cause no overflow. The
// fixed-point model of the emitted C (bit-identical to it: the test above)
// is driven by r and y at the corners of their declared ranges (+-max|r|,
// +-max|y|), held, alternated at several periods and switched at random
// (fixed seed), after bumpless starts at both ends of y. Every state whose
// bound is a peak-to-peak (l1) gain must stay inside that bound (before the
// headroom), and no state store may saturate.
class MaglevFixedPointExtremes : public ::testing::TestWithParam<const char*> {};

TEST_P(MaglevFixedPointExtremes, StatesStayInsideTheirBounds) {
  const ExampleCase e = MakeExampleCase(GetParam());
  ASSERT_TRUE(e.c.generated.fixed_point.has_value()) << GetParam();
  const FixedPointRealization& fx = *e.c.generated.fixed_point;
  const double r_max = fx.r.bound, y_max = fx.y.bound;
  FixedPointStep model(fx);
  std::vector<double> peak(fx.states.size(), 0.0);
  long steps = 0;
  auto step = [&](double r, double y) {
    model.StepReal(r, y);
    ++steps;
    for (size_t i = 0; i < fx.states.size(); ++i)
      peak[i] = std::max(peak[i], std::abs(DequantizeSignal(model.state()[i], fx.states[i].frac_bits)));
  };
  const double corners[4][2] = {{r_max, y_max}, {r_max, -y_max}, {-r_max, y_max}, {-r_max, -y_max}};
  std::mt19937_64 rng(20261212);
  for (double y0 : {y_max, -y_max}) {
    for (const auto& corner : corners) {
      model.Reset();
      model.InitReal(y0);
      for (int k = 0; k < 3000; ++k) step(corner[0], corner[1]);
    }
    for (int period : {1, 2, 5, 17, 50, 400}) {
      model.Reset();
      model.InitReal(y0);
      for (int k = 0; k < 6000; ++k) {
        const auto& corner = corners[(k / period) % 4];
        step(corner[0], corner[1]);
      }
    }
    model.Reset();
    model.InitReal(y0);
    for (int k = 0; k < 20000; ++k) {
      const auto& corner = corners[rng() % 4];
      step(corner[0], corner[1]);
    }
  }
  EXPECT_EQ(model.state_saturations(), 0) << GetParam();
  for (size_t i = 0; i < fx.states.size(); ++i) {
    const FixedSignal& st = fx.states[i];
    if (st.bound_source.rfind("peak-to-peak gain", 0) != 0) continue;  // marginal: bounded by anti-windup
    // Quantization adds at most a few LSBs per step over the real bound.
    EXPECT_LE(peak[i], st.bound + 64 * std::ldexp(1.0, -st.frac_bits)) << GetParam() << " " << st.name;
    std::printf("[ ext  ] %-44s %-6s peak %-10.4g bound %-10.4g (%ld steps)\n", GetParam(), st.name.c_str(), peak[i],
                st.bound, steps);
  }
}

INSTANTIATE_TEST_SUITE_P(Examples, MaglevFixedPointExtremes,
                         ::testing::Values("examples/maglev/maglev.json", "tests/compile/cases/maglev-servo-q15.json",
                                           "tests/compile/cases/maglev-adrc-q15.json",
                                           "tests/compile/cases/maglev-adrc-q31.json"),
                         [](const ::testing::TestParamInfo<const char*>& info) {
                           std::string name = fs::path(info.param).stem().string();
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

INSTANTIATE_TEST_SUITE_P(
    Examples, MaglevBackToBack,
    ::testing::Values("examples/maglev/maglev.json", "tests/compile/cases/maglev-servo-float32.json",
                      "tests/compile/cases/maglev-servo-float64.json", "tests/compile/cases/maglev-servo-q15.json",
                      "tests/compile/cases/maglev-adrc-float32.json", "tests/compile/cases/maglev-adrc-float64.json",
                      "tests/compile/cases/maglev-adrc-q15.json", "tests/compile/cases/maglev-adrc-q31.json"),
    [](const ::testing::TestParamInfo<const char*>& info) {
      std::string name = fs::path(info.param).stem().string();
      std::replace(name.begin(), name.end(), '-', '_');
      return name;
    });

}  // namespace
}  // namespace qlcc::codegen
