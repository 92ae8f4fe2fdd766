#include "compiler/report/stage_layouts.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "compiler/report/report_json.h"

namespace qlcc::report {
namespace {

using nlohmann::json;

json ComplexList(const json& list) {
  json out = json::array();
  if (!list.is_array()) return out;
  for (const json& z : list) {
    if (auto c = ReadComplex(z)) out.push_back(JsonComplex(*c));
  }
  return out;
}

void FillIfAbsent(json& obj, const char* key, const json& value) {
  if (value.is_null()) return;
  if (!obj.contains(key) || obj[key].is_null()) obj[key] = value;
}

void LiftDesign(json& doc) {
  if (!doc.contains("design") || !doc["design"].is_object()) return;
  json& d = doc["design"];
  const json& ex = At(d, "/existence");
  if (ex.is_object() && (!doc.contains("existence") || doc["existence"].is_null())) {
    json e = {{"exists", ex.value("exists", false)}, {"theory_section", "3"}};
    FillIfAbsent(e, "P0", At(ex, "/plant_dc_gain"));
    FillIfAbsent(e, "bound", At(ex, "/existence_bound"));
    const json& steps = At(ex, "/steps");
    if (steps.is_array() && !steps.empty()) {
      double hi = -HUGE_VAL, lo = HUGE_VAL;
      for (const json& s : steps)
        if (auto v = ReadNumber(s)) hi = std::max(hi, *v), lo = std::min(lo, *v);
      if (std::isfinite(hi)) e["r0_max"] = hi;
      if (std::isfinite(lo) && lo < 0) e["r0_min"] = lo;
    }
    const json& largest = At(ex, "/largest_trackable_step");
    if (largest.is_object())
      e["trackable_domain"] = {{"lo", largest.value("negative", json(nullptr))},
                               {"hi", largest.value("positive", json(nullptr))}};
    const json& limits = At(d, "/controller/limits");
    if (limits.is_array() && limits.size() == 2) {
      e["lo"] = limits[0];
      e["hi"] = limits[1];
    } else if (const json& sat = At(doc, "/spec/saturation"); sat.is_object()) {
      FillIfAbsent(e, "lo", At(sat, "/min"));
      FillIfAbsent(e, "hi", At(sat, "/max"));
    }
    FillIfAbsent(e, "e_ss_max", At(doc, "/spec/specs/steady_state_error"));
    if (!ex.value("reason", std::string()).empty()) e["reason"] = ex["reason"];
    doc["existence"] = e;
  }
  if (const json& ab = At(d, "/adjoint_bandwidth"); ab.is_object())
    if (!doc.contains("adjoint_bandwidth") || doc["adjoint_bandwidth"].is_null()) {
      doc["adjoint_bandwidth"] = ab;
      doc["adjoint_bandwidth"]["theory_section"] = "4";
    }

  if (!d.contains("gains")) {
    json gains = json::object();
    if (const json& s = At(d, "/servo"); s.is_object()) {
      const json& K = At(s, "/K");
      if (K.is_array())
        for (std::size_t i = 0; i < K.size(); ++i) gains[fmt::format("K{}", i + 1)] = K[i];
      FillIfAbsent(gains, "k_i", At(s, "/k_i"));
      FillIfAbsent(gains, "k_aw", At(s, "/k_aw"));
      const json& L = At(s, "/L");
      if (L.is_array())
        for (std::size_t i = 0; i < L.size(); ++i) gains[fmt::format("L{}", i + 1)] = L[i];
    } else if (const json& a = At(d, "/adrc"); a.is_object()) {
      for (const char* k : {"b0", "wc", "wo"}) FillIfAbsent(gains, k, At(a, std::string("/") + k));
      const json& k = At(a, "/k");
      if (k.is_array())
        for (std::size_t i = 0; i < k.size(); ++i) gains[fmt::format("k{}", i + 1)] = k[i];
      const json& L = At(a, "/L");
      if (L.is_array())
        for (std::size_t i = 0; i < L.size(); ++i) gains[fmt::format("L{}", i + 1)] = L[i];
    }
    if (!gains.empty()) d["gains"] = gains;
  }
  if (!d.contains("closed_loop_poles")) {
    json s, z;
    if (const json& sv = At(d, "/servo"); sv.is_object()) {
      s = At(sv, "/poles_s");
      z = At(sv, "/achieved_poles_z").is_array() ? At(sv, "/achieved_poles_z") : At(sv, "/poles_z");
    } else if (const json& a = At(d, "/adrc"); a.is_object()) {
      s = At(a, "/closed_loop_poles_s");
      z = At(a, "/closed_loop_poles_z");
    }
    if (s.is_array() || z.is_array())
      d["closed_loop_poles"] = {{"continuous", ComplexList(s)}, {"discrete", ComplexList(z)}};
  }
  FillIfAbsent(d, "N", At(d, "/quasilinear/N"));
  FillIfAbsent(d, "sample_time_s", At(d, "/controller/sample_time"));
  if (d.contains("feasible") && d["feasible"] == false && !d.value("reason", std::string()).empty() &&
      !doc.contains("failure")) {
    const bool no_existence = At(d, "/existence/exists") == false;
    doc["failure"] = {{"stage", no_existence ? "existence" : "design"}, {"message", d["reason"]}};
  }
  // The design's own quasilinear solution stands in for the analysis when
  // the driver gave none.
  const json& dq = At(d, "/quasilinear");
  if (dq.is_object() && (!doc.contains("quasilinear") || doc["quasilinear"].is_null()) &&
      At(dq, "/solutions").is_array())
    doc["quasilinear"] = {{"solutions", dq["solutions"]}, {"selected", 0}};
}

void LiftVerification(json& doc) {
  if (!doc.contains("verification") || !doc["verification"].is_object()) return;
  json& v = doc["verification"];
  const json& runs = At(v, "/runs");
  if (!runs.is_array()) return;
  if (!v.contains("steps")) {
    json steps = json::array();
    for (const json& r : runs) {
      json s = {{"r0", r.value("step", json(nullptr))}};
      for (const char* k : {"overshoot_pct", "settling_time_s", "rise_time_s", "steady_state_error",
                            "max_abs_u", "saturated_fraction"})
        s[k] = r.value(k, json(nullptr));
      steps.push_back(s);
    }
    v["steps"] = steps;
  }
  if (!v.contains("checks")) {
    json checks = json::array();
    for (const json& r : runs) {
      const json& cs = At(r, "/checks");
      if (!cs.is_array()) continue;
      for (const json& c : cs) {
        std::string step = r.contains("step") ? " (r0 = " + r["step"].dump() + ")" : "";
        checks.push_back({{"name", c.value("metric", std::string("?")) + step},
                          {"required", c.value("limit", json(nullptr))},
                          {"value", c.value("value", json(nullptr))},
                          {"met", c.value("pass", false)}});
      }
    }
    v["checks"] = checks;
  }
}

void LiftCodegen(json& doc) {
  if (!doc.contains("codegen") || !doc["codegen"].is_object()) return;
  json& c = doc["codegen"];
  FillIfAbsent(c, "multiply_accumulates_per_step", At(c, "/macs_per_step"));
  const json& fp = At(c, "/fixed_point");
  if (!fp.is_object() || c.contains("q_formats")) return;
  const std::string numeric = c.value("numeric", std::string());
  const int word = numeric == "q31" ? 31 : numeric == "q15" ? 15 : 0;
  if (word == 0) return;
  json q = json::object();
  auto add = [&](const std::string& name, const json& bits) {
    if (bits.is_number_integer()) {
      int f = bits.get<int>();
      q[name] = fmt::format("Q{}.{}", word - f, f);
    }
  };
  add("r", At(fp, "/r_frac_bits"));
  add("y", At(fp, "/y_frac_bits"));
  add("u", At(fp, "/u_frac_bits"));
  if (const json& states = At(fp, "/states"); states.is_array())
    for (const json& s : states) add(s.value("name", std::string("state")), At(s, "/frac_bits"));
  c["q_formats"] = q;
}

}  // namespace

json LiftStageLayouts(const json& document) {
  json doc = document.is_object() ? document : json::object();
  LiftDesign(doc);
  LiftVerification(doc);
  LiftCodegen(doc);
  return doc;
}

}  // namespace qlcc::report
