#pragma once
// What `qlcc compile` prints on stdout about a compile: one line per
// simulated step (each check too with --verbose), the peak use of the limits,
// the C and the files written; for a failed design, the steps that miss.
#include <ostream>
#include <string>

#include "compiler/driver/compile_pipeline.h"

namespace qlcc::cli {

// After a compile that met every spec and wrote `shown`/.
void PrintSuccess(const std::string& path, const driver::CompileRun& run, const std::string& shown, bool verbose,
                  bool removed_failed, const std::string& failed_dir, std::ostream& out);

// After a compile whose design was simulated and misses a spec (nothing for
// one that stopped before).
void PrintMissedSpecs(const std::string& path, const driver::CompileRun& run, bool verbose, std::ostream& out);

}  // namespace qlcc::cli
