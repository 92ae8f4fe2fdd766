// The emitted C on real toolchains: strict host compiles with gcc and clang,
// back-to-back replay of the compiler's closed-loop runs through the
// compiled controller, and the same replay on a Cortex-M4 under QEMU.
//
// Each case: the hand-made controller (tests/unit/codegen/test_controllers.h)
// in one numeric type. GenerateCode's own verification runs (the default
// scenarios on the plant) are repeated with the C++ model of what the C
// computes, recorded as (r, y) inputs, compiled into a small driver with the
// emitted files, and the driver's commands compared with the model's.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <sys/wait.h>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "compiler/codegen/fixed_point_step.h"
#include "compiler/codegen/float_step.h"
#include "compiler/codegen/generate_code.h"
#include "compiler/codegen/manifest.h"
#include "compiler/codegen/number_format.h"
#include "tests/unit/codegen/test_controllers.h"

namespace qlcc::codegen {
namespace {

using namespace qlcc::codegen::testing;
namespace fs = std::filesystem;

struct RunResult {
  int status = -1;
  std::string out;
};

RunResult RunCommand(const std::string& command) {
  RunResult r;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return r;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, pipe)) > 0) r.out.append(buf, n);
  const int status = pclose(pipe);
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

void Write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

std::string Read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

const char* kStrict = "-std=c99 -Wall -Wextra -Wconversion -Wshadow -pedantic -Werror";

bool IsFixed(Numeric n) { return n == Numeric::kQ15 || n == Numeric::kQ31; }

// A generated case on disk, with its recorded inputs and expected commands.
struct Case {
  std::string prefix;
  Numeric numeric;
  fs::path dir;
  CodegenResult generated;
  std::vector<double> expected;   // the model's commands (real units; raw for fixed)
  std::vector<double> reference;  // the float64 loop's commands (real units)
  std::vector<double> model_real; // the model's commands in real units
  double u_lsb = 0.0;             // fixed: resolution of u
};

