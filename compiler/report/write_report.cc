#include "compiler/report/write_report.h"

#include <cmath>

#include "compiler/report/markdown_report.h"
#include "compiler/report/report_json.h"
#include "compiler/report/stage_layouts.h"
#include "compiler/report/svg_plot.h"

#ifndef QLCC_VERSION
#define QLCC_VERSION "unknown"
#endif

namespace qlcc::report {
namespace {

using nlohmann::json;

const json& Section(const json& doc, const char* key) { return At(doc, std::string("/") + key); }

json OptionalBool(const json& section, const char* key) {
  if (section.is_object()) {
    auto it = section.find(key);
    if (it != section.end() && it->is_boolean()) return *it;
  }
  return nullptr;
}

// Verdict fields the driver did not give, from the sections.
json CompleteVerdict(const json& doc) {
  json verdict = doc.contains("verdict") && doc["verdict"].is_object() ? doc["verdict"] : json::object();
  const json& existence = Section(doc, "existence");
  const json& verification = Section(doc, "verification");
  const json& codegen = Section(doc, "codegen");
  if (!verdict.contains("exists")) verdict["exists"] = OptionalBool(existence, "exists");
  if (!verdict.contains("meets_specs")) verdict["meets_specs"] = OptionalBool(verification, "meets_specs");
  if (!verdict.contains("saturation_reached")) {
    auto fraction = ReadNumber(verification, "saturated_fraction");
    verdict["saturation_reached"] = fraction ? json(*fraction > 0.0) : json(nullptr);
  }
  if (!verdict.contains("code_emitted")) verdict["code_emitted"] = OptionalBool(codegen, "emitted");
  if (!verdict.contains("forced")) {
    json forced = OptionalBool(codegen, "forced");
    verdict["forced"] = forced.is_boolean() ? forced.get<bool>() : false;
  }
  if (!verdict.contains("failure")) {
    if (doc.contains("failure") && doc["failure"].is_object()) {
      verdict["failure"] = doc["failure"];
    } else {
      verdict["failure"] = nullptr;
    }
  }
  return verdict;
}

json Comparison(const json& doc) {
  json rows = json::array();
  auto add = [&](const std::string& quantity, const char* source, std::optional<double> predicted,
                 std::optional<double> simulated) {
    if (!predicted || !simulated) return;
    double rel = (std::isfinite(*predicted) && std::isfinite(*simulated) && *predicted != 0.0)
                     ? (*simulated - *predicted) / std::abs(*predicted)
                     : std::nan("");
    rows.push_back({{"quantity", quantity},
                    {"source", source},
                    {"predicted", JsonNumber(*predicted)},
                    {"simulated", JsonNumber(*simulated)},
                    {"relative_difference", JsonNumber(rel)}});
  };
  // Step figures: the design's prediction (quasilinear / linear model)
  // against the simulated saturated loop.
  const json& predicted = At(doc, "/design/predicted");
  const json& verification = Section(doc, "verification");
  for (const char* key : {"overshoot_pct", "settling_time_s", "rise_time_s", "steady_state_error",
                          "max_abs_u", "saturated_fraction"})
    add(key, "step", ReadNumber(predicted, key), ReadNumber(verification, key));
  // Random-reference statistics: the selected quasilinear solution against
  // the Monte Carlo estimate (qlc-theory.md section 9).
  const json& quasilinear = Section(doc, "quasilinear");
  const json& solutions = At(quasilinear, "/solutions");
  const json& mc = At(quasilinear, "/monte_carlo");
  if (solutions.is_array() && !solutions.empty() && mc.is_object()) {
    std::size_t selected = 0;
    if (auto s = ReadNumber(quasilinear, "selected"); s && *s >= 0 && *s < solutions.size())
      selected = static_cast<std::size_t>(*s);
    const json& sol = solutions[selected];
    for (const char* key : {"sigma_u", "mu_u", "sigma_e", "mu_e"})
      add(key, "monte_carlo", ReadNumber(sol, key), ReadNumber(At(mc, std::string("/") + key), "mean"));
    add("N", "monte_carlo", ReadNumber(sol, "N"), ReadNumber(mc, "N_effective"));
  }
  return rows;
}

}  // namespace

json CompleteReport(const json& document, const std::vector<NamedPlot>& plots) {
  json doc = LiftStageLayouts(document);
  doc["report_version"] = 1;
  doc["generator"] = {{"name", "qlcc"}, {"version", QLCC_VERSION}};
  // The contract's sections are always present; a stage that did not run is null.
  for (const char* key : {"existence", "adjoint_bandwidth", "quasilinear", "design", "verification", "codegen"})
    if (!doc.contains(key)) doc[key] = nullptr;
  doc["verdict"] = CompleteVerdict(doc);
  doc["comparison"] = Comparison(doc);
  json list = json::array();
  for (const NamedPlot& p : plots) list.push_back({{"file", p.file}, {"caption", p.caption}});
  doc["plots"] = list;
  return ReplaceNonFinite(doc);
}

ReportFiles WriteReport(const json& document, const PlotData& plots, const ReportOptions& options) {
  std::vector<NamedPlot> named;
  if (options.plots) named = ReportPlots(plots, options.plot_options);
  const json report = CompleteReport(document, named);
  ReportFiles files;
  for (const NamedPlot& p : named) files[p.file] = RenderSvg(p.figure);
  files["report.json"] = DumpReportJson(report);
  files["report.md"] = RenderMarkdownReport(report, {.theory_href = options.theory_href});
  if (options.theory_page) files["qlc-theory.md"] = *options.theory_page;
  return files;
}

}  // namespace qlcc::report
