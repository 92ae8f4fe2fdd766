// The report document (report_document.h) of the sample compile and of
// typed results changed where a property needs it.
#include "compiler/report/report_document.h"

#include <cmath>
#include <functional>
#include <map>
#include <regex>
#include <set>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <gtest/gtest.h>

#include "compiler/report/markdown_report.h"
#include "compiler/report/write_report.h"
#include "tests/unit/report/sample_report.h"

namespace qlcc::report {
namespace {

using nlohmann::json;

TEST(ReportDocument, VerdictKindOfEachOutcome) {
  EXPECT_EQ(testing::GoodSample().document["verdict"]["kind"], "met");
  EXPECT_EQ(testing::GoodSample().document["verdict"]["failure"], nullptr);
  const json& infeasible = testing::InfeasibleSample().document["verdict"];
  EXPECT_EQ(infeasible["kind"], "proven_infeasible");
  EXPECT_EQ(infeasible["exists"], false);
  EXPECT_EQ(infeasible["failure"]["stage"], "existence");
  EXPECT_EQ(infeasible["failure"]["pointer"], "/reference/step");
  // A design that misses a spec is "not found", not "proven infeasible".
  CompileResults missed = testing::GoodSample().run.results;
  missed.design->verification->meets_specs = false;
  missed.failure = PipelineFailure{PipelineStage::kVerification, {}};
  EXPECT_EQ(BuildReportDocument(missed)["verdict"]["kind"], "not_found");
}

// The verification is the shipped loop's (the emitted arithmetic, over the
// ladder and the transition); the worst case over the declared steps is the
// verification's effort figure, and each run keeps its own.
TEST(ReportDocument, VerificationFiguresAreTheWorstRun) {
  const CompileResults& r = testing::GoodSample().run.results;
  const json& v = testing::GoodSample().document["verification"];
  ASSERT_TRUE(r.shipped.has_value());
  EXPECT_EQ(v["arithmetic"], "q31");
  ASSERT_EQ(v["runs"].size(), r.shipped->runs.size());
  double worst_u = 0.0;
  for (std::size_t i = 0; i < v["runs"].size(); ++i) {
    const verify::StepRun& run = r.shipped->runs[i];
    EXPECT_EQ(v["runs"][i]["max_abs_u"].get<double>(), run.effort.max_abs_u);
    EXPECT_EQ(v["runs"][i]["step"].get<double>(), run.step);
    if (run.kind == verify::StepRun::Kind::kStep) worst_u = std::max(worst_u, run.effort.max_abs_u);
  }
  EXPECT_EQ(v["max_abs_u"].get<double>(), worst_u);
  EXPECT_EQ(v["meets_specs"], true);
}

// One convention for numbers JSON lacks: an infinite figure is "inf" wherever
// it appears (a run that never settles), never null.
TEST(ReportDocument, NonFiniteFiguresAreStrings) {
  CompileResults r = testing::GoodSample().run.results;
  r.shipped->runs[0].response.settling_time_s = std::numeric_limits<double>::infinity();
  const json doc = BuildReportDocument(r);
  EXPECT_EQ(doc["verification"]["runs"][0]["settling_time_s"], "inf");
  EXPECT_EQ(doc["verification"]["settling_time_s"], "inf");
}

// Every fixed-point signal has its Q format once, with its bound.
TEST(ReportDocument, FixedPointSignalsCarryTheirFormat) {
  const json& fx = testing::GoodSample().document["codegen"]["fixed_point"];
  const codegen::FixedPointRealization& f = *testing::GoodSample().run.results.codegen->fixed_point;
  ASSERT_EQ(fx["signals"].size(), 3u);
  EXPECT_EQ(fx["signals"][0]["name"], "r");
  // A word of W bits, W - 1 after the sign; Q(W - 1 - f).f.
  EXPECT_EQ(fx["signals"][0]["q_format"],
            "Q" + std::to_string(f.word_bits - 1 - f.r.frac_bits) + "." + std::to_string(f.r.frac_bits));
  EXPECT_EQ(fx["states"].size(), f.states.size());
  EXPECT_FALSE(testing::GoodSample().document["codegen"].contains("q_formats"));
}

// The tf design uses the largest-N quasilinear solution; the document marks
// that one as selected (solutions are listed in ascending N), report.md says
// "(used)" beside it, and the histogram's Gaussian is that solution's.
TEST(ReportDocument, TfDesignSelectsTheLargestNSolution) {
  CompileResults r = testing::GoodSample().run.results;
  design::TfGainDesign tf;
  tf.K = 2.0;
  qlc::QuasilinearSolution low, high;
  low.N = 0.3;
  low.sigma_u = 3.0;
  high.N = 0.9;
  high.sigma_u = 1.0;
  tf.solutions = {low, high};
  r.design->architecture_design = tf;
  r.design->quasilinear.reset();
  const json doc = BuildReportDocument(r);
  ASSERT_EQ(doc["quasilinear"]["solutions"].size(), 2u);
  EXPECT_EQ(doc["quasilinear"]["selected"], 1);
  EXPECT_EQ(doc["quasilinear"]["solutions"][1]["N"].get<double>(), 0.9);
  const std::string md = RenderMarkdownReport(CompleteReport(doc, {}));
  EXPECT_NE(md.find("| 2 (used) | 0.9 |"), std::string::npos);
  EXPECT_NE(md.find("Quasilinear gain used: N = 0.9."), std::string::npos);
  const PlotData plots = BuildPlotData(r);
  ASSERT_TRUE(plots.u_histogram.has_value());
  EXPECT_EQ(plots.u_histogram->predicted_sigma_u, 1.0);
}

// C0 is the controller's DC gain: K G_C(0) for a tf design (here
// 2 x 200 / 1 = 400), infinite for the servo's integral action, and the
// trackable domain (1/C0 + P0) [lo, hi] follows it (qlc-theory.md section 3).
TEST(ReportDocument, ControllerDcGainOfATfDesign) {
  EXPECT_EQ(testing::GoodSample().document["existence"]["C0"], "inf");
  CompileResults r = testing::GoodSample().run.results;
  Problem p = *r.problem;
  p.spec.controller.architecture = Architecture::kTf;
  p.spec.controller.tf = lti::MakeTransferFunction((Eigen::VectorXd(1) << 200.0).finished(),
                                                   (Eigen::VectorXd(2) << 1.0, 1.0).finished());
  r.problem = &p;
  design::TfGainDesign tf;
  tf.K = 2.0;
  r.design->architecture_design = tf;
  const json doc = BuildReportDocument(r);
  EXPECT_EQ(doc["existence"]["C0"].get<double>(), 400.0);
  EXPECT_DOUBLE_EQ(doc["existence"]["trackable_domain"]["hi"].get<double>(), (1.0 / 400.0 + 1.0) * 5.0);
}

// Each computed figure once: no number with more than six significant digits
// appears at two places of the sample's report.json. Equal values that are
// one figure seen twice by construction are not counted: a run's figure and
// the worst case over the runs (the verification's and the effort's
// aggregates), the real parts of a conjugate pair, the requested poles and
// the achieved ones of an exact placement, a gain and the realization's
// coefficient it becomes; the linear and the quasilinear predictions,
// different loops whose figures equal the simulation's while the saturation
// stays inactive and N = 1 (and whose N is the used solution's); a
// crossover's margin and frequency, the least of which is the loop's margin;
// and the sampled loop's poles, which hold the design's (equal to 1e-12, and
// often to the last bit, when both eigensolvers balance the same loop).
TEST(ReportDocument, EachFigureOnce) {
  const json doc = CompleteReport(testing::GoodSample().document, {});
  std::map<double, std::set<std::string>> where;
  std::function<void(const json&, const std::string&)> walk = [&](const json& j, const std::string& path) {
    if (j.is_object()) {
      for (const auto& [k, v] : j.items()) walk(v, path + "/" + k);
    } else if (j.is_array()) {
      for (std::size_t i = 0; i < j.size(); ++i) walk(j[i], path + "/" + std::to_string(i));
    } else if (j.is_number_float()) {
      const double x = j.get<double>();
      // Round numbers (spec inputs, 0, 1, 0.5) legitimately recur.
      if (std::abs(x - std::stod(fmt::format("{:.6g}", x))) == 0.0) return;
      std::string p = std::regex_replace(path, std::regex("/[0-9]+/(re|im)$"), "/$1");  // a pair, once
      p = std::regex_replace(p, std::regex("/(achieved_|requested_)"), "/");         // exact placement
      // Runs of either sign share figures; so do the float64 reference's.
      if (p.rfind("/verification/runs/", 0) == 0 || p.rfind("/verification/float64_reference/", 0) == 0 ||
          p.rfind("/verification/design_loop/", 0) == 0 || p.rfind("/design/predicted/", 0) == 0 ||
          p.rfind("/design/predicted_quasilinear/", 0) == 0 || p.rfind("/design/controller/", 0) == 0 ||
          p.rfind("/verification/sampled_loop/gain_crossovers/", 0) == 0 ||
          p.rfind("/verification/sampled_loop/phase_crossovers/", 0) == 0 ||
          p.rfind("/verification/sampled_loop/closed_loop_poles_z/", 0) == 0)
        return;
      where[x].insert(p);
    }
  };
  walk(doc, "");
  const std::set<std::string> aggregates = {"/verification/overshoot_pct", "/verification/settling_time_s",
                                            "/verification/rise_time_s", "/verification/steady_state_error",
                                            "/verification/max_abs_u", "/verification/effort/peak_limit_usage"};
  for (const auto& [value, paths] : where) {
    std::vector<std::string> others;
    for (const std::string& p : paths)
      if (!aggregates.count(p)) others.push_back(p);
    EXPECT_LE(others.size(), 1u) << value << " at " << fmt::format("{}", fmt::join(others, ", "));
  }
}

}  // namespace
}  // namespace qlcc::report
