// Writes the sample compile of tests/unit/report/sample_report.h into a
// folder, as qlcc compile would, for the checks that run outside C++ (JSON
// Schema, XML parsing, rsvg-convert) and the cross-process determinism check.
//   report_sample_writer DIR [infeasible | unmeasured]
// "unmeasured": the Cortex-M4 size tool is one that does not exist, so the
// report says why the sizes are missing.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

#include "tests/unit/report/sample_report.h"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: report_sample_writer DIR [infeasible | unmeasured]\n";
    return 2;
  }
  namespace fs = std::filesystem;
  const fs::path dir = argv[1];
  const std::string variant = argc > 2 ? argv[2] : "";
  qlcc::codegen::TargetSizeOptions size;
  size.compiler = "qlcc-no-such-compiler";
  const qlcc::report::testing::Sample sample =
      variant == "infeasible"   ? qlcc::report::testing::CompileSample(6.0)
      : variant == "unmeasured" ? qlcc::report::testing::CompileSample(2.0, size, true)
                                : qlcc::report::testing::CompileSample(2.0);
  fs::create_directories(dir);
  for (const auto& [name, content] : sample.run.files) {
    std::ofstream out(dir / name, std::ios::binary);
    out << content;
    if (!out) {
      std::cerr << "cannot write " << (dir / name).string() << "\n";
      return 1;
    }
  }
  return 0;
}