Case MakeCase(const NamedController& tc, Numeric numeric, const std::string& area) {
  Case c;
  c.numeric = numeric;
  c.prefix = tc.name + "_" + NumericName(numeric);
  c.dir = fs::path(CODEGEN_WORK_DIR) / area / c.prefix;
  const CodegenInput input = TestInput(tc.make(), c.prefix, numeric);
  c.generated = GenerateCode(input);
  if (c.generated.diagnostics.HasErrors()) return c;
  fs::remove_all(c.dir);
  for (const auto& [name, text] : c.generated.files) Write(c.dir / name, text);

  const design::DiscreteController& ctl = input.controller;
  const ClosedLoopRunner runner = MakeDiscretePlantRunner(*input.plant, DefaultLoopScenarios(input.spec.reference, 2000));
  // Float64 reference: the design stage's update.
  design::ControllerState ref_state;
  const ControllerCallable reference{[&](double y0) { ref_state = design::InitControllerState(ctl, y0); },
                                     [&](double r, double y) { return design::ControllerUpdate(ctl, &ref_state, r, y).v; }};
  const std::vector<LoopTrace> ref_traces = runner(reference);

  std::vector<LoopTrace> traces;
  std::optional<FixedPointStep> fixed_model;
  std::optional<FloatStateSpaceStep<float>> float_model;
  if (IsFixed(numeric)) {
    fixed_model.emplace(*c.generated.fixed_point);
    traces = runner({[&](double y0) { fixed_model->Reset(); fixed_model->InitReal(y0); },
                     [&](double r, double y) { return fixed_model->StepReal(r, y); }});
    c.u_lsb = std::ldexp(1.0, -c.generated.fixed_point->u.frac_bits);
  } else if (numeric == Numeric::kFloat32) {
    float_model.emplace(ctl);
    traces = runner({[&](double y0) { float_model->Reset(); float_model->Init(static_cast<float>(y0)); },
                     [&](double r, double y) {
                       return static_cast<double>(float_model->Step(static_cast<float>(r), static_cast<float>(y)));
                     }});
  } else {
    traces = ref_traces;
  }

  // inputs.h: rows {first-of-run flag, r, y} in the controller's type.
  const auto& fx = c.generated.fixed_point;
  const std::string type = numeric == Numeric::kFloat32 ? "float"
                           : numeric == Numeric::kFloat64 ? "double"
                           : numeric == Numeric::kQ15     ? "int16_t" : "int32_t";
  auto literal = [&](double v, int frac) {
    if (IsFixed(numeric)) return FormatIntLiteral(QuantizeSignal(v, frac, fx->word_bits), fx->word_bits);
    return numeric == Numeric::kFloat32 ? FormatFloatLiteral(v) : FormatDoubleLiteral(v);
  };
  std::string rows;
  int count = 0;
  for (size_t run = 0; run < traces.size(); ++run) {
    const LoopTrace& t = traces[run];
    for (size_t k = 0; k < t.u.size(); ++k, ++count) {
      rows += fmt::format("  {{{}, {}, {}}},\n", k == 0 ? 1 : 0, literal(t.r[k], fx ? fx->r.frac_bits : 0),
                          literal(t.y[k], fx ? fx->y.frac_bits : 0));
      c.model_real.push_back(t.u[k]);
      c.expected.push_back(IsFixed(numeric) ? static_cast<double>(QuantizeSignal(t.u[k], fx->u.frac_bits, fx->word_bits))
                                            : t.u[k]);
      c.reference.push_back(ref_traces[run].u[k]);
    }
  }
  Write(c.dir / "inputs.h",
        fmt::format("#include <stdint.h>\nstatic const int kCount = {};\nstatic const {} kInputs[{}][3] = {{\n{}}};\n",
                    count, type, count, rows));
  std::string driver = Read(CODEGEN_DRIVER);
  auto replace_all = [&driver](const std::string& from, const std::string& to) {
    for (size_t at = driver.find(from); at != std::string::npos; at = driver.find(from, at + to.size())) {
      driver.replace(at, from.size(), to);
    }
  };
  replace_all("@PREFIX@", c.prefix);
  replace_all("@TYPE@", type);
  replace_all("@PRINT@", IsFixed(numeric) ? "printf(\"%ld\\n\", (long)u)" : "print_value((double)u)");
  Write(c.dir / "driver.c", driver);
  return c;
}

// Each test writes its own folder (ctest may run the tests in parallel).
std::vector<Case> AllCases(const std::string& area) {
  std::vector<Case> v;
  for (const auto& tc : AllTestControllers()) {
    for (Numeric n : {Numeric::kFloat32, Numeric::kFloat64, Numeric::kQ15, Numeric::kQ31}) v.push_back(MakeCase(tc, n, area));
  }
  return v;
}

std::vector<double> ParseOutputs(const std::string& out, bool fixed, std::string* tail) {
  std::vector<double> values;
  std::istringstream in(out);
  std::string line;
  while (std::getline(in, line)) {
    if (line == "end") {
      *tail = "end";
      break;
    }
    if (fixed) {
      values.push_back(static_cast<double>(std::stoll(line)));
    } else {
      const uint64_t bits = std::stoull(line, nullptr, 16);
      double v;
      std::memcpy(&v, &bits, sizeof v);
      values.push_back(v);
    }
  }
  return values;
}

void RequireTool(const char* path, const char* package) {
  ASSERT_TRUE(path[0] != '\0') << "tool not found at configure time: install the Debian package '"
                               << package << "' (make setup)";
}

