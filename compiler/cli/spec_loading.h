#pragma once
// The first steps of every command that takes a spec: read the file, parse
// and validate it, lower it. Only the command line touches the disk.
#include <cstdint>
#include <optional>
#include <string>

#include "compiler/cli/command.h"
#include "compiler/spec/diagnostic.h"
#include "compiler/spec/problem.h"

namespace qlcc::cli {

struct LoadedProblem {
  std::string text;                // the spec's bytes, read once
  std::optional<Problem> problem;  // set when exit_code == kExitOk
  Diagnostics diagnostics;         // everything found, errors and warnings
  int exit_code = kExitOk;         // kExitInvalid when the spec could not be read or lowered
};

// Never throws on bad input: a missing file, a directory, an unreadable file
// or an invalid spec give diagnostics (pointer "" for file errors) and
// kExitInvalid. A NumericalError while lowering propagates (the caller maps
// it to kExitInfeasible).
// A file larger than kMaxSpecFileBytes is refused unread (a "file" diagnostic).
inline constexpr std::uintmax_t kMaxSpecFileBytes = 16u << 20;
LoadedProblem LoadProblem(const std::string& path);

// Diagnostics rendered as `FILE: /pointer: error: message` to `err`.
void PrintDiagnostics(const std::string& path, const Diagnostics& diagnostics, std::ostream& err);

}  // namespace qlcc::cli
