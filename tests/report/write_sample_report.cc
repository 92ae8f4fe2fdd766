// Writes the sample report of tests/unit/report/sample_report.h into a
// folder, for the checks that run outside C++ (JSON Schema, XML parsing,
// rsvg-convert) and the cross-process determinism check.
//   report_sample_writer DIR [infeasible]
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

#include "compiler/report/theory_page.h"
#include "compiler/report/write_report.h"
#include "tests/unit/report/sample_report.h"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: report_sample_writer DIR [infeasible]\n";
    return 2;
  }
  namespace fs = std::filesystem;
  const fs::path dir = argv[1];
  const bool infeasible = argc > 2 && std::string(argv[2]) == "infeasible";
  auto sample = qlcc::report::testing::MakeSampleReport();
  // The theory page beside report.md, as qlcc compile ships it.
  qlcc::report::ReportOptions options;
  options.theory_page = std::string(qlcc::report::TheoryPage());
  qlcc::report::ReportFiles files =
      infeasible ? qlcc::report::WriteReport(qlcc::report::testing::MakeInfeasibleDocument(), {}, options)
                 : qlcc::report::WriteReport(sample.document, sample.plots, options);
  fs::create_directories(dir);
  for (const auto& [name, content] : files) {
    std::ofstream out(dir / name, std::ios::binary);
    out << content;
    if (!out) {
      std::cerr << "cannot write " << (dir / name).string() << "\n";
      return 1;
    }
  }
  return 0;
}