TEST(EmittedC, CompilesStrictWithGccAndClangAndNeedsNoLibrary) {
  RequireTool(TOOL_GCC, "gcc");
  RequireTool(TOOL_CLANG, "clang");
  RequireTool(TOOL_NM, "binutils");
  for (const Case& c : AllCases("compile")) {
    ASSERT_FALSE(c.generated.diagnostics.HasErrors()) << c.prefix;
    for (const char* cc : {TOOL_GCC, TOOL_CLANG}) {
      const fs::path obj = c.dir / (fs::path(cc).filename().string() + ".o");
      const RunResult r = RunCommand(fmt::format("{} {} -O2 -c {} -o {}", cc, kStrict, (c.dir / (c.prefix + ".c")).string(), obj.string()));
      EXPECT_EQ(r.status, 0) << c.prefix << " with " << cc << ":\n" << r.out;
      // No undefined symbol at all: no libm, no libc, nothing to link.
      const RunResult nm = RunCommand(fmt::format("{} -u {}", TOOL_NM, obj.string()));
      EXPECT_EQ(nm.status, 0);
      EXPECT_EQ(nm.out, "") << c.prefix << " with " << cc << " needs:\n" << nm.out;
    }
    // The header is usable from C++ too (extern "C").
    Write(c.dir / "use_from.cc", fmt::format("#include \"{}.h\"\nint main() {{ {}_state_t s; (void)s; return 0; }}\n",
                                             c.prefix, c.prefix));
    const RunResult cxx = RunCommand(fmt::format("{} -x c++ -std=c++17 -Wall -Werror -fsyntax-only -I{} {}", TOOL_CLANG,
                                                 c.dir.string(), (c.dir / "use_from.cc").string()));
    EXPECT_EQ(cxx.status, 0) << c.prefix << ":\n" << cxx.out;
  }
}

// Host back-to-back: the compiled C replays the recorded closed-loop inputs.
TEST(EmittedC, BackToBackOnTheHost) {
  RequireTool(TOOL_GCC, "gcc");
  for (const Case& c : AllCases("host")) {
    ASSERT_FALSE(c.generated.diagnostics.HasErrors()) << c.prefix;
    const fs::path exe = c.dir / "driver_host";
    // Linked without -lm: the controller needs no libm.
    const RunResult build = RunCommand(fmt::format("{} {} -O2 -I{} {} {} -o {}", TOOL_GCC, kStrict, c.dir.string(),
                                            (c.dir / "driver.c").string(), (c.dir / (c.prefix + ".c")).string(), exe.string()));
    ASSERT_EQ(build.status, 0) << c.prefix << ":\n" << build.out;
    const RunResult run = RunCommand(exe.string());
    ASSERT_EQ(run.status, 0) << run.out;
    std::string tail;
    const std::vector<double> got = ParseOutputs(run.out, IsFixed(c.numeric), &tail);
    ASSERT_EQ(tail, "end");
    ASSERT_EQ(got.size(), c.expected.size());
    double worst_model = 0.0, worst_reference = 0.0;
    for (size_t k = 0; k < got.size(); ++k) {
      const double real = IsFixed(c.numeric) ? got[k] * c.u_lsb : got[k];
      worst_model = std::max(worst_model, std::abs(got[k] - c.expected[k]));
      worst_reference = std::max(worst_reference, std::abs(real - c.reference[k]));
      if (c.numeric == Numeric::kFloat64) {
        ASSERT_LE(std::abs(got[k] - c.reference[k]), 1e-9 * std::max(1.0, std::abs(c.reference[k]))) << c.prefix << " k=" << k;
      }
    }
    switch (c.numeric) {
      case Numeric::kFloat64:
        break;  // checked per sample above, against the design stage's update
      case Numeric::kFloat32:
        // The float32 loop vs the float64 loop: 1e-4 of the actuator range (3).
        EXPECT_LE(worst_reference, 1e-4 * 3.0) << c.prefix;
        EXPECT_LE(worst_model, 1e-6) << c.prefix;  // same arithmetic as the C++ float model
        break;
      case Numeric::kQ15:
      case Numeric::kQ31:
        EXPECT_EQ(worst_model, 0.0) << c.prefix << ": not bit-identical to the C++ model";
        // Within the bound the codegen report states.
        EXPECT_LE(worst_reference, c.generated.loop->worst_u_deviation) << c.prefix;
        break;
    }
    std::printf("[ host ] %-14s worst |u - u_float64| = %.3g\n", c.prefix.c_str(), worst_reference);
  }
}

