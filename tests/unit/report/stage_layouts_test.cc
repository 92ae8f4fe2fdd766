#include "compiler/report/stage_layouts.h"

#include <gtest/gtest.h>

#include "compiler/report/markdown_report.h"
#include "compiler/report/write_report.h"

namespace qlcc::report {
namespace {

using nlohmann::json;

// The layouts documented in design/design_controller.h and
// verify/verify_design.h (ToJson), codegen/generate_code.h (ReportJson), with
// the maglev numbers of qlc-theory.md section 8 where they matter.
json StageDocument() {
  json design = {
      {"architecture", "servo"},
      {"intent", "inactive"},
      {"feasible", false},
      {"reason", "no speed keeps N >= 0.99 inside the limits"},
      {"existence",
       {{"exists", true},
        {"steps", {0.001, -0.001}},
        {"largest_trackable_step", {{"positive", 0.300042}, {"negative", -0.300042}}},
        {"existence_bound", 0.30307},
        {"plant_dc_gain", 0.016669}}},
      {"adjoint_bandwidth", {{"omega_a", 3.828}, {"zeta", 0.686}, {"wn", 5.83}, {"binding", "overshoot"}}},
      {"servo",
       {{"K", {-2952.8, 19.21, -3459.8}},
        {"k_i", -13649.0},
        {"poles_s", {{-31.305, 0.0}, {-20.0, 5.0}, {-20.0, -5.0}}},
        {"poles_z", {{0.7312, 0.0}, {0.81, 0.04}, {0.81, -0.04}}}}},
      {"quasilinear", {{"N", 0.63}, {"solutions", {{{"N", 0.63}, {"mu_u", 0.0}, {"sigma_u", 11.2}, {"sigma_e", 1e-4}}}}}},
      {"controller", {{"sample_time", 0.001}, {"limits", {-18.0, 18.0}}}},
      {"margins", {{"phase_margin_deg", 41.0}, {"gain_margin_db", 6.2}}}};
  json verification = {
      {"overshoot_pct", 12.0}, {"settling_time_s", 0.4}, {"rise_time_s", 0.05},
      {"steady_state_error", 0.001}, {"max_abs_u", 17.1}, {"saturated_fraction", 0.0},
      {"meets_specs", false},
      {"runs",
       {{{"step", 0.001}, {"overshoot_pct", 12.0}, {"settling_time_s", 0.4}, {"rise_time_s", 0.05},
         {"steady_state_error", 0.001}, {"max_abs_u", 17.1}, {"saturated_fraction", 0.0},
         {"checks", {{{"metric", "overshoot_pct"}, {"value", 12.0}, {"limit", 10.0}, {"pass", false}}}},
         {"meets_specs", false}}}},
      {"failures", {"overshoot 12 % > 10 % at r0 = 0.001"}}};
  json codegen = {{"files", {"maglev.c", "maglev.h"}},
                  {"numeric", "q15"},
                  {"state_bytes", 8},
                  {"macs_per_step", 16},
                  {"fixed_point", {{"r_frac_bits", 12}, {"y_frac_bits", 12}, {"u_frac_bits", 10},
                                   {"states", {{{"name", "eta"}, {"frac_bits", 9}}}}}}};
  return {{"spec", {{"specs", {{"steady_state_error", 0.01}}}}},
          {"design", design}, {"verification", verification}, {"codegen", codegen}};
}

TEST(LiftStageLayouts, DesignVerificationAndCodegenIntoTheReportLayout) {
  const json doc = LiftStageLayouts(StageDocument());
  const json& e = doc["existence"];
  EXPECT_EQ(e["exists"], true);
  EXPECT_EQ(e["P0"], 0.016669);
  EXPECT_EQ(e["bound"], 0.30307);
  EXPECT_EQ(e["r0_max"], 0.001);
  EXPECT_EQ(e["r0_min"], -0.001);
  EXPECT_EQ(e["lo"], -18.0);
  EXPECT_EQ(e["e_ss_max"], 0.01);
  EXPECT_EQ(e["trackable_domain"]["hi"], 0.300042);
  EXPECT_EQ(doc["adjoint_bandwidth"]["omega_a"], 3.828);
  const json& d = doc["design"];
  EXPECT_EQ(d["gains"]["K1"], -2952.8);
  EXPECT_EQ(d["gains"]["K3"], -3459.8);
  EXPECT_EQ(d["gains"]["k_i"], -13649.0);
  EXPECT_EQ(d["closed_loop_poles"]["continuous"][1], (json{{"re", -20.0}, {"im", 5.0}}));
  EXPECT_EQ(d["closed_loop_poles"]["discrete"].size(), 3u);
  EXPECT_EQ(d["N"], 0.63);
  EXPECT_EQ(d["sample_time_s"], 0.001);
  EXPECT_EQ(doc["failure"]["stage"], "design");
  EXPECT_EQ(doc["quasilinear"]["solutions"][0]["sigma_u"], 11.2);
  const json& v = doc["verification"];
  EXPECT_EQ(v["steps"][0]["r0"], 0.001);
  EXPECT_EQ(v["checks"][0]["name"], "overshoot_pct (r0 = 0.001)");
  EXPECT_EQ(v["checks"][0]["required"], 10.0);
  EXPECT_EQ(v["checks"][0]["met"], false);
  // Q formats of a 16-bit word: Q(15 - f).f.
  EXPECT_EQ(doc["codegen"]["q_formats"]["y"], "Q3.12");
  EXPECT_EQ(doc["codegen"]["q_formats"]["u"], "Q5.10");
  EXPECT_EQ(doc["codegen"]["q_formats"]["eta"], "Q6.9");
  EXPECT_EQ(doc["codegen"]["multiply_accumulates_per_step"], 16);
}

TEST(LiftStageLayouts, DriverKeysWin) {
  json in = StageDocument();
  in["existence"] = {{"exists", false}};
  in["design"]["gains"] = {{"k", 1.0}};
  const json doc = LiftStageLayouts(in);
  EXPECT_EQ(doc["existence"], (json{{"exists", false}}));
  EXPECT_EQ(doc["design"]["gains"], (json{{"k", 1.0}}));
}

TEST(LiftStageLayouts, MarkdownOfTheStageLayoutsShowsTheirNumbers) {
  const std::string md = RenderMarkdownReport(CompleteReport(StageDocument(), {}));
  EXPECT_NE(md.find("> **Failed** (design): no speed keeps N >= 0.99 inside the limits"), std::string::npos);
  EXPECT_NE(md.find("| `K1` | -2952.8 |"), std::string::npos);
  EXPECT_NE(md.find("| -20 + 5j | 0.81 + 0.04j | 0.81099 |"), std::string::npos);  // |z| = hypot(0.81, 0.04)
  EXPECT_NE(md.find("| `y` | Q3.12 |"), std::string::npos);
  EXPECT_NE(md.find("| overshoot_pct (r0 = 0.001) | 10 | 12 | **no** |"), std::string::npos);
}

}  // namespace
}  // namespace qlcc::report
