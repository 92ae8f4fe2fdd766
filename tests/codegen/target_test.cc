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
#include "tests/codegen/codegen_harness.h"
#include "tests/unit/codegen/test_controllers.h"

namespace qlcc::codegen {
namespace {

using namespace qlcc::codegen::testing;
namespace fs = std::filesystem;

// Each test writes its own folder (ctest may run the tests in parallel):
// every hand-made controller, numeric type and fixed-point layout.
std::vector<Case> AllCases(const std::string& area) {
  std::vector<Case> v;
  for (const TestCase& tc : AllTestCases())
    v.push_back(MakeCaseFromInput(tc.Input(), tc.prefix, fs::path(CODEGEN_WORK_DIR) / area / tc.prefix));
  return v;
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

// A NaN reference or measurement: the float step returns 0 (inside the
// limits, which straddle 0), sets the fault flag, and keeps its state, so
// that the next finite sample gives what an instance that never saw the NaN
// gives; init and reset clear the flag. With gcc and clang (the pragma
// path), the emitted C compiled strictly.
TEST(EmittedC, FloatStepTurnsNanIntoZeroAndAFault) {
  RequireTool(TOOL_GCC, "gcc");
  RequireTool(TOOL_CLANG, "clang");
  int checked = 0;
  for (const Case& c : AllCases("nan")) {
    if (IsFixed(c.numeric)) continue;
    const std::string t = c.numeric == Numeric::kFloat32 ? "float" : "double";
    const std::string& p = c.prefix;
    Write(c.dir / "nan_driver.c",
          fmt::format(R"(#include "{p}.h"
int main(void) {{
  volatile {t} zero = 0;
  const {t} nan = zero / zero;
  {p}_state_t a, b;
  {t} ua = 0, ub = 0, y = 0;
  int k;
  {p}_init(&a, 0); {p}_init(&b, 0);
  for (k = 0; k < 5; ++k) {{ y += ({t})0.05; ua = {p}_step(&a, 1, y); ub = {p}_step(&b, 1, y); }}
  if (ua != ub || a.fault != 0) return 1;
  if ({p}_step(&a, nan, y) != 0 || a.fault != 1) return 2;
  if ({p}_step(&a, 1, nan) != 0 || a.fault != 1) return 3;
  for (k = 0; k < 5; ++k) {{ y += ({t})0.05; ua = {p}_step(&a, 1, y); ub = {p}_step(&b, 1, y); if (ua != ub) return 4; }}
  if (a.fault != 1 || b.fault != 0) return 5;
  {p}_reset(&a);
  if (a.fault != 0) return 6;
  a.fault = 1;
  {p}_init(&a, y);
  return a.fault == 0 ? 0 : 7;
}}
)",
                      fmt::arg("p", p), fmt::arg("t", t)));
    for (const char* cc : {TOOL_GCC, TOOL_CLANG}) {
      const fs::path obj = c.dir / (fs::path(cc).filename().string() + ".o");
      const fs::path exe = c.dir / (fs::path(cc).filename().string() + "_nan");
      const RunResult build = RunCommand(fmt::format("{} {} -O2 -c {} -o {} && {} -std=c99 -O2 -I{} {} {} -o {}", cc,
                                                     kStrict, (c.dir / (p + ".c")).string(), obj.string(), cc,
                                                     c.dir.string(), (c.dir / "nan_driver.c").string(), obj.string(),
                                                     exe.string()));
      ASSERT_EQ(build.status, 0) << p << " with " << cc << ":\n" << build.out;
      const RunResult run = RunCommand(exe.string());
      EXPECT_EQ(run.status, 0) << p << " with " << cc << ": check " << run.status << " of nan_driver.c failed";
      ++checked;
    }
  }
  EXPECT_GT(checked, 0);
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
    const ReplayDeviation dev = CompareReplay(c, got);
    const double worst_model = dev.worst_model, worst_reference = dev.worst_reference;
    // float64: every sample within 1e-9 relative of the design stage's update.
    EXPECT_EQ(dev.first_float64_miss, -1) << c.prefix << ": first sample beyond 1e-9 relative";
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
