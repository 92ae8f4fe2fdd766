#pragma once
// The compile's own folder for temporary files, under the system's temporary
// directory ($TMPDIR, else /tmp): $TMPDIR/qlcc-scratch-<pid>-<random>,
// holding the marker `.qlcc-scratch` from its creation. Removed when the
// compile ends, and on SIGINT, SIGTERM or SIGHUP (signal_cleanup.h); a killed
// run's (SIGKILL) is removed by the next compile once its process is gone.
// Today only the Cortex-M4 size measurement compiles files there.
#include <filesystem>
#include <string>

#include "compiler/cli/signal_cleanup.h"

namespace qlcc::cli {

class ScratchFolder {
 public:
  // Creates the folder; on failure path() is empty and error() says why
  // (TMPDIR names no folder, or it is not writable).
  ScratchFolder();
  ~ScratchFolder();
  ScratchFolder(const ScratchFolder&) = delete;
  ScratchFolder& operator=(const ScratchFolder&) = delete;
  const std::filesystem::path& path() const { return path_; }
  const std::string& error() const { return error_; }

 private:
  std::filesystem::path path_;
  std::string error_;
  RemovedOnSignal cleanup_;
};

// The system's temporary directory as the scratch folder uses it: $TMPDIR
// when set and not empty, else /tmp.
std::filesystem::path SystemTemporaryDirectory();

}  // namespace qlcc::cli
