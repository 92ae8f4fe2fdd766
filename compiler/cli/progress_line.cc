#include "compiler/cli/progress_line.h"

#include <cstdio>

#include <unistd.h>

namespace qlcc::cli {

ProgressLine::ProgressLine(std::string prefix, bool enabled, std::chrono::milliseconds delay)
    : prefix_(std::move(prefix)), delay_(delay), start_(std::chrono::steady_clock::now()) {
  if (enabled && ::isatty(STDERR_FILENO) == 1) thread_ = std::thread([this] { Run(); });
}

ProgressLine::~ProgressLine() { Finish(); }

void ProgressLine::Stage(const std::string& stage) {
  std::lock_guard<std::mutex> lock(mutex_);
  stage_ = stage;
  changed_ = true;
  wake_.notify_all();
}

void ProgressLine::Finish() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    done_ = true;
    wake_.notify_all();
  }
  if (thread_.joinable()) thread_.join();
}

void ProgressLine::Run() {
  std::unique_lock<std::mutex> lock(mutex_);
  // Nothing until the delay has passed (or the work ended first).
  if (wake_.wait_until(lock, start_ + delay_, [this] { return done_; })) return;
  for (;;) {
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    std::fprintf(stderr, "\r\033[K%s: %s... (%.0f s)", prefix_.c_str(), stage_.c_str(), seconds);
    std::fflush(stderr);
    shown_ = true;
    changed_ = false;
    if (wake_.wait_for(lock, std::chrono::milliseconds(500), [this] { return done_ || changed_; }) && done_) break;
  }
  if (shown_) {
    std::fprintf(stderr, "\r\033[K");
    std::fflush(stderr);
  }
}

}  // namespace qlcc::cli
