#pragma once
// The audit report: report.json, report.md and the SVG plots, as strings.
//
// Input is the report document of report_document.h (layout:
// dsl-spec/report.schema.json; any stage may be null) and the arrays behind
// the plots. The writer touches no file: the command line writes the
// returned map into the output folder.
//
//   ReportFiles files = WriteReport(document, plots);
//   files["report.json"], files["report.md"], files["step_response.svg"], ...
#include <map>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "compiler/report/plot_data.h"
#include "compiler/report/report_plots.h"

namespace qlcc::report {

// File name (relative to the output folder) -> content.
using ReportFiles = std::map<std::string, std::string>;

struct ReportOptions {
  // Where report.md links the theory page to (relative to report.md).
  std::string theory_href = "qlc-theory.md";
  // When given, shipped as "qlc-theory.md" beside report.md so that the
  // links resolve in the output folder (the driver passes the embedded page,
  // theory_page.h's TheoryPage()).
  std::optional<std::string> theory_page;
  bool plots = true;  // false: report.json and report.md only
  ReportPlotOptions plot_options;
};

// The document as written to report.json: the input plus the generator and
// the plot list, non-finite numbers as "inf", "-inf", "nan". Pure: no PLplot.
nlohmann::json CompleteReport(const nlohmann::json& document,
                              const std::vector<NamedPlot>& plots);

// Throws PlotError if a plot's data is malformed (see svg_plot.h).
ReportFiles WriteReport(const nlohmann::json& document, const PlotData& plots,
                        const ReportOptions& options = {});

}  // namespace qlcc::report
