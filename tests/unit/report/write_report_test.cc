#include "compiler/report/write_report.h"

#include <cmath>

#include <gtest/gtest.h>

#include "compiler/report/report_json.h"
#include "tests/unit/report/sample_report.h"
#include "tests/unit/report/xml_inspect.h"

namespace qlcc::report {
namespace {

using nlohmann::json;

TEST(WriteReport, FilesJsonAndPlotsOfTheSample) {
  const auto& sample = testing::GoodSample();
  const PlotData plots = testing::WithLoci(sample.plots);
  const ReportFiles files = WriteReport(sample.document, plots);
  std::vector<std::string> names;
  for (const auto& [name, content] : files) names.push_back(name);
  EXPECT_EQ(names, (std::vector<std::string>{"control_effort.svg", "loop_bode_magnitude.svg", "loop_bode_phase.svg",
                                             "nyquist.svg", "report.json", "report.md", "s_root_locus.svg",
                                             "step_response.svg", "tracking_error_locus.svg", "u_histogram.svg"}));
  const json report = json::parse(files.at("report.json"));
  for (const char* key : {"existence", "adjoint_bandwidth", "quasilinear", "design", "verification", "codegen",
                          "verdict", "plots", "report_version", "generator"})
    EXPECT_TRUE(report.contains(key)) << key;
  // Plot list in report.md order, each linked from report.md.
  std::vector<std::string> listed;
  for (const json& p : report["plots"]) listed.push_back(p["file"]);
  EXPECT_EQ(listed, (std::vector<std::string>{"step_response.svg", "control_effort.svg", "s_root_locus.svg",
                                              "tracking_error_locus.svg", "u_histogram.svg", "loop_bode_magnitude.svg",
                                              "loop_bode_phase.svg", "nyquist.svg"}));
  for (const auto& p : listed) {
    EXPECT_NE(files.at("report.md").find("](" + p + ")"), std::string::npos) << p;
    EXPECT_NO_THROW(testing::ParseXml(files.at(p))) << p;
  }
  // Same input, same bytes.
  EXPECT_EQ(WriteReport(sample.document, plots), files);
}

TEST(CompleteReport, AddsTheGeneratorAndThePlotListAndWritesNonFiniteAsStrings) {
  json doc = {{"x", std::numeric_limits<double>::infinity()}, {"y", -std::numeric_limits<double>::infinity()}};
  const json report = CompleteReport(doc, {{"a.svg", "caption", {}}});
  EXPECT_EQ(report["generator"]["name"], "qlcc");
  EXPECT_EQ(report["x"], "inf");
  EXPECT_EQ(report["y"], "-inf");
  ASSERT_EQ(report["plots"].size(), 1u);
  EXPECT_EQ(report["plots"][0]["file"], "a.svg");
}

TEST(WriteReport, OptionsShipTheTheoryPageOrSkipThePlots) {
  const auto& sample = testing::GoodSample();
  ReportOptions options;
  options.plots = false;
  options.theory_page = "# theory\n";
  const ReportFiles files = WriteReport(sample.document, sample.plots, options);
  EXPECT_EQ(files.size(), 3u);
  EXPECT_EQ(files.at("qlc-theory.md"), "# theory\n");
  EXPECT_TRUE(json::parse(files.at("report.json"))["plots"].empty());
  EXPECT_EQ(files.at("report.md").find(".svg)"), std::string::npos);
}

TEST(WriteReport, MalformedPlotDataThrowsPlotError) {
  PlotData plots = testing::GoodSample().plots;
  plots.step->steps[0].u.pop_back();
  EXPECT_THROW(WriteReport(testing::GoodSample().document, plots), PlotError);
  PlotData hist = testing::GoodSample().plots;
  hist.u_histogram->edges.pop_back();
  EXPECT_THROW(WriteReport(testing::GoodSample().document, hist), PlotError);
}

}  // namespace
}  // namespace qlcc::report
