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
  const auto sample = testing::MakeSampleReport();
  const ReportFiles files = WriteReport(sample.document, sample.plots);
  std::vector<std::string> names;
  for (const auto& [name, content] : files) names.push_back(name);
  EXPECT_EQ(names, (std::vector<std::string>{"control_effort.svg", "report.json", "report.md", "s_root_locus.svg",
                                             "step_response.svg", "tracking_error_locus.svg", "u_histogram.svg"}));
  const json report = json::parse(files.at("report.json"));
  for (const char* key : {"existence", "adjoint_bandwidth", "quasilinear", "design", "verification", "codegen",
                          "verdict", "comparison", "plots", "report_version", "generator"})
    EXPECT_TRUE(report.contains(key)) << key;
  // Plot list in report.md order, each linked from report.md.
  std::vector<std::string> plots;
  for (const json& p : report["plots"]) plots.push_back(p["file"]);
  EXPECT_EQ(plots, (std::vector<std::string>{"step_response.svg", "control_effort.svg", "s_root_locus.svg",
                                             "tracking_error_locus.svg", "u_histogram.svg"}));
  for (const auto& p : plots) {
    EXPECT_NE(files.at("report.md").find("](" + p + ")"), std::string::npos) << p;
    EXPECT_NO_THROW(testing::ParseXml(files.at(p))) << p;
  }
  // Same input, same bytes.
  EXPECT_EQ(WriteReport(sample.document, sample.plots), files);
}

TEST(CompleteReport, VerdictDerivedFromTheSections) {
  const auto sample = testing::MakeSampleReport();
  const json report = CompleteReport(sample.document, {});
  const json& v = report["verdict"];
  EXPECT_EQ(v["exists"], true);  // 4.5 <= 5.0505
  EXPECT_EQ(v["meets_specs"], sample.document["verification"]["meets_specs"]);
  // The fixture's simulation saturates: fraction of samples outside [-5, 5] > 0.
  ASSERT_GT(sample.document["verification"]["saturated_fraction"].get<double>(), 0.0);
  EXPECT_EQ(v["saturation_reached"], true);
  EXPECT_EQ(v["code_emitted"], true);
  EXPECT_TRUE(v["failure"].is_null());
  const json infeasible = CompleteReport(testing::MakeInfeasibleDocument(), {});
  EXPECT_EQ(infeasible["verdict"]["exists"], false);
  EXPECT_TRUE(infeasible["verdict"]["meets_specs"].is_null());
  EXPECT_TRUE(infeasible["design"].is_null());
  // A driver's verdict field wins over the derived one.
  json doc = sample.document;
  doc["verdict"] = {{"exists", false}};
  EXPECT_EQ(CompleteReport(doc, {})["verdict"]["exists"], false);
}

TEST(CompleteReport, ComparisonIsSimulatedAgainstPredicted) {
  const auto sample = testing::MakeSampleReport();
  const json report = CompleteReport(sample.document, {});
  const json& predicted = sample.document["design"]["predicted"];
  const json& simulated = sample.document["verification"];
  int rows = 0;
  for (const json& row : report["comparison"]) {
    const std::string q = row["quantity"];
    double p, s;
    if (row["source"] == "step") {
      p = predicted[q].get<double>();
      s = simulated[q].get<double>();
    } else {
      // Monte Carlo against the quasilinear solution (qlc-theory.md section 9).
      const json& sol = sample.document["quasilinear"]["solutions"][0];
      const json& mc = sample.document["quasilinear"]["monte_carlo"];
      p = sol[q].get<double>();
      s = q == "N" ? mc["N_effective"].get<double>() : mc[q]["mean"].get<double>();
    }
    EXPECT_EQ(row["predicted"].get<double>(), p) << q;
    EXPECT_EQ(row["simulated"].get<double>(), s) << q;
    auto rel = ReadNumber(row["relative_difference"]);
    ASSERT_TRUE(rel);
    if (p == 0.0) {
      EXPECT_TRUE(std::isnan(*rel)) << q;
    } else {
      EXPECT_DOUBLE_EQ(*rel, (s - p) / std::abs(p)) << q;
    }
    ++rows;
  }
  EXPECT_EQ(rows, 6 + 4);  // six step figures; sigma_u, mu_u, sigma_e, N (no mu_e in the fixture)
}

TEST(WriteReport, OptionsShipTheTheoryPageOrSkipThePlots) {
  const auto sample = testing::MakeSampleReport();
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
  auto sample = testing::MakeSampleReport();
  sample.plots.step->steps[0].u.pop_back();
  EXPECT_THROW(WriteReport(sample.document, sample.plots), PlotError);
  auto hist = testing::MakeSampleReport();
  hist.plots.u_histogram->edges.pop_back();
  EXPECT_THROW(WriteReport(hist.document, hist.plots), PlotError);
}

}  // namespace
}  // namespace qlcc::report
