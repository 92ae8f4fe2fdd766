// The C that `qlcc compile` emits for the maglev example and its variants
// (examples/maglev/maglev.json: servo, q31; tests/compile/cases/*.json: servo
// and ADRC in the other numeric types; compiled once, by the fixture
// example_fixture.cc), built with the embedded toolchain:
//  - the q31 servo's Cortex-M4 code size (under 1 KiB of .text);
//  - QEMU bit-identity: one recorded input sequence replayed through the C
//    built for the host (gcc) and for a Cortex-M4 (arm-none-eabi-gcc -Os,
//    run under qemu-system-arm, semihosting); fixed-point commands equal bit
//    for bit, floating-point commands within 1e-6;
//  - the figures of the report's Code section: the Cortex-M4 sizes qlcc
//    measured against this test's own build of the object, the step's
//    multiply-accumulates and stored rows against a count of the emitted C's
//    terms, and bench/step_instructions.sh's M, R and bound against the
//    report's (one definition: compiler/codegen/step_cost.h).
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <map>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <regex>
#include <sstream>
#include <vector>

#include <sys/wait.h>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "compiler/codegen/fixed_point_format.h"
#include "compiler/codegen/number_format.h"
#include "compiler/codegen/target_size.h"
#include "tests/codegen/codegen_harness.h"

