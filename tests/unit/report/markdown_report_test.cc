#include "compiler/report/markdown_report.h"

#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <gtest/gtest.h>

#include "compiler/report/format_number.h"
#include "compiler/report/report_plots.h"
#include "compiler/report/write_report.h"
#include "tests/unit/report/sample_report.h"

namespace qlcc::report {
namespace {

using nlohmann::json;

std::string Markdown(const json& document) { return RenderMarkdownReport(CompleteReport(document, {})); }

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

// Position of every "## " heading, in order.
std::vector<std::string> Headings(const std::string& md) {
  std::vector<std::string> h;
  for (const auto& l : Lines(md))
    if (l.rfind("## ", 0) == 0) h.push_back(l.substr(3));
  return h;
}

TEST(MarkdownReport, SectionsInPipelineOrderVerdictFirst) {
  const std::string md = Markdown(testing::GoodSample().document);
  EXPECT_EQ(Headings(md), MarkdownSectionTitles());
  EXPECT_EQ(MarkdownSectionTitles().front(), "Verdict");
  auto lines = Lines(md);
  ASSERT_GE(lines.size(), 3u);
  EXPECT_EQ(lines[0], "# qlcc report: second-order-servo");
  EXPECT_EQ(lines[2], "## Verdict");  // no failure block for a good design
  // The inactive design keeps u inside the limits with its 10 % margin.
  EXPECT_NE(md.find("| Is the actuator saturation reached? | **no** |"), std::string::npos);
  EXPECT_NE(md.find("| Are the specs met by the simulated saturated loop? | **yes** |"), std::string::npos);
  EXPECT_NE(md.find("| Was C code emitted? | **yes** |"), std::string::npos);
}

// The conventions section lists every metric of report.json's block and says
// how many numbers `conventions.fields` defines for this report.
TEST(MarkdownReport, ConventionsSectionNamesEveryMetricAndTheFieldCount) {
  const json& doc = testing::GoodSample().document;
  const std::string md = Markdown(doc);
  for (const auto& [key, text] : doc["conventions"]["metrics"].items())
    EXPECT_NE(md.find("| `" + key + "` |"), std::string::npos) << key;
  const std::string count = std::to_string(doc["conventions"]["fields"].size()) + " definitions for this report";
  EXPECT_NE(md.find(count), std::string::npos);
}

TEST(MarkdownReport, InfeasibleSpecGivesTheReasonAtTheTop) {
  const std::string md = Markdown(testing::InfeasibleSample().document);
  auto lines = Lines(md);
  ASSERT_GE(lines.size(), 3u);
  // The failure of the existence stage, with section 3's bound
  // hi P0 / (1 - e_ss*) = 5 / 0.99 = 5.05051 (qlc-theory.md section 3 gives
  // 5.05 for hi = 5, e_ss* = 1 %), below the step 6.
  EXPECT_EQ(lines[2].rfind("> **Failed** (existence): no controller exists: the step 6 needs", 0), 0u) << lines[2];
  EXPECT_NE(lines[2].find("the largest trackable steps are 5.05051 and -5.05051"), std::string::npos) << lines[2];
  EXPECT_EQ(Headings(md), MarkdownSectionTitles());
  EXPECT_NE(md.find("| Can a controller exist? ("), std::string::npos);
  EXPECT_NE(md.find("| hi P0 / (1 - e_ss*) | 5.0505 |"), std::string::npos);
  // Stages that did not run are "Not applicable", not missing or crashing.
  for (const char* why : {"no design was made", "the design was not verified", "no C code was generated",
                          "the quasilinear analysis did not run"})
    EXPECT_NE(md.find(std::string("Not applicable: ") + why), std::string::npos) << why;
}

TEST(MarkdownReport, FailedChecksComeFirst) {
  json failed = testing::GoodSample().document;
  failed["verdict"]["meets_specs"] = false;
  json& check = failed["verification"]["runs"][0]["checks"][1];
  ASSERT_EQ(check["metric"], "settling_time_s");
  check["met"] = false;
  check["limit"] = 1.0;
  const std::string md = Markdown(failed);
  const auto lines = Lines(md);
  EXPECT_EQ(lines[2].rfind("> **qlcc found no design that meets every spec** (none is proven impossible); the "
                           "closest, in simulation of the saturated loop: settling_time_s (r0 = 2.0) = ",
                           0),
            0u)
      << lines[2];
  EXPECT_NE(lines[2].find("(required 1)"), std::string::npos);
}

TEST(MarkdownReport, EmptyDocumentRendersEverySectionAsNotApplicable) {
  const std::string md = Markdown(json::object());
  EXPECT_EQ(Headings(md), MarkdownSectionTitles());
  EXPECT_NE(md.find("| Can a controller exist? ("), std::string::npos);
  EXPECT_NE(md.find("not checked"), std::string::npos);
  EXPECT_EQ(RenderMarkdownReport(json(nullptr)).substr(0, 13), "# qlcc report");
}

TEST(MarkdownReport, NumbersRoundedForReadingJsonExact) {
  const json report = CompleteReport(testing::GoodSample().document, {});
  const std::string md = RenderMarkdownReport(report);
  EXPECT_NE(md.find("| hi P0 / (1 - e_ss*) | 5.0505 |"), std::string::npos);
  EXPECT_EQ(report["existence"]["largest_trackable_step"]["positive"].get<double>(), 5.0 / 0.99);
  // Infinite C0 (the servo's integral action) is "inf" in both.
  EXPECT_EQ(report["existence"]["C0"], "inf");
  EXPECT_NE(md.find("| C0 (controller DC gain) | inf |"), std::string::npos);
  // Counts are exact, not rounded to 5 digits.
  const std::int64_t samples = report["quasilinear"]["monte_carlo"]["samples"];
  EXPECT_NE(md.find(std::to_string(samples) + " samples, seed 20261212"), std::string::npos);
}

// The predicted-against-simulated table: each row's relative difference is
// (simulated - predicted) / |predicted| of the document's own figures.
TEST(MarkdownReport, ComparisonRowsAreTheDocumentsFigures) {
  const json& doc = testing::GoodSample().document;
  const std::string md = Markdown(doc);
  ASSERT_TRUE(doc["design"].contains("predicted") && doc["design"].contains("predicted_quasilinear"));
  const json& linear = doc["design"]["predicted"];
  const json& quasilinear = doc["design"]["predicted_quasilinear"];
  const json& simulated = doc["verification"];
  const std::string quasilinear_source = "step, quasilinear (N = " + FormatNumber(quasilinear["N"].get<double>()) + ")";
  for (const char* key : {"overshoot_pct", "settling_time_s", "rise_time_s", "max_abs_u"}) {
    for (const auto& [predicted, source] :
         {std::pair{&linear, std::string("step, linear (N = 1)")}, std::pair{&quasilinear, quasilinear_source}}) {
      const double p = (*predicted)[key], s = simulated[key];
      const std::string row = "| " + std::string(key) + " | " + source + " | " + FormatNumber(p) + " | " +
                              FormatNumber(s) + " | " + FormatRelativeDifference(p, s) + " |";
      EXPECT_NE(md.find(row), std::string::npos) << row;
    }
  }
  const json& used = doc["quasilinear"]["solutions"][doc["quasilinear"]["selected"].get<std::size_t>()];
  const json& mc = doc["quasilinear"]["monte_carlo"];
  const std::string n_row = "| N | random reference | " + FormatNumber(used["N"].get<double>()) + " | " +
                            FormatNumber(mc["N_effective"].get<double>()) + " | ";
  EXPECT_NE(md.find(n_row), std::string::npos) << n_row;
}

// A Monte Carlo that did not finish leaves a note instead of figures; report.md
// says so where the figures would be, with the note's text (which says when).
TEST(MarkdownReport, DivergedMonteCarloIsSaidWhereItsFiguresWouldBe) {
  json doc = testing::GoodSample().document;
  doc["quasilinear"].erase("monte_carlo");
  const std::string note = "not run: Monte Carlo: the saturated loop diverged after 812 samples (0.812 s)";
  doc["quasilinear"]["monte_carlo_note"] = note;
  const std::string md = Markdown(doc);
  // The quasilinear section is the sixth (the order of the pipeline).
  const std::vector<std::string> titles = MarkdownSectionTitles();
  ASSERT_GE(titles.size(), 7u);
  const std::size_t section = md.find("\n## " + titles[5] + "\n");
  const std::size_t next = md.find("\n## " + titles[6] + "\n");
  const std::size_t said = md.find("): " + note + ".\n");
  ASSERT_NE(said, std::string::npos) << md;
  EXPECT_GT(said, section);
  EXPECT_LT(said, next);
  EXPECT_EQ(md.find("| statistic | simulated |"), std::string::npos);
}

// The pole table pairs each s with the discrete pole nearest exp(s T),
// whatever order the two lists come in; a discrete pole without a partner
// gets a row of its own.
TEST(MarkdownReport, PoleTablePairsEachSWithItsZ) {
  json doc = testing::GoodSample().document;
  doc["spec"]["implementation"]["sample_time_s"] = 0.01;
  doc["design"]["closed_loop_poles"] = {
      {"continuous", {{{"re", -10.0}, {"im", 0.0}}, {{"re", -50.0}, {"im", 0.0}}}},
      {"discrete",
       {{{"re", std::exp(-0.5)}, {"im", 0.0}}, {{"re", 0.2}, {"im", 0.0}}, {{"re", std::exp(-0.1)}, {"im", 0.0}}}}};
  const std::string md = Markdown(doc);
  EXPECT_NE(md.find("| -10 | 0.90484 | 0.90484 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| -50 | 0.60653 | 0.60653 |"), std::string::npos);
  EXPECT_NE(md.find("|  | 0.2 | 0.2 |"), std::string::npos);
  // Two close poles: in list order the first s would take the second's
  // partner (its nearest), leaving it the far one; the nearest pairs go first.
  doc["design"]["closed_loop_poles"] = {
      {"continuous", {{{"re", -20.0}, {"im", 0.0}}, {{"re", -21.0}, {"im", 0.0}}}},
      {"discrete", {{{"re", std::exp(-0.21)}, {"im", 0.0}}, {{"re", 0.5}, {"im", 0.0}}}}};
  const std::string close = Markdown(doc);
  EXPECT_NE(close.find("| -21 | 0.81058 | 0.81058 |"), std::string::npos) << close;
  EXPECT_NE(close.find("| -20 | 0.5 | 0.5 |"), std::string::npos);
}

// Open-loop stability as `qlcc check` words it: a pole on the imaginary
// axis is marginal, one to its right unstable.
TEST(MarkdownReport, OpenLoopStabilityTellsMarginalFromUnstable) {
  json doc = testing::GoodSample().document;
  doc["plant"]["stable"] = false;
  doc["plant"]["poles"] = {{{"re", 0.0}, {"im", 0.0}}, {{"re", -2.0}, {"im", 0.0}}};
  EXPECT_NE(Markdown(doc).find("| open-loop stability | marginally stable (1 pole(s) on the imaginary axis) |"),
            std::string::npos);
  doc["plant"]["poles"] = {{{"re", 0.0}, {"im", 0.0}}, {{"re", 3.0}, {"im", 0.0}}};
  EXPECT_NE(Markdown(doc).find("| open-loop stability | unstable (1 pole(s) with Re > 0, 1 on the imaginary axis) |"),
            std::string::npos);
  doc["plant"]["poles"] = {{{"re", 0.0}, {"im", 0.0}}, {{"re", 0.0}, {"im", 0.0}}};  // a double integrator
  EXPECT_NE(Markdown(doc).find("| open-loop stability | unstable (0 pole(s) with Re > 0, 2 on the imaginary axis, "
                               "repeated there) |"),
            std::string::npos);
}

// A list of indicators ends in a full stop, with no separator left before it.
TEST(MarkdownReport, IndicatorsWithoutADanglingSeparator) {
  json doc = testing::GoodSample().document;
  doc["quasilinear"]["srs"] = 0.25;
  doc["quasilinear"].erase("truncation_indicator");
  const std::string md = Markdown(doc);
  EXPECT_NE(md.find("SRS = sigma_e / sigma_r = 0.25.\n"), std::string::npos) << md;
  EXPECT_EQ(md.find("; ."), std::string::npos);
}

// plant.units, from the spec to report.json, the headings and the plots'
// axes; without them the headings are bare and the axes say none was given.
TEST(MarkdownReport, UnitsOfThePlantInHeadingsAndAxes) {
  const testing::Sample& sample = testing::GoodSample();
  EXPECT_EQ(sample.document["plant"]["units"], json({{"input", nullptr}, {"output", nullptr}, {"time", "s"}}));
  const std::string bare = Markdown(sample.document);
  EXPECT_NE(bare.find("| e_ss | max abs u | saturated fraction | hold: y p-p | hold: u p-p |"), std::string::npos);
  EXPECT_EQ(sample.plots.output_unit, "output units");
  EXPECT_EQ(sample.plots.input_unit, "input units");

  Problem problem = sample.problem;
  problem.spec.plant.units = {"V", "mm"};
  driver::CompileRun run = sample.run;
  run.results.problem = &problem;
  const json doc = BuildReportDocument(run.results);
  EXPECT_EQ(doc["plant"]["units"], json({{"input", "V"}, {"output", "mm"}, {"time", "s"}}));
  const std::string md = Markdown(doc);
  EXPECT_NE(md.find("| e_ss | max abs u (V) | saturated fraction | hold: y p-p (mm) | hold: u p-p (V) |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| actuator saturation (deviation from u0) | [-5, 5] V |"), std::string::npos);
  EXPECT_NE(md.find("| reference | step up to r0* = 2 mm"), std::string::npos);
  EXPECT_NE(md.find("| units (plant.units) | input u: V, output y: mm, time: s |"), std::string::npos);
  EXPECT_NE(md.find("| limits [lo, hi] (V) | [-5, 5] |"), std::string::npos);
  EXPECT_NE(md.find("| r0* (largest step) (mm) | 2 |"), std::string::npos);
  EXPECT_NE(md.find("| sigma_u (V) | "), std::string::npos);
  EXPECT_NE(md.find("| sigma_e (mm) | "), std::string::npos);
  // Gains carry output per input (P0) and input per output (C0).
  const std::string p0 = FormatNumber(doc["plant"]["dc_gain"].get<double>());
  EXPECT_NE(md.find("| DC gain P0 = G_P(0) | " + p0 + " mm/V |"), std::string::npos);
  EXPECT_NE(md.find("| P0 (plant DC gain) | " + p0 + " mm/V |"), std::string::npos);
  EXPECT_NE(md.find("| C0 (controller DC gain) | inf V/mm |"), std::string::npos);
  json compound = doc;
  compound["plant"]["units"] = {{"input", "m/s"}, {"output", "N m"}, {"time", "s"}};
  const std::string cm = Markdown(compound);
  EXPECT_NE(cm.find("| DC gain P0 = G_P(0) | " + p0 + " N m/(m/s) |"), std::string::npos);
  EXPECT_NE(cm.find("| C0 (controller DC gain) | inf (m/s)/(N m) |"), std::string::npos);
  // The operating point and the recovery of a loop around an unstable plant.
  json upset = doc;
  upset["plant"]["operating_point"] = {
      {"u0", 1.2}, {"y0", 20}, {"u_min", 0}, {"u_max", 12}, {"source", "plant.operating_point"}};
  upset["verification"]["recovery"] = {
      {"band", 0.04},
      {"run_s", 0.45},
      {"pulses", json::array({{{"duration_s", 0.002}, {"largest_recovered", 18.9}, {"smallest_failed", 19}}})},
      {"initial_deviation", {{"positive", {{"largest_recovered", 14.9}, {"smallest_failed", 15}}}}}};
  const std::string um = Markdown(upset);
  EXPECT_NE(um.find("u0 = 1.2 V, y0 = 20 mm (plant.operating_point); absolute limits [0, 12] V;"), std::string::npos)
      << um;
  EXPECT_NE(um.find("(y back inside +-0.04 mm of the operating point"), std::string::npos);
  EXPECT_NE(um.find("| load pulse at the plant input for 0.002 s | 18.9 V | 19 V |"), std::string::npos);
  EXPECT_NE(um.find("| initial deviation of y, positive | 14.9 mm | 15 mm |"), std::string::npos);
  const PlotData plots = BuildPlotData(run.results);
  EXPECT_EQ(plots.output_unit, "mm");
  EXPECT_EQ(plots.input_unit, "V");
  // The legends: the step's size and the limits with their units.
  ASSERT_TRUE(plots.step.has_value());
  std::set<std::string> legend;
  for (const PlotSeries& s : StepResponseFigure(*plots.step, plots.output_unit).series) legend.insert(s.label);
  const Figure effort = ControlEffortFigure(*plots.step, plots.input_unit);
  for (const ReferenceLine& l : effort.reference_lines) legend.insert(l.label);
  EXPECT_TRUE(legend.contains("y, r#d0#u = +2 mm")) << fmt::format("{}", fmt::join(legend, " | "));
  EXPECT_TRUE(legend.contains("u#dmax#u = 5 V"));
  EXPECT_TRUE(legend.contains("u#dmin#u = -5 V"));
}

// Each step figure against both predictions, the quasilinear one labelled
// with its N, and the paragraph that says why they differ.
TEST(MarkdownReport, StepRowsAgainstTheQuasilinearAndTheLinearPrediction) {
  json doc = testing::GoodSample().document;
  ASSERT_TRUE(doc["design"]["predicted"].is_object());
  json q = doc["design"]["predicted"];
  q["N"] = 0.8;
  q["overshoot_pct"] = 2.0;
  doc["design"]["predicted_quasilinear"] = q;
  const std::string md = Markdown(doc);
  const std::string simulated = FormatNumber(doc["verification"]["overshoot_pct"].get<double>());
  EXPECT_NE(md.find("| overshoot_pct | step, quasilinear (N = 0.8) | 2 | " + simulated + " |"), std::string::npos)
      << md;
  EXPECT_NE(md.find("| overshoot_pct | step, linear (N = 1) | "), std::string::npos);
  EXPECT_NE(md.find("The quasilinear prediction is the verified loop with the saturation replaced by its "
                    "equivalent gain v = N u"),
            std::string::npos);
  doc["design"].erase("predicted_quasilinear");
  EXPECT_EQ(Markdown(doc).find("The quasilinear prediction"), std::string::npos);
}

// Coefficients in prose to the digits they have: a computed 0.8000000000000002
// reads 0.8, a coefficient as written (208362.7) stays whole.
TEST(MarkdownReport, TransferFunctionWithoutRoundingNoise) {
  json doc = testing::GoodSample().document;
  doc["plant"]["numerator"] = {0.8000000000000002, 1};
  doc["plant"]["denominator"] = {1, 212.615, -208362.7};
  doc["plant"]["transfer_function"] = "(0.8000000000000002 s + 1) / (s^2 + 212.615 s - 208362.7)";
  doc["spec"]["plant"]["transfer_function"] = doc["plant"]["transfer_function"];
  const std::string md = Markdown(doc);
  EXPECT_NE(md.find("G_P(s) = `(0.8 s + 1) / (s^2 + 212.615 s - 208362.7)`"), std::string::npos) << md;
  EXPECT_NE(md.find("| plant | tf: `(0.8 s + 1) / (s^2 + 212.615 s - 208362.7)` |"), std::string::npos);
  EXPECT_EQ(md.find("0.8000000000000002"), std::string::npos);
}

// The observer's poles are in report.md, not only in report.json.
TEST(MarkdownReport, ObserverPolesShown) {
  json doc = testing::GoodSample().document;
  const std::string servo = Markdown(doc);
  EXPECT_NE(servo.find("Observer poles (current form): placed at s = "), std::string::npos);
  EXPECT_NE(servo.find("; achieved z = " + FormatComplex({doc["design"]["servo"]["achieved_observer_poles_z"][0]["re"].get<double>(),
                                                          doc["design"]["servo"]["achieved_observer_poles_z"][0]["im"].get<double>()})),
            std::string::npos)
      << servo;
  doc["design"].erase("servo");
  doc["design"]["adrc"] = {{"observer_bandwidth_rad_s", 900.0},
                           {"achieved_observer_poles_z", {{{"re", 0.5}, {"im", 0.0}}, {{"re", 0.25}, {"im", 0.0}}}}};
  EXPECT_NE(Markdown(doc).find("placed at exp(-wo T) with wo = 900 rad/s: achieved z = 0.5, 0.25"), std::string::npos);
}

TEST(MarkdownReport, TableCellsEscapePipesAndMarkup) {
  const std::string md = Markdown(testing::GoodSample().document);
  EXPECT_NE(md.find("a fixed PI \\| same plant"), std::string::npos);
  json doc = json::object();
  doc["name"] = "<script>";
  EXPECT_EQ(Lines(Markdown(doc))[0], "# qlcc report: &lt;script>");
}

TEST(MarkdownReport, TheoryLinksPointAtHeadingsOfTheShippedTheoryPage) {
  const std::string md = Markdown(testing::GoodSample().document);
  std::ifstream in(std::string(QLCC_SOURCE_DIR) + "/dsl-spec/qlc-theory.md");
  ASSERT_TRUE(in) << "dsl-spec/qlc-theory.md";
  // GitHub's anchors of the page's "## N. ..." headings.
  std::set<std::string> anchors;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("## ", 0) != 0) continue;
    std::string slug;
    for (char c : line.substr(3)) {
      if (std::isalnum(static_cast<unsigned char>(c))) slug += static_cast<char>(std::tolower(c));
      else if (c == ' ' || c == '-') slug += '-';
      else if (c == '_') slug += c;
    }
    anchors.insert(slug);
  }
  std::regex link(R"(\[qlc-theory\.md section (\d+)\]\(qlc-theory\.md#([^)]+)\))");
  int links = 0;
  for (auto it = std::sregex_iterator(md.begin(), md.end(), link); it != std::sregex_iterator(); ++it) {
    ++links;
    EXPECT_TRUE(anchors.count((*it)[2])) << (*it)[2];
    EXPECT_EQ((*it)[2].str().rfind((*it)[1].str() + "-", 0), 0u);  // section N links to heading N
  }
  EXPECT_GE(links, 8);
}

}  // namespace
}  // namespace qlcc::report
