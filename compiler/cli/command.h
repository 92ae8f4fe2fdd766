#pragma once
// The subcommands of `qlcc`, one file each (check_command.cc,
// analyze_command.cc, compile_command.cc). A command file registers itself
// at static initialization, so adding a command touches no other file:
//
//   namespace { const bool kCheckRegistered = qlcc::cli::RegisterCommand({...}); }
//
// with a name of its own: the cli sources are compiled in unity batches, where
// two files' anonymous namespaces are one.
//
// (The cli sources are compiled straight into the executable, not into a
// static library, so the registration is never dropped by the linker.)
#include <ostream>
#include <string>
#include <vector>

namespace qlcc::cli {

// Exit codes of every command (the command line's contract, README.md).
enum ExitCode : int {
  kExitOk = 0,          // success
  kExitInfeasible = 1,  // valid spec, but infeasible / fails verification / numerical failure
  kExitInvalid = 2,     // invalid input or usage
  kExitInternal = 3,    // a bug in qlcc (an exception nobody expected)
};

struct CommandIo {
  std::ostream& out;  // results (text, or one JSON object with --json)
  std::ostream& err;  // diagnostics
};

struct Command {
  std::string name;     // "check"
  std::string summary;  // one line for `qlcc --help`
  std::string help;     // full text for `qlcc NAME --help`, ending with a newline
  int order = 0;        // position in `qlcc --help` (pipeline order)
  // args are the words after the command name; `--help` is handled by the driver.
  int (*run)(const std::vector<std::string>& args, CommandIo& io) = nullptr;
};

bool RegisterCommand(Command command);
// Sorted by order, then name.
std::vector<Command> Commands();
const Command* FindCommand(const std::string& name);

}  // namespace qlcc::cli
