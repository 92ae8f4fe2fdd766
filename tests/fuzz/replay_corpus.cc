// Replays files through the fuzz harness (spec_pipeline.h) without libFuzzer:
// the regression corpus (tests/fuzz/regressions/, every input the fuzzer
// found a crash or hang with) and the seeds run under ctest, in the normal and
// the sanitizer builds.
//
//   replay_corpus [--max-seconds S] [--prefix P] [--suffix X] FILE_OR_DIR...
//
// Folders are walked recursively for files whose name starts with P and ends
// with X (default: every file but README.md);
// Exits 0 when every input went through (a bug aborts inside the harness),
// 1 when an input took longer than S seconds (default 60), 2 on usage errors.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/fuzz/spec_pipeline.h"

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  double max_seconds = 60.0;
  std::string prefix, suffix;
  std::vector<fs::path> files;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--max-seconds" && i + 1 < argc) {
      max_seconds = std::atof(argv[++i]);
      continue;
    }
    if (a == "--prefix" && i + 1 < argc) {
      prefix = argv[++i];
      continue;
    }
    if (a == "--suffix" && i + 1 < argc) {
      suffix = argv[++i];
      continue;
    }
    const fs::path p(a);
    if (fs::is_directory(p)) {
      for (const auto& e : fs::recursive_directory_iterator(p)) {
        const std::string name = e.path().filename().string();
        if (e.is_regular_file() && name != "README.md" && name.rfind(prefix, 0) == 0 &&
            name.size() >= suffix.size() &&
            name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0) {
          files.push_back(e.path());
        }
      }
    } else if (fs::is_regular_file(p)) {
      files.push_back(p);
    } else {
      std::fprintf(stderr, "replay_corpus: no such file or folder: %s\n", a.c_str());
      return 2;
    }
  }
  std::sort(files.begin(), files.end());
  if (argc < 2) {
    std::fprintf(stderr, "usage: replay_corpus [--max-seconds S] [--prefix P] [--suffix X] FILE_OR_DIR...\n");
    return 2;
  }
  int slow = 0;
  for (const fs::path& f : files) {
    std::ifstream in(f, std::ios::binary);
    std::ostringstream bytes;
    bytes << in.rdbuf();
    const auto start = std::chrono::steady_clock::now();
    const qlcc::fuzz::SpecPipelineOutcome o = qlcc::fuzz::RunSpecPipeline(bytes.str());
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("%-70s %7.3f s  parsed=%d lowered=%d analyzed=%d designed=%d numerical_error=%d\n",
                f.string().c_str(), seconds, o.parsed, o.lowered, o.analyzed, o.designed,
                o.numerical_error);
    if (seconds > max_seconds) {
      std::fprintf(stderr, "replay_corpus: %s took %.1f s (bound %.1f s)\n", f.string().c_str(),
                   seconds, max_seconds);
      ++slow;
    }
  }
  std::printf("%zu inputs, %d over the time bound\n", files.size(), slow);
  return slow == 0 ? 0 : 1;
}
