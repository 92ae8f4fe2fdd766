// Writes the sample report of tests/unit/report/sample_report.h into a
// folder, for the checks that run outside C++ (JSON Schema, XML parsing,
// rsvg-convert) and the cross-process determinism check.
//   report_sample_writer DIR [infeasible | unmeasured]
// "unmeasured": the sample with the step's cost (compiler/codegen/step_cost.h,
// a q15 step of M = 20 terms and R = 4 rows) and Cortex-M4 sizes that were
// not measured, as qlcc compile writes them without arm-none-eabi-gcc.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

#include "compiler/codegen/step_cost.h"
#include "compiler/codegen/target_size.h"
#include "compiler/report/theory_page.h"
#include "compiler/report/write_report.h"
#include "tests/unit/report/sample_report.h"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: report_sample_writer DIR [infeasible | unmeasured]\n";
    return 2;
  }
  namespace fs = std::filesystem;
  const fs::path dir = argv[1];
  const bool infeasible = argc > 2 && std::string(argv[2]) == "infeasible";
  auto sample = qlcc::report::testing::MakeSampleReport();
  if (argc > 2 && std::string(argv[2]) == "unmeasured") {
    qlcc::codegen::StepCost cost;
    cost.macs = 20;
    cost.stored_rows = 4;
    cost.constants = qlcc::codegen::StepCostConstantsFor(qlcc::Numeric::kQ15);
    qlcc::codegen::TargetSize size;
    size.reason = "not measured: arm-none-eabi-gcc not found";
    nlohmann::json& c = sample.document["codegen"];
    c["macs_per_step"] = cost.macs;
    c["stored_rows"] = cost.stored_rows;
    c["target_size"] = size.ToJson();
    c.erase("instructions_per_step");
    // 2 (w M + s R + F) with the fixed-point constants of step_cost.h.
    cost.instruction_bound = 2 * (cost.constants.mac_instructions * cost.macs +
                                  cost.constants.store_instructions * cost.stored_rows +
                                  cost.constants.fixed_overhead);
    c["step_cost"] = cost.ToJson();
  }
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
