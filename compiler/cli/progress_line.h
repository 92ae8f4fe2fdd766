#pragma once
// A one-line progress indicator on stderr for long commands: shown only when
// stderr is a terminal and the work has taken more than `delay` (1 s), so
// pipes, CI logs and quick runs see nothing. The line is rewritten in place
// ("\r" + erase) and cleared when the work ends. Never on stdout, never in
// any output file (the compile output stays byte-identical).
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>

namespace qlcc::cli {

class ProgressLine {
 public:
  // enabled: the caller's choice (e.g. not --quiet); the terminal test is
  // done here (isatty(2)).
  explicit ProgressLine(std::string prefix, bool enabled,
                        std::chrono::milliseconds delay = std::chrono::milliseconds(1000));
  ~ProgressLine();  // clears the line
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;

  // The stage now running ("design", "verification", ...).
  void Stage(const std::string& stage);
  // Clears the line now (before printing results).
  void Finish();

 private:
  void Run();
  std::string prefix_;
  std::chrono::milliseconds delay_;
  std::chrono::steady_clock::time_point start_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::string stage_;
  bool changed_ = false;
  bool done_ = false;
  bool shown_ = false;
  std::thread thread_;
};

}  // namespace qlcc::cli
