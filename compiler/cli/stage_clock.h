#pragma once
// The compile's stages on the progress line (progress_line.h), and each
// stage's time for --verbose, printed once the line is gone.
#include <chrono>
#include <ostream>
#include <string>
#include <string_view>

#include <fmt/format.h>

#include "compiler/cli/progress_line.h"
#include "compiler/driver/compile_pipeline.h"

namespace qlcc::cli {

class StageClock final : public driver::ProgressSink {
 public:
  StageClock(bool verbose, ProgressLine& progress) : verbose_(verbose), progress_(progress) {}
  void StageStarted(std::string_view stage) override {
    Stop();
    stage_ = stage;
    start_ = std::chrono::steady_clock::now();
    progress_.Stage(stage_);
  }
  void Stop() {
    if (!stage_.empty() && verbose_) {
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
      lines_ += fmt::format("qlcc compile: {:<13} {:.3f} s\n", stage_, s);
    }
    stage_.clear();
  }
  // Printed after the progress line is gone.
  void Flush(std::ostream& err) {
    Stop();
    progress_.Finish();
    err << lines_;
    lines_.clear();
  }

 private:
  bool verbose_;
  ProgressLine& progress_;
  std::string stage_, lines_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace qlcc::cli
