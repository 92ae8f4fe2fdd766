#include "compiler/report/write_report.h"

#include "compiler/lti/numerical_libraries.h"
#include "compiler/report/markdown_report.h"
#include "compiler/report/report_json.h"
#include "compiler/report/svg_plot.h"

namespace qlcc::report {

nlohmann::json CompleteReport(const nlohmann::json& document, const std::vector<NamedPlot>& plots) {
  nlohmann::json doc = document;
  nlohmann::json libraries = nlohmann::json::array();
  for (const lti::NumericalLibrary& l : lti::NumericalLibraries())
    libraries.push_back({{"name", l.name}, {"version", l.version}});
  doc["generator"] = {{"name", "qlcc"}, {"version", QLCC_VERSION}, {"numerical_libraries", libraries}};
  nlohmann::json list = nlohmann::json::array();
  for (const NamedPlot& p : plots) list.push_back({{"file", p.file}, {"caption", p.caption}});
  doc["plots"] = list;
  return ReplaceNonFinite(doc);
}

ReportFiles WriteReport(const nlohmann::json& document, const PlotData& plots, const ReportOptions& options) {
  std::vector<NamedPlot> named;
  if (options.plots) named = ReportPlots(plots, options.plot_options);
  const nlohmann::json report = CompleteReport(document, named);
  ReportFiles files;
  for (const NamedPlot& p : named) files[p.file] = RenderSvg(p.figure);
  files["report.json"] = DumpReportJson(report);
  files["report.md"] = RenderMarkdownReport(report, {.theory_href = options.theory_href});
  if (options.theory_page) files["qlc-theory.md"] = *options.theory_page;
  return files;
}

}  // namespace qlcc::report
