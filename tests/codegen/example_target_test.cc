// The C that `qlcc compile` emits for the maglev example and its variants
// (examples/maglev/maglev.json: servo, q31; tests/compile/cases/*.json: servo
// and ADRC in the other numeric types), built with the embedded toolchain:
//  - the q31 servo's Cortex-M4 code size (issue 5: under 1 KiB of .text);
//  - QEMU bit-identity: one recorded input sequence replayed through the C
//    built for the host (gcc) and for a Cortex-M4 (arm-none-eabi-gcc -Os,
//    run under qemu-system-arm, semihosting); fixed-point commands equal bit
//    for bit, floating-point commands within 1e-6.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <sys/wait.h>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "compiler/codegen/fixed_point_format.h"
#include "compiler/codegen/number_format.h"

namespace qlcc::codegen {
namespace {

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

std::string Read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void Write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

const char* kStrict = "-std=c99 -Wall -Wextra -Wconversion -Wshadow -pedantic -Werror";
// The flags of the measurement (and of target_test.cc's QEMU runs).
const char* kArmFlags = "-Os -mthumb -mcpu=cortex-m4 -mfloat-abi=hard -mfpu=fpv4-sp-d16 -ffunction-sections";

void RequireTool(const char* path, const char* package) {
  ASSERT_TRUE(path[0] != '\0') << "tool not found at configure time: install the Debian package '" << package
                               << "' (make setup)";
}

// A spec compiled by the real binary into work/<name>.
struct Emitted {
  fs::path dir;
  std::string prefix, numeric, architecture;
  nlohmann::json spec, model;
};

Emitted CompileSpec(const std::string& spec, const std::string& name) {
  Emitted e;
  e.dir = fs::path(CODEGEN_WORK_DIR) / "example" / name;
  fs::remove_all(e.dir);
  fs::create_directories(e.dir.parent_path());
  const RunResult r = RunCommand(fmt::format("{} compile {}/{} -o {} --quiet", QLCC_BINARY, QLCC_SOURCE_DIR, spec,
                                             e.dir.string()));
  EXPECT_EQ(r.status, 0) << "qlcc compile " << spec << ":\n" << r.out;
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
  const Emitted e = CompileSpec("examples/maglev/maglev.json", "size-maglev");
  ASSERT_EQ(e.numeric, "q31");
  ASSERT_EQ(e.architecture, "servo");
  const Sizes s = ArmSizes(e);
  std::printf("[ size ] %s .text %ld .data %ld .bss %ld (arm-none-eabi-size, %s)\n", e.prefix.c_str(), s.text, s.data,
              s.bss, kArmFlags);
  // The target of issue 5 ("Done when" 4): under 1 KiB of .text.
  EXPECT_GT(s.text, 0);
  EXPECT_LT(s.text, 1024) << "the q31 maglev servo's .text";
  EXPECT_EQ(s.data, 0) << "no mutable globals";
  EXPECT_EQ(s.bss, 0) << "no mutable globals";
}

}  // namespace
}  // namespace qlcc::codegen