namespace qlcc::codegen {
namespace {

namespace fs = std::filesystem;
using testing::Read;
using testing::RequireTool;
using testing::RunCommand;
using testing::RunResult;
using testing::Write;
using testing::kStrict;

// The flags of the issue's measurement (and of target_test.cc's QEMU runs).
const char* kArmFlags = "-Os -mthumb -mcpu=cortex-m4 -mfloat-abi=hard -mfpu=fpv4-sp-d16 -ffunction-sections";

// A spec's compile in the fixture folder (example_fixture.cc), as qlcc
// compile writes it.
struct Emitted {
  fs::path dir;
  std::string prefix, numeric, architecture;
  nlohmann::json spec, model;
};

Emitted FixtureFolder(const std::string& spec, const std::string& name) {
  Emitted e;
  e.dir = fs::path(CODEGEN_FIXTURE_DIR) / name;
  EXPECT_TRUE(fs::exists(e.dir / "report.json")) << "no fixture folder " << e.dir << " (fixture maglev_variants)";
  e.spec = nlohmann::json::parse(Read(fs::path(QLCC_SOURCE_DIR) / spec));
  e.model = nlohmann::json::parse(Read(e.dir / "codegen-model.json"));
  e.prefix = e.model.at("prefix").get<std::string>();
  e.numeric = e.model.at("numeric").get<std::string>();
  e.architecture = e.model.at("architecture").get<std::string>();
  return e;
}

struct Sizes {
  long text = -1, data = -1, bss = -1;
};

// arm-none-eabi-size of the controller's object alone (Berkeley format:
// .text includes the static const tables in .rodata).
Sizes ArmSizes(const Emitted& e) {
  Sizes s;
  const fs::path obj = e.dir / "arm.o";
  const RunResult compile = RunCommand(fmt::format("{} {} {} -c {} -o {}", TOOL_ARM_GCC, kStrict, kArmFlags,
                                                   (e.dir / (e.prefix + ".c")).string(), obj.string()));
  EXPECT_EQ(compile.status, 0) << e.prefix << ":\n" << compile.out;
  const RunResult size = RunCommand(fmt::format("{} {}", TOOL_ARM_SIZE, obj.string()));
  EXPECT_EQ(size.status, 0) << size.out;
  std::istringstream sizes(size.out.substr(size.out.find('\n') + 1));
  sizes >> s.text >> s.data >> s.bss;
  return s;
}

TEST(MaglevExample, Q31ServoIsUnderOneKibibyteOfCortexM4Text) {
  RequireTool(TOOL_ARM_GCC, "gcc-arm-none-eabi");
  RequireTool(TOOL_ARM_SIZE, "binutils-arm-none-eabi");
  const Emitted e = FixtureFolder("examples/maglev/maglev.json", "maglev");
  ASSERT_EQ(e.numeric, "q31");
  ASSERT_EQ(e.architecture, "servo");
  const Sizes s = ArmSizes(e);
  std::printf("[ size ] %s .text %ld .data %ld .bss %ld (arm-none-eabi-size, %s)\n", e.prefix.c_str(), s.text, s.data,
              s.bss, kArmFlags);
  // Under 1 KiB of .text: the size target of the q31 maglev servo.
  EXPECT_GT(s.text, 0);
  EXPECT_LT(s.text, 1024) << "the q31 maglev servo's .text";
  EXPECT_EQ(s.data, 0) << "no mutable globals";
  EXPECT_EQ(s.bss, 0) << "no mutable globals";
}

// The recorded input sequence: 2000 samples (0.4 s at 0.2 ms) of a
// reference stepping through its declared range and a measurement following
// it through a first-order lag with deterministic noise (a 64-bit LCG, Knuth's
// MMIX constants), held at both ends of its declared range for 100 samples
// each (extreme inputs, saturated commands), with a second bumpless start at
// sample 1000. Rows {first of a run, r, y} as real values.
struct InputRow {
  bool init = false;
  double r = 0.0, y = 0.0;
};

std::vector<InputRow> RecordedInputs(double r_lo, double r_hi, double y_lo, double y_hi) {
  const int kSamples = 2000;
  const double levels[] = {0.0, 1.0, -1.0, 0.5, -0.25, 1.0, -1.0, 0.0};
  const double r_max = std::max(std::abs(r_lo), std::abs(r_hi));
  uint64_t lcg = 0x2545F4914F6CDD1DULL;
  auto noise = [&lcg] {
    lcg = lcg * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(lcg >> 11) * 0x1.0p-52 - 1.0;  // uniform in [-1, 1)
  };
  std::vector<InputRow> rows;
  double y = 0.0;
  for (int k = 0; k < kSamples; ++k) {
    InputRow row;
    row.init = k == 0 || k == kSamples / 2;
    row.r = std::clamp(levels[k / 250] * r_max, r_lo, r_hi);
    y += 0.05 * (row.r - y) + 0.01 * (y_hi - y_lo) * noise();
    y = std::clamp(y, y_lo, y_hi);
    row.y = y;
    if (k >= 1250 && k < 1350) row.y = y_hi;
    if (k >= 1350 && k < 1450) row.y = y_lo;
    rows.push_back(row);
  }
  return rows;
}

bool IsFixed(const std::string& numeric) { return numeric == "q15" || numeric == "q31"; }

// inputs.h and driver.c (tests/codegen/driver.c.in) in DIR/replay for the
// emitted controller; the same two files build for the host and the target.
void WriteReplay(const Emitted& e) {
  const auto r_range = e.spec.at("implementation").at("r_range");
  const auto y_range = e.spec.at("implementation").at("y_range");
  const std::vector<InputRow> rows =
      RecordedInputs(r_range[0].get<double>(), r_range[1].get<double>(), y_range[0].get<double>(), y_range[1].get<double>());
  const bool fixed = IsFixed(e.numeric);
  const std::string type = e.model.at("c_type").get<std::string>();
  auto literal = [&](double v, const char* frac_key) {
    if (!fixed) return e.numeric == "float32" ? FormatFloatLiteral(v) : FormatDoubleLiteral(v);
    const int word = std::stoi(e.model.at("word_bits").get<std::string>());
    const int frac = std::stoi(e.model.at(frac_key).get<std::string>());
    return FormatIntLiteral(QuantizeSignal(v, frac, word), word);
  };
  std::string text;
  for (const InputRow& row : rows) {
    text += fmt::format("  {{{}, {}, {}}},\n", row.init ? 1 : 0, literal(row.r, "r_frac_bits"),
                        literal(row.y, "y_frac_bits"));
  }
  Write(e.dir / "replay" / "inputs.h",
        fmt::format("#include <stdint.h>\nstatic const int kCount = {};\nstatic const {} kInputs[{}][3] = {{\n{}}};\n",
                    rows.size(), type, rows.size(), text));
  std::string driver = Read(CODEGEN_DRIVER);
  auto replace_all = [&driver](const std::string& from, const std::string& to) {
    for (size_t at = driver.find(from); at != std::string::npos; at = driver.find(from, at + to.size())) {
      driver.replace(at, from.size(), to);
    }
  };
  replace_all("@PREFIX@", e.prefix);
  replace_all("@TYPE@", type);
  replace_all("@PRINT@", fixed ? "printf(\"%ld\\n\", (long)u)" : "print_value((double)u)");
  Write(e.dir / "replay" / "driver.c", driver);
}

// The driver's lines up to "end" (raw integers, or IEEE bits in hex).
std::vector<std::string> OutputLines(const std::string& out, bool* ended) {
  std::vector<std::string> lines;
  std::istringstream in(out);
  std::string line;
  *ended = false;
  while (std::getline(in, line)) {
    if (line == "end") {
      *ended = true;
      break;
    }
    lines.push_back(line);
  }
  return lines;
}

double FromBits(const std::string& hex) {
  const uint64_t bits = std::stoull(hex, nullptr, 16);
  double v;
  std::memcpy(&v, &bits, sizeof v);
  return v;
}

struct ExampleCase {
  const char* name;
  const char* spec;
  const char* fixture;  // its folder in the fixture
};

void PrintTo(const ExampleCase& c, std::ostream* os) { *os << c.spec; }

class MaglevOnCortexM4 : public ::testing::TestWithParam<ExampleCase> {};

TEST_P(MaglevOnCortexM4, ReplayMatchesTheHostBuild) {
  RequireTool(TOOL_GCC, "gcc");
  RequireTool(TOOL_ARM_GCC, "gcc-arm-none-eabi");
  RequireTool(TOOL_ARM_SIZE, "binutils-arm-none-eabi");
  RequireTool(TOOL_QEMU_ARM, "qemu-system-arm");
  const Emitted e = FixtureFolder(GetParam().spec, GetParam().fixture);
  ASSERT_FALSE(::testing::Test::HasFailure());
  WriteReplay(e);
  const fs::path replay = e.dir / "replay";
  const std::string c_file = (e.dir / (e.prefix + ".c")).string();

  // Host: strict gcc, no libm.
  const fs::path host_exe = replay / "driver_host";
  const RunResult host_build = RunCommand(fmt::format("{} {} -O2 -I{} -I{} {} {} -o {}", TOOL_GCC, kStrict, e.dir.string(),
                                                      replay.string(), (replay / "driver.c").string(), c_file,
                                                      host_exe.string()));
  ASSERT_EQ(host_build.status, 0) << host_build.out;
  const RunResult host = RunCommand(host_exe.string());
  ASSERT_EQ(host.status, 0) << host.out.substr(0, 2000);

  // Target: the Cortex-M4 build under QEMU (mps2-an386, semihosting).
  const fs::path elf = replay / "test.elf";
  const RunResult link = RunCommand(fmt::format(
      "{} -std=c99 {} --specs=rdimon.specs -nostartfiles -T {}/mps2_an386.ld -I{} -I{} {}/startup.c {} {} -o {}",
      TOOL_ARM_GCC, kArmFlags, CODEGEN_ARM_DIR, e.dir.string(), replay.string(), CODEGEN_ARM_DIR,
      (replay / "driver.c").string(), c_file, elf.string()));
  ASSERT_EQ(link.status, 0) << link.out;
  const RunResult target = RunCommand(fmt::format("timeout 45 {} -M mps2-an386 -nographic -semihosting -kernel {}",
                                                  TOOL_QEMU_ARM, elf.string()));
  ASSERT_EQ(target.status, 0) << target.out.substr(0, 2000);

  bool host_ended = false, target_ended = false;
  const std::vector<std::string> h = OutputLines(host.out, &host_ended);
  const std::vector<std::string> t = OutputLines(target.out, &target_ended);
  ASSERT_TRUE(host_ended && target_ended);
  ASSERT_EQ(h.size(), 2000u);
  ASSERT_EQ(t.size(), h.size());
  // The sequence exercises the controller: many distinct commands.
  EXPECT_GT(std::set<std::string>(h.begin(), h.end()).size(), 100u) << e.prefix;
  const bool fixed = IsFixed(e.numeric);
  double worst = 0.0;
  size_t differing = 0;
  for (size_t k = 0; k < h.size(); ++k) {
    if (h[k] != t[k]) ++differing;
    if (!fixed) {
      const double a = FromBits(h[k]), b = FromBits(t[k]);
      ASSERT_TRUE(std::isfinite(a) && std::isfinite(b)) << e.prefix << " k=" << k;
      worst = std::max(worst, std::abs(a - b) / std::max(1.0, std::abs(a)));
    }
  }
  if (fixed) {
    EXPECT_EQ(differing, 0u) << e.prefix << ": fixed point must be bit-identical on the target";
  } else {
    EXPECT_LE(worst, 1e-6) << e.prefix;  // relative to max(1, |u|)
  }
  const Sizes s = ArmSizes(e);
  std::printf("[ qemu ] %-22s %zu samples, %zu differ from the host, worst relative |u_target - u_host| = %.3g; "
              ".text %ld .data %ld .bss %ld\n",
              e.prefix.c_str(), h.size(), differing, worst, s.text, s.data, s.bss);
}

INSTANTIATE_TEST_SUITE_P(
    ServoAdrcAndPid, MaglevOnCortexM4,
    ::testing::Values(
        ExampleCase{"servo_float32", "tests/compile/cases/maglev-servo-float32.json", "maglev-servo-float32"},
        ExampleCase{"servo_float64", "tests/compile/cases/maglev-servo-float64.json", "maglev-servo-float64"},
        ExampleCase{"servo_q15", "tests/compile/failing/maglev-servo-q15.json", "maglev-servo-q15"},
        ExampleCase{"servo_q31", "examples/maglev/maglev.json", "maglev"},
        ExampleCase{"adrc_float32", "tests/compile/cases/maglev-adrc-float32.json", "maglev-adrc-float32"},
        ExampleCase{"adrc_float64", "tests/compile/cases/maglev-adrc-float64.json", "maglev-adrc-float64"},
        ExampleCase{"adrc_q15", "tests/compile/failing/maglev-adrc-q15.json", "maglev-adrc-q15"},
        ExampleCase{"adrc_q31", "tests/compile/cases/maglev-adrc-q31.json", "maglev-adrc-q31"},
        ExampleCase{"pid_float32", "tests/compile/cases/maglev-pid-float32.json", "maglev-pid-float32"},
        ExampleCase{"pid_float64", "tests/compile/cases/maglev-pid-float64.json", "maglev-pid-float64"},
        ExampleCase{"pid_q15", "tests/compile/failing/maglev-pid-q15.json", "maglev-pid-q15"},
        ExampleCase{"pid_q31", "tests/compile/cases/maglev-pid-q31.json", "maglev-pid-q31"}),
    [](const ::testing::TestParamInfo<ExampleCase>& info) { return std::string(info.param.name); });

// The multiply-accumulates and rows one step of the emitted C performs,
// counted from the C text itself: fixed point, the term table's rows of u and
// x+ (row_begin[n + 1], with 2n + 1 rows in the table); floating point, the
// unrolled "u += " and "x_next[i] += " lines, and the "x_next[i] = 0.0;" rows.
struct CountedWork {
  int macs = -1, rows = -1;
};

CountedWork CountStepWork(const Emitted& e) {
  const std::string c = Read(e.dir / (e.prefix + ".c"));
  CountedWork w;
  if (IsFixed(e.numeric)) {
    const std::regex table(e.prefix + "_row_begin\\[(\\d+)\\] = \\{([^}]*)\\}");
    std::smatch m;
    if (!std::regex_search(c, m, table)) {
      // The unrolled layout: the multiply-accumulate lines of the step (its
      // body starts at the definition; init, before it, has its own).
      const size_t step = c.find(e.prefix + "_step(" + e.prefix + "_state_t *s");
      if (step == std::string::npos) return w;
      std::istringstream lines(c.substr(step));
      const std::regex mac("^  acc = qlcc_mac_\\w+\\(acc, .*;.*$"), row("^  x_next\\[\\d+\\] = qlcc_store_\\w+\\(.*$");
      w.macs = 0;
      int states = 0;
      for (std::string line; std::getline(lines, line);) {
        if (std::regex_match(line, mac)) ++w.macs;
        if (std::regex_match(line, row)) ++states;
      }
      w.rows = states + 1;
      return w;
    }
    std::vector<int> begin;
    std::istringstream values(std::regex_replace(m[2].str(), std::regex(","), " "));
    for (int v; values >> v;) begin.push_back(v);
    const int table_rows = static_cast<int>(begin.size()) - 1;  // 2n + 1
    const int n = (table_rows - 1) / 2;
    w.macs = begin.at(static_cast<size_t>(n + 1));
    w.rows = n + 1;
    return w;
  }
  std::istringstream lines(c);
  w.macs = 0;
  int states = 0;
  const std::regex mac("^  (u|x_next\\[\\d+\\]) \\+= .* \\* .*;$"), row("^  x_next\\[\\d+\\] = 0(\\.0f?)?;$");
  for (std::string line; std::getline(lines, line);) {
    if (std::regex_match(line, mac)) ++w.macs;
    if (std::regex_match(line, row)) ++states;
  }
  w.rows = states + 1;
  return w;
}

class MaglevReportFigures : public ::testing::TestWithParam<ExampleCase> {};

TEST_P(MaglevReportFigures, EqualWhatThisTestMeasures) {
  RequireTool(TOOL_ARM_GCC, "gcc-arm-none-eabi");
  RequireTool(TOOL_ARM_SIZE, "binutils-arm-none-eabi");
  RequireTool(TOOL_VALGRIND, "valgrind");
  const Emitted e = FixtureFolder(GetParam().spec, GetParam().fixture);
  ASSERT_FALSE(::testing::Test::HasFailure());
  const nlohmann::json report = nlohmann::json::parse(Read(e.dir / "report.json"));
  const nlohmann::json& c = report.at("codegen");
  const std::string md = Read(e.dir / "report.md");

  // Sizes: this test's own object (strict flags on top of the size flags,
  // via the shell) against the figures qlcc measured in its temporary folder.
  const Sizes s = ArmSizes(e);
  const nlohmann::json& t = c.at("target_size");
  ASSERT_EQ(t.at("measured"), true) << t.dump();
  EXPECT_EQ(t.at("text_bytes").get<long>(), s.text);
  EXPECT_EQ(t.at("data_bytes").get<long>(), s.data);
  EXPECT_EQ(t.at("bss_bytes").get<long>(), s.bss);
  const RunResult version = RunCommand(fmt::format("{} --version", TOOL_ARM_GCC));
  EXPECT_EQ(t.at("compiler").get<std::string>(), version.out.substr(0, version.out.find('\n')));
  std::string flags;
  for (const auto& f : t.at("flags")) flags += (flags.empty() ? "" : " ") + f.get<std::string>();
  EXPECT_EQ(flags, std::string("-std=c99 ") + kArmFlags + " -c");
  EXPECT_NE(md.find(fmt::format("| Cortex-M4 `.text` / `.data` / `.bss` (bytes) | {} / {} / {} |", s.text, s.data,
                                s.bss)),
            std::string::npos);
  // Nothing of the temporary folder reaches the report.
  EXPECT_EQ(report.dump().find("qlcc-size-"), std::string::npos);

  // M and R against the emitted C's terms.
  const CountedWork counted = CountStepWork(e);
  const nlohmann::json& b = c.at("step_cost");
  EXPECT_EQ(b.at("macs").get<int>(), counted.macs);
  EXPECT_EQ(b.at("stored_rows").get<int>(), counted.rows);
  EXPECT_EQ(e.model.at("macs").get<std::string>(), std::to_string(counted.macs)) << "the emitted README's count";
  const long margin = b.at("margin").get<long>();
  EXPECT_EQ(margin, IsFixed(e.numeric) && e.model.at("layout") == "unrolled" ? 1 : 2);
  const long bound =
      margin * (b.at("instructions_per_mac").get<long>() * counted.macs +
                b.at("instructions_per_row").get<long>() * counted.rows + b.at("fixed_overhead").get<long>());
  EXPECT_EQ(b.at("instruction_bound").get<long>(), bound);
  EXPECT_NE(md.find(fmt::format("= {}; w, s, F", bound)), std::string::npos);

  // make bench's script on the same folder: its M, R, bound and sizes are
  // the report's, and the measured step is within the bound.
  const RunResult bench =
      RunCommand(fmt::format("CALLS=2000 {}/bench/step_instructions.sh {}", QLCC_SOURCE_DIR, e.dir.string()));
  ASSERT_EQ(bench.status, 0) << bench.out;
  std::smatch m;
  const std::regex line(
      "(\\d+) instructions per .*M = (\\d+) multiply-accumulates, R = (\\d+) rows, "
      "bound \\d \\((\\d+) M \\+ (\\d+) R \\+ (\\d+)\\) = (\\d+): ok;"
      " Cortex-M4 -Os \\.text (\\d+) \\.data (\\d+) \\.bss (\\d+)");
  ASSERT_TRUE(std::regex_search(bench.out, m, line)) << bench.out;
  EXPECT_EQ(std::stoi(m[2]), counted.macs);
  EXPECT_EQ(std::stoi(m[3]), counted.rows);
  EXPECT_EQ(std::stoi(m[4]), b.at("instructions_per_mac").get<int>());
  EXPECT_EQ(std::stoi(m[5]), b.at("instructions_per_row").get<int>());
  EXPECT_EQ(std::stoi(m[6]), b.at("fixed_overhead").get<int>());
  EXPECT_EQ(std::stol(m[7]), bound);
  EXPECT_LE(std::stol(m[1]), bound);
  EXPECT_EQ(std::stol(m[8]), s.text);
  EXPECT_EQ(std::stol(m[9]), s.data);
  EXPECT_EQ(std::stol(m[10]), s.bss);
  std::printf("[ figures ] %s: M %d, R %d, bound %ld, measured %s instructions; .text %ld .data %ld .bss %ld\n",
              e.prefix.c_str(), counted.macs, counted.rows, bound, m[1].str().c_str(), s.text, s.data, s.bss);
}

INSTANTIATE_TEST_SUITE_P(
    ServoAndAdrc, MaglevReportFigures,
    ::testing::Values(
        ExampleCase{"servo_q31", "examples/maglev/maglev.json", "maglev"},
        ExampleCase{"servo_float32", "tests/compile/cases/maglev-servo-float32.json", "maglev-servo-float32"},
        ExampleCase{"adrc_q15", "tests/compile/failing/maglev-adrc-q15.json", "maglev-adrc-q15"},
        ExampleCase{"adrc_float64", "tests/compile/cases/maglev-adrc-float64.json", "maglev-adrc-float64"}),
    [](const ::testing::TestParamInfo<ExampleCase>& info) { return std::string(info.param.name); });

// Without the cross compiler on PATH the report says so, and the compile
// still succeeds.
TEST(MaglevExample, ReportSaysWhenTheSizesAreNotMeasured) {
  const fs::path dir = fs::path(CODEGEN_WORK_DIR) / "example" / "size-not-measured";
  fs::remove_all(dir);
  fs::create_directories(dir.parent_path());
  const RunResult r = RunCommand(fmt::format("env PATH=/nonexistent {} compile {}/examples/maglev/maglev.json -o {} --quiet",
                                             QLCC_BINARY, QLCC_SOURCE_DIR, dir.string()));
  ASSERT_EQ(r.status, 0) << r.out;
  const nlohmann::json t = nlohmann::json::parse(Read(dir / "report.json")).at("codegen").at("target_size");
  EXPECT_EQ(t, (nlohmann::json{{"measured", false}, {"target", "Cortex-M4"},
                               {"reason", "not measured: arm-none-eabi-gcc not found"}}));
  EXPECT_NE(Read(dir / "report.md").find("| Cortex-M4 `.text` / `.data` / `.bss` | not measured: arm-none-eabi-gcc not found |"),
            std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "maglev.c"));
}

// The time limit and the clean-up of MeasureCortexM4Size, with stand-in
// tools: a compiler that hangs is killed after the limit, one that fails is
// reported, and none leaves a folder or a file behind in the temporary
// directory.
TEST(CortexM4Size, ToolsThatHangOrFailAreReportedAndCleanedUp) {
  const fs::path work = fs::path(CODEGEN_WORK_DIR) / "size-tools";
  fs::remove_all(work);
  fs::create_directories(work / "tmp");
  auto tool = [&](const char* name, const char* body) {
    const fs::path p = work / name;
    Write(p, std::string("#!/bin/sh\n") + body + "\n");
    fs::permissions(p, fs::perms::owner_all);
    return p.string();
  };
  const char* old_tmp = std::getenv("TMPDIR");
  const std::string saved = old_tmp ? old_tmp : "";
  setenv("TMPDIR", (work / "tmp").c_str(), 1);
  const std::map<std::string, std::string> files{{"ctl.c", "int ctl_step(void) { return 0; }\n"}};

  TargetSizeOptions hang;
  hang.compiler = tool("hang-gcc", "sleep 30");
  hang.size_tool = tool("any-size", "exit 0");
  hang.timeout_seconds = 0.5;
  const auto start = std::chrono::steady_clock::now();
  const TargetSize hung = MeasureCortexM4Size(files, "ctl", hang);
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_FALSE(hung.measured);
  EXPECT_EQ(hung.reason, fmt::format("not measured: {} did not finish within 0.5 s", hang.compiler));
  EXPECT_LT(took, 10.0) << "the hanging tool was not killed at the limit";

  TargetSizeOptions fail = hang;
  fail.compiler = tool("fail-gcc", "exit 3");
  const TargetSize failed = MeasureCortexM4Size(files, "ctl", fail);
  EXPECT_FALSE(failed.measured);
  EXPECT_EQ(failed.reason, fmt::format("not measured: {} failed (exit status 3)", fail.compiler));

  // A compiler killed at the limit after writing an intermediate file to
  // $TMPDIR, as cc1 does: the file is in the measurement's own folder,
  // removed with it, not in the system's temporary directory.
  TargetSizeOptions leaves = hang;
  leaves.compiler =
      tool("leaving-gcc",
           ("echo x > \"$TMPDIR/ccLEFT.s\" && echo \"$TMPDIR\" > " + (work / "ran").string() + "; sleep 30").c_str());
  leaves.timeout_seconds = 2.0;  // time for the shell to write before it is killed
  EXPECT_FALSE(MeasureCortexM4Size(files, "ctl", leaves).measured);
  ASSERT_TRUE(fs::exists(work / "ran")) << "the stand-in compiler did not run";
  EXPECT_NE(Read(work / "ran").find("qlcc-size-"), std::string::npos) << Read(work / "ran");

  TargetSizeOptions missing;
  missing.compiler = "qlcc-no-such-compiler";
  EXPECT_EQ(MeasureCortexM4Size(files, "ctl", missing).reason, "not measured: qlcc-no-such-compiler not found");

  if (old_tmp) setenv("TMPDIR", saved.c_str(), 1); else unsetenv("TMPDIR");
  EXPECT_TRUE(fs::is_empty(work / "tmp")) << "a temporary folder was left behind";
}

}  // namespace
}  // namespace qlcc::codegen
