#pragma once
// Cortex-M4 code size of the emitted controller, as the report states it
// (.text, .data and .bss): the emitted
// <prefix>.c (with its headers) is written into a fresh temporary folder,
// compiled there by arm-none-eabi-gcc with the flags of the codegen size
// test and of bench/step_instructions.sh,
//
//   -std=c99 -Os -mthumb -mcpu=cortex-m4 -mfloat-abi=hard -mfpu=fpv4-sp-d16
//   -ffunction-sections -c
//
// and measured by arm-none-eabi-size (Berkeley format: .text includes the
// static const tables). The tools are found on PATH and run by posix_spawn
// with argument vectors (no shell; the only arguments are the flags above
// and file names this function made from the validated prefix), each under
// a time limit; the folder is removed afterwards. A missing tool is not an
// error: the result says it was not measured and why. Nothing in the result
// depends on the temporary path or the time.
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace qlcc::codegen {

struct TargetSizeOptions {
  std::string compiler = "arm-none-eabi-gcc";
  std::string size_tool = "arm-none-eabi-size";
  double timeout_seconds = 60.0;  // per tool run
  // Where the temporary folder is made: "" for the system's temporary
  // directory; the command line gives its own scratch folder, which it
  // removes on a signal.
  std::string scratch_parent;
  // Told the pid of each tool when it starts (it leads its own process
  // group) and when it has been reaped: the command line kills such a group
  // on SIGINT, SIGTERM or SIGHUP.
  std::function<void(long)> spawned, reaped;
};

struct TargetSize {
  bool measured = false;
  std::string reason;            // when not measured, e.g. "arm-none-eabi-gcc not found"
  std::string target = "Cortex-M4";
  std::string compiler_version;  // first line of `arm-none-eabi-gcc --version`
  std::vector<std::string> flags;
  long text = 0, data = 0, bss = 0;
  nlohmann::json ToJson() const;
};

// The flags above, in order (without the file arguments).
const std::vector<std::string>& CortexM4SizeFlags();

// `files` as GenerateCode returns them; `prefix` a validated C identifier
// (CheckPrefix): <prefix>.c is compiled.
TargetSize MeasureCortexM4Size(const std::map<std::string, std::string>& files, const std::string& prefix,
                               const TargetSizeOptions& options = {});

}  // namespace qlcc::codegen