TEST(EmittedC, RunsOnCortexM4UnderQemu) {
  RequireTool(TOOL_ARM_GCC, "gcc-arm-none-eabi");
  RequireTool(TOOL_ARM_SIZE, "binutils-arm-none-eabi");
  RequireTool(TOOL_QEMU_ARM, "qemu-system-arm");
  const std::string arm_flags =
      "-Os -mthumb -mcpu=cortex-m4 -mfloat-abi=hard -mfpu=fpv4-sp-d16 -ffunction-sections";
  for (const Case& c : AllCases("qemu")) {
    ASSERT_FALSE(c.generated.diagnostics.HasErrors()) << c.prefix;
    const fs::path obj = c.dir / "arm.o";
    const RunResult compile = RunCommand(fmt::format("{} {} {} -c {} -o {}", TOOL_ARM_GCC, kStrict, arm_flags,
                                              (c.dir / (c.prefix + ".c")).string(), obj.string()));
    ASSERT_EQ(compile.status, 0) << c.prefix << ":\n" << compile.out;
    const RunResult size = RunCommand(fmt::format("{} {}", TOOL_ARM_SIZE, obj.string()));
    ASSERT_EQ(size.status, 0);
    std::istringstream sizes(size.out.substr(size.out.find('\n') + 1));
    long text = 0, data = 0, bss = 0;
    sizes >> text >> data >> bss;
    std::printf("[ size ] %-14s .text %ld .data %ld .bss %ld (arm-none-eabi-size, -Os)\n", c.prefix.c_str(), text, data, bss);
    EXPECT_EQ(data, 0) << "no mutable globals";
    EXPECT_EQ(bss, 0) << "no mutable globals";

    const fs::path elf = c.dir / "test.elf";
    const RunResult link = RunCommand(fmt::format(
        "{} -std=c99 {} --specs=rdimon.specs -nostartfiles -T {}/mps2_an386.ld -I{} {}/startup.c {} {} -o {}",
        TOOL_ARM_GCC, arm_flags, CODEGEN_ARM_DIR, c.dir.string(), CODEGEN_ARM_DIR, (c.dir / "driver.c").string(),
        (c.dir / (c.prefix + ".c")).string(), elf.string()));
    ASSERT_EQ(link.status, 0) << c.prefix << ":\n" << link.out;
    const RunResult run = RunCommand(fmt::format("timeout 120 {} -M mps2-an386 -nographic -semihosting -kernel {}",
                                          TOOL_QEMU_ARM, elf.string()));
    ASSERT_EQ(run.status, 0) << c.prefix << ":\n" << run.out.substr(0, 2000);
    std::string tail;
    const std::vector<double> target = ParseOutputs(run.out, IsFixed(c.numeric), &tail);
    ASSERT_EQ(tail, "end") << run.out.substr(0, 2000);
    // The host's compiled C equals the C++ model (BackToBackOnTheHost), so
    // the target is compared with the model's commands.
    const std::vector<double>& host = c.expected;
    ASSERT_EQ(target.size(), host.size());
    double worst = 0.0;
    for (size_t k = 0; k < host.size(); ++k) worst = std::max(worst, std::abs(target[k] - host[k]));
    if (IsFixed(c.numeric)) {
      EXPECT_EQ(worst, 0.0) << c.prefix << ": fixed point must be bit-identical on the target";
    } else {
      EXPECT_LE(worst, 1e-6) << c.prefix;
    }
    std::printf("[ qemu ] %-14s worst |u_target - u_host_model| = %.3g\n", c.prefix.c_str(), worst);
  }
}

}  // namespace
}  // namespace qlcc::codegen
