#include "compiler/report/markdown_report.h"

#include <cctype>
#include <cmath>
#include <complex>
#include <limits>
#include <map>
#include <sstream>
#include <tuple>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "compiler/lti/pole_stability.h"
#include "compiler/lti/transfer_function.h"
#include "compiler/qlc/root_locus.h"
#include "compiler/report/format_number.h"
#include "compiler/report/unit_text.h"
#include "compiler/report/report_json.h"

namespace qlcc::report {
namespace {

using nlohmann::json;

// Headings of dsl-spec/qlc-theory.md, for the links' anchors.
const std::map<int, std::string>& TheoryHeadings() {
  static const std::map<int, std::string> headings = {
      {1, "1. Stochastic linearization of a saturation"},
      {2, "2. The quasilinear gain equations (reference tracking, d = 0, linear sensor)"},
      {3, "3. Trackable domain and controller existence (step tracking)"},
      {4, "4. Adjoint bandwidth (steps -> random references)"},
      {5, "5. Performance indicators and loci"},
      {6, "6. Quasilinear state feedback (servo loop)"},
      {7, "7. Linear ADRC (extended state observer)"},
      {8, "8. The maglev plant (seed chapter 2)"},
      {9, "9. Known accuracy limits (measured)"},
      {10, "10. Reproduced seed examples (numbers to test against)"}};
  return headings;
}

// The anchor a code host (GitHub's rule) gives a heading.
std::string Slug(const std::string& heading) {
  std::string slug;
  for (char c : heading) {
    unsigned char u = static_cast<unsigned char>(c);
    if (std::isalnum(u)) slug += static_cast<char>(std::tolower(u));
    else if (c == ' ' || c == '-') slug += '-';
    else if (c == '_') slug += '_';
  }
  return slug;
}

enum Sec {
  kVerdict,
  kSpec,
  kPlant,
  kExistence,
  kAdjoint,
  kQuasilinear,
  kLocus,
  kDesign,
  kPredicted,
  kDisturbance,
  kNoise,
  kRobustness,
  kBaselines,
  kCode,
  kConventions
};

class Writer {
 public:
  Writer(const json& report, const MarkdownOptions& options) : r_(report), o_(options) {}

  std::string Render() {
    Title();
    Failure();
    Verdict();
    Spec();
    Plant();
    Existence();
    Adjoint();
    Quasilinear();
    Locus();
    Design();
    Predicted();
    Disturbance();
    Noise();
    Robustness();
    Baselines();
    Code();
    Conventions();
    return out_.str();
  }

 private:
  // --- helpers -------------------------------------------------------------
  std::string Theory(int section) const {
    auto it = TheoryHeadings().find(section);
    std::string anchor = it == TheoryHeadings().end() ? "" : "#" + Slug(it->second);
    return fmt::format("[qlc-theory.md section {}]({}{})", section, o_.theory_href, anchor);
  }
  std::string Num(std::optional<double> x) const {
    return x ? FormatNumber(*x, {.significant_digits = o_.significant_digits}) : "n/a";
  }
  // Integers (counts, bytes, seeds) exactly; other numbers rounded.
  std::string Num(const json& v) const {
    if (v.is_number_integer()) return v.dump();
    return Num(ReadNumber(v));
  }
  std::string Num(const json& obj, const char* key) const { return Num(Get(obj, key)); }
  std::string Complex(const json& v) const {
    auto z = ReadComplex(v);
    return z ? FormatComplex(*z, {.significant_digits = o_.significant_digits}) : "n/a";
  }
  std::string ComplexList(const json& arr) const {
    if (!arr.is_array() || arr.empty()) return "none";
    std::string s;
    for (const json& z : arr) s += (s.empty() ? "" : ", ") + Complex(z);
    return s;
  }
  static std::string YesNo(const json& b, const char* unknown = "not checked") {
    if (!b.is_boolean()) return unknown;
    return b.get<bool>() ? "**yes**" : "**no**";
  }
  // Text from the spec or a stage, made safe for a Markdown table cell.
  static std::string Text(const json& v) {
    std::string s = v.is_string() ? v.get<std::string>() : v.is_null() ? "" : v.dump();
    std::string out;
    for (char c : s) {
      switch (c) {
        case '|': out += "\\|"; break;
        case '<': out += "&lt;"; break;  // no HTML from a spec string; '>' alone is harmless
        case '\n': case '\r': out += ' '; break;
        default: out += c;
      }
    }
    return out;
  }
  static const json& Get(const json& obj, const char* key) {
    static const json null_value;
    if (!obj.is_object()) return null_value;
    auto it = obj.find(key);
    return it == obj.end() ? null_value : *it;
  }
  // A heading of a quantity in the input's (U) or the output's (Y) unit:
  // "max abs u (V)" when plant.units names the unit, the bare label
  // otherwise. UnitSuffix is the same unit after a value: " V" or "".
  std::string U(const std::string& label) const { return WithUnit(label, "input"); }
  std::string Y(const std::string& label) const { return WithUnit(label, "output"); }
  std::string WithUnit(const std::string& label, const char* which) const {
    const std::string unit = UnitSuffix(which);
    return unit.empty() ? label : label + " (" + unit.substr(1) + ")";
  }
  std::string UnitSuffix(const char* which) const {
    const json& unit = Get(Get(Get(r_, "plant"), "units"), which);
    return unit.is_string() ? " " + Text(unit) : "";
  }
  // The unit of a gain from one signal to the other after a value, " mm/V"
  // for P0 (output per input) and " V/mm" for C0, when both are named.
  std::string GainUnitSuffix(const char* to, const char* from) const {
    const std::string a = UnitSuffix(to), b = UnitSuffix(from);
    return a.empty() || b.empty() ? "" : " " + UnitQuotient(a.substr(1), b.substr(1));
  }
  // The plant's transfer function as prose: the coefficients of
  // plant.numerator and plant.denominator to 10 significant digits, which
  // keeps every coefficient as written and drops the rounding noise of a
  // computed one (0.8000000000000002 reads 0.8); JSON keeps them exact.
  // Text other than the plant's is shown as it is.
  std::string TfText(const json& tf) const {
    const json& p = Get(r_, "plant");
    const json &num = Get(p, "numerator"), &den = Get(p, "denominator");
    if (tf != Get(p, "transfer_function") || !num.is_array() || !den.is_array() || num.empty() || den.empty())
      return Text(tf);
    Eigen::VectorXd n(num.size()), d(den.size());
    for (std::size_t i = 0; i < num.size(); ++i) {
      const std::optional<double> c = ReadNumber(num[i]);
      if (!c) return Text(tf);
      n(static_cast<Eigen::Index>(i)) = *c;
    }
    for (std::size_t i = 0; i < den.size(); ++i) {
      const std::optional<double> c = ReadNumber(den[i]);
      if (!c) return Text(tf);
      d(static_cast<Eigen::Index>(i)) = *c;
    }
    lti::TransferFunction g;
    g.num = n;
    g.den = d;
    return Text(lti::ToString(g, 10));
  }
  void Heading(Sec s) { out_ << "\n## " << MarkdownSectionTitles()[s] << "\n\n"; }
  void NotApplicable(const std::string& why) { out_ << "Not applicable: " << why << ".\n"; }
  void Row(std::initializer_list<std::string> cells) {
    out_ << "|";
    for (const std::string& c : cells) out_ << " " << c << " |";
    out_ << "\n";
  }
  void Header(std::initializer_list<std::string> cells) {
    Row(cells);
    out_ << "|";
    for (std::size_t i = 0; i < cells.size(); ++i) out_ << " --- |";
    out_ << "\n";
  }
  // Every spec check of every run, named with its step.
  struct Check {
    std::string name;
    const json* check;
    json value;  // the run's figure of the check's metric
  };
  static std::vector<Check> Checks(const json& verification) {
    std::vector<Check> out;
    const json& runs = Get(verification, "runs");
    if (!runs.is_array()) return out;
    for (const json& r : runs) {
      const json& cs = Get(r, "checks");
      if (!cs.is_array()) continue;
      const std::string step = RunLabel(r);
      for (const json& c : cs) {
        const json& metric = Get(c, "metric");
        out.push_back({Text(metric) + step, &c, metric.is_string() ? Get(r, metric.get<std::string>().c_str()) : json()});
      }
    }
    const json& loads = Get(verification, "load_steps");
    if (!loads.is_array()) return out;
    for (const json& r : loads) {
      const json& cs = Get(r, "checks");
      if (!cs.is_array()) continue;
      const std::string load = " (d = " + Get(r, "size").dump() + " at level " + Get(r, "level").dump() + ")";
      for (const json& c : cs) {
        const json& metric = Get(c, "metric");
        out.push_back(
            {Text(metric) + load, &c, metric.is_string() ? Get(r, metric.get<std::string>().c_str()) : json()});
      }
    }
    return out;
  }
  // " (r0 = 2)" for a step from rest, " (-2 -> 2)" for the transition.
  static std::string RunLabel(const json& r) {
    if (Get(r, "kind") == "transition") return " (" + Get(r, "from").dump() + " -> " + Get(r, "to").dump() + ")";
    if (r.contains("from") && r["from"].is_number() && r["from"] != 0 && r.contains("step"))
      return " (r0 = " + r["step"].dump() + " from rest at " + r["from"].dump() + ")";
    return r.contains("step") ? " (r0 = " + r["step"].dump() + ")" : "";
  }
  // The quasilinear solution the design uses, or null.
  const json& SelectedSolution() const {
    static const json null_value;
    const json& q = Get(r_, "quasilinear");
    const json& sols = Get(q, "solutions");
    auto s = ReadNumber(q, "selected");
    if (!sols.is_array() || !s || *s < 0 || *s >= static_cast<double>(sols.size())) return null_value;
    return sols[static_cast<std::size_t>(*s)];
  }

  void Plot(const std::string& file) {
    const json& plots = Get(r_, "plots");
    if (!plots.is_array()) return;
    for (const json& p : plots) {
      if (Get(p, "file") == file)
        out_ << "\n![" << Text(Get(p, "caption")) << "](" << file << ")\n";
    }
  }

  // --- sections ------------------------------------------------------------
  void Title() {
    const json& name = Get(r_, "name");
    out_ << "# qlcc report" << (name.is_string() ? ": " + Text(name) : "") << "\n";
  }

  // The reason a design failed, before anything else.
  void Failure() {
    const json& v = Get(r_, "verdict");
    const json& failure = Get(v, "failure");
    if (failure.is_object()) {
      out_ << "\n> **Failed** (" << Text(Get(failure, "stage")) << "): " << Text(Get(failure, "message"));
      if (Get(failure, "hint").is_string()) out_ << "  \n> Hint: " << Text(Get(failure, "hint"));
      out_ << "\n";
      return;
    }
    if (Get(v, "exists") == false) {
      out_ << "\n> **No controller exists**: the largest step r0* = " << Num(At(r_, "/spec/reference/step_max"))
           << " exceeds hi P0 / (1 - e_ss*) = " << Num(At(r_, "/existence/largest_trackable_step/positive")) << " ("
           << Theory(3) << ").\n";
      return;
    }
    if (Get(v, "meets_specs") == false) {
      out_ << "\n> **qlcc found no design that meets every spec** (none is proven impossible); the closest, in "
              "simulation of the saturated loop:";
      std::string failed;
      for (const Check& c : Checks(Get(r_, "verification")))
        if (Get(*c.check, "met") == false)
          failed += fmt::format("{}{} = {} (required {})", failed.empty() ? " " : "; ", c.name, Num(c.value),
                                Num(*c.check, "limit"));
      const json& failures = At(r_, "/verification/failures");
      if (failed.empty() && failures.is_array())
        for (const json& f : failures) failed += (failed.empty() ? " " : "; ") + Text(f);
      out_ << (failed.empty() ? " see the comparison below" : failed) << ".";
      if (Get(v, "forced") == true) out_ << "  \n> C code was emitted anyway (forced); its header says so.";
      out_ << "\n";
    }
  }

  void Verdict() {
    Heading(kVerdict);
    const json& v = Get(r_, "verdict");
    Header({"question", "answer"});
    Row({"Can a controller exist? (" + Theory(3) + ")", YesNo(Get(v, "exists"))});
    Row({"Are the specs met by the simulated saturated loop?", YesNo(Get(v, "meets_specs"), "not verified")});
    std::string sat = YesNo(Get(v, "saturation_reached"), "not simulated");
    if (auto f = ReadNumber(At(r_, "/verification/saturated_fraction")); f && *f > 0)
      sat += fmt::format(" ({} % of the simulated samples)", FormatNumber(100.0 * *f, {.significant_digits = 3}));
    Row({"Is the actuator saturation reached?", sat});
    std::string emitted = YesNo(Get(v, "code_emitted"), "not generated");
    if (Get(v, "forced") == true) emitted += " (forced despite failed verification)";
    Row({"Was C code emitted?", emitted});
    Recovery();
  }

  // The local stability of a loop around a plant that is not asymptotically
  // stable: the saturated loop holds it only inside a bounded region.
  void Recovery() {
    const json& rc = At(r_, "/verification/recovery");
    if (!rc.is_object()) return;
    out_ << "\nThe plant is not asymptotically stable, so the saturated loop is only locally stable. It recovers "
            "(y back inside +-"
         << Num(rc, "band") << UnitSuffix("output") << " of the operating point within " << Num(rc, "run_s")
         << " s, simulated in the emitted arithmetic) from these upsets"
         << (UnitSuffix("input").empty() || UnitSuffix("output").empty()
                 ? " (pulse sizes in the plant input's units, deviations in the output's)"
                 : "")
         << ":\n\n";
    Header({"upset", "largest recovered", "smallest not recovered"});
    const json& pulses = Get(rc, "pulses");
    if (pulses.is_array())
      for (const json& p : pulses)
        Row({"load pulse at the plant input for " + Num(p, "duration_s") + " s",
             Num(p, "largest_recovered") + UnitSuffix("input"), Num(p, "smallest_failed") + UnitSuffix("input")});
    const json& dev = Get(rc, "initial_deviation");
    for (const char* side : {"positive", "negative"}) {
      const json& b = Get(dev, side);
      if (b.is_object())
        Row({std::string("initial deviation of y, ") + side, Num(b, "largest_recovered") + UnitSuffix("output"),
             Num(b, "smallest_failed") + UnitSuffix("output")});
    }
    if (dev.contains("not_measured"))
      out_ << "\nInitial deviation: not measured (" << Text(Get(dev, "not_measured")) << ").\n";
    const json& mc = At(r_, "/quasilinear/monte_carlo_note");
    if (mc.is_string()) out_ << "\nThe Monte Carlo of the random reference class: " << Text(mc) << ".\n";
  }

  void Spec() {
    Heading(kSpec);
    const json& spec = Get(r_, "spec");
    if (!spec.is_object()) return NotApplicable("the spec was not echoed");
    Header({"item", "value"});
    const json& plant = Get(spec, "plant");
    if (plant.is_object()) {
      std::string form = Text(Get(plant, "kind"));
      const json& tf = Get(plant, "transfer_function");
      Row({"plant", (form.empty() ? "" : form + ": ") + (tf.is_string() ? "`" + TfText(tf) + "`" : "")});
      const json& gain = Get(plant, "gain_range");
      if (gain.is_array() && gain.size() == 2)
        Row({"plant uncertainty",
             fmt::format("k G for k in [{}, {}] (plant.uncertainty.gain)", Num(gain[0]), Num(gain[1]))});
    }
    const json& sat = Get(spec, "saturation");
    const json& range = Get(spec, "actuator_range");
    if (range.is_object())
      Row({"actuator range (absolute)",
           fmt::format("[{}, {}]{}", Num(range, "min"), Num(range, "max"), UnitSuffix("input"))});
    if (sat.is_object())
      Row({"actuator saturation (deviation from u0)",
           fmt::format("[{}, {}]{}", Num(sat, "min"), Num(sat, "max"), UnitSuffix("input"))});
    const json& ref = Get(spec, "reference");
    if (ref.is_object()) {
      if (Get(ref, "kind") == "random") {
        Row({"reference", fmt::format("random: sigma_r = {}, mu_r = {}, Omega = {} rad/s", Num(ref, "sigma"),
                                      Num(ref, "mean"), Num(ref, "bandwidth"))});
      } else {
        std::string s = "step up to r0* = " + Num(ref, "step_max") + UnitSuffix("output");
        if (Get(ref, "step_min").is_number()) s += ", down to " + Num(ref, "step_min") + UnitSuffix("output");
        Row({"reference", s});
      }
    }
    const json& d = Get(spec, "disturbance");
    if (d.is_object())
      Row({"disturbance", fmt::format("sigma_d = {}, mu_d = {}, Omega_d = {} rad/s", Num(d, "sigma"),
                                      Num(d, "mean"), Num(d, "bandwidth"))});
    const json& loads = Get(spec, "load_steps");
    if (loads.is_array())
      for (const json& l : loads)
        Row({"load step at the plant input",
             "d = " + Num(l, "size") + UnitSuffix("input") +
                 (Get(l, "time_s").is_number() ? " at " + Num(l, "time_s") + " s" : std::string(" once settled"))});
    const json& specs = Get(spec, "specs");
    if (specs.is_object()) {
      if (specs.contains("overshoot_pct")) Row({"overshoot", "<= " + Num(specs, "overshoot_pct") + " %"});
      if (specs.contains("settling_time_s")) Row({"settling time (2 %)", "<= " + Num(specs, "settling_time_s") + " s"});
      if (specs.contains("rise_time_s")) Row({"rise time (10-90 %)", "<= " + Num(specs, "rise_time_s") + " s"});
      if (specs.contains("steady_state_error"))
        Row({"steady-state error (relative)", "<= " + Num(specs, "steady_state_error")});
      const json& ds = Get(specs, "disturbance");
      if (ds.is_object() && ds.contains("peak_deviation"))
        Row({"load step: peak deviation", "<= " + Num(ds, "peak_deviation") + UnitSuffix("output")});
      if (ds.is_object() && ds.contains("recovery_time_s"))
        Row({"load step: recovery time", "<= " + Num(ds, "recovery_time_s") + " s"});
    }
    const json& units = Get(Get(r_, "plant"), "units");
    if (Get(units, "input").is_string() || Get(units, "output").is_string())
      Row({"units (plant.units)",
           fmt::format("input u: {}, output y: {}, time: s",
                       Get(units, "input").is_string() ? Text(Get(units, "input")) : "not given",
                       Get(units, "output").is_string() ? Text(Get(units, "output")) : "not given")});
    const json& c = Get(spec, "controller");
    if (c.is_object()) {
      std::string s = Text(Get(c, "architecture"));
      if (Get(c, "intent").is_string()) s += ", intent " + Text(Get(c, "intent"));
      Row({"controller", s});
    }
    const json& impl = Get(spec, "implementation");
    if (impl.is_object())
      Row({"implementation",
           fmt::format("sample time {} s, {}{}", Num(impl, "sample_time_s"), Text(Get(impl, "numeric")),
                       Get(impl, "computation_delay") == 1
                           ? ", computation delay of one sample (the command acts from the next sample)"
                           : "")});
  }

  void Plant() {
    Heading(kPlant);
    const json& p = Get(r_, "plant");
    if (!p.is_object()) return NotApplicable("the plant was not lowered");
    if (Get(p, "transfer_function").is_string())
      out_ << "G_P(s) = `" << TfText(Get(p, "transfer_function")) << "`\n\n";
    Header({"item", "value"});
    Row({"poles", ComplexList(Get(p, "poles"))});
    Row({"zeros", ComplexList(Get(p, "zeros"))});
    Row({"DC gain P0 = G_P(0)", Num(p, "dc_gain") + GainUnitSuffix("output", "input")});
    const json& op = Get(p, "operating_point");
    if (op.is_object() && Text(Get(op, "source")).rfind("none", 0) != 0)
      Row({"operating point (absolute)",
           fmt::format("u0 = {}{}, y0 = {}{} ({}); absolute limits [{}, {}]{}; the design works "
                       "in deviations from it, the emitted C in absolute units",
                       Num(op, "u0"), UnitSuffix("input"), Num(op, "y0"), UnitSuffix("output"), Text(Get(op, "source")),
                       Num(op, "u_min"), Num(op, "u_max"), UnitSuffix("input"))});
    if (Get(p, "stable").is_boolean()) {
      // Poles on the imaginary axis make it marginally stable, as `qlcc
      // check` says; one in the right half plane or a repeated one on the
      // axis, unstable (lti/pole_stability.h, the same test).
      std::vector<std::complex<double>> poles;
      if (Get(p, "poles").is_array())
        for (const json& z : Get(p, "poles"))
          if (auto c = ReadComplex(z)) poles.push_back(*c);
      const lti::PoleStability stability = lti::ClassifyPoles(poles);
      const int right = stability.right_half_plane, axis = stability.on_axis;
      const bool repeated = stability.repeated_on_axis;
      std::string text = "stable";
      if (right > 0 || repeated)
        text = fmt::format("unstable ({} pole(s) with Re > 0{}{})", right,
                           axis > 0 ? fmt::format(", {} on the imaginary axis", axis) : "",
                           repeated ? ", repeated there" : "");
      else if (axis > 0)
        text = fmt::format("marginally stable ({} pole(s) on the imaginary axis)", axis);
      else if (Get(p, "stable") != true)
        text = "not asymptotically stable";
      Row({"open-loop stability", text});
    }
  }

  void Existence() {
    Heading(kExistence);
    const json& e = Get(r_, "existence");
    if (!e.is_object()) return NotApplicable("the reference is not a step");
    out_ << "Trackable domain (" << Theory(3) << "): steps whose steady-state actuator input stays inside the limits,\n\n"
         << "    (1/C0 + P0) lo < r0 < (1/C0 + P0) hi\n\n"
         << "Existence: a controller meeting r0 <= r0* and e_ss <= e_ss* exists iff\n\n"
         << "    r0* <= hi P0 / (1 - e_ss*)\n\n";
    const json& sat = At(r_, "/spec/saturation");
    const json& ref = At(r_, "/spec/reference");
    const json& largest = Get(e, "largest_trackable_step");
    Header({"quantity", "value"});
    Row({"P0 (plant DC gain)", Num(At(r_, "/plant/dc_gain")) + GainUnitSuffix("output", "input")});
    Row({"C0 (controller DC gain)", Num(e, "C0") + GainUnitSuffix("input", "output")});
    Row({U("limits [lo, hi]"), fmt::format("[{}, {}]", Num(sat, "min"), Num(sat, "max"))});
    const json& dom = Get(e, "trackable_domain");
    if (dom.is_object()) Row({Y("trackable domain"), fmt::format("({}, {})", Num(dom, "lo"), Num(dom, "hi"))});
    Row({Y("r0* (largest step)"), Num(ref, "step_max")});
    Row({Y("most negative step"), Num(ref, "step_min")});
    Row({"e_ss* (relative)", Num(e, "steady_state_error")});
    Row({Y("hi P0 / (1 - e_ss*)"), Num(largest, "positive")});
    Row({Y("lo P0 / (1 - e_ss*)"), Num(largest, "negative")});
    Row({"controller exists", YesNo(Get(e, "exists"))});
    if (Get(e, "reason").is_string()) out_ << "\n" << Text(Get(e, "reason")) << "\n";
  }

  void Adjoint() {
    Heading(kAdjoint);
    const json& a = Get(r_, "adjoint_bandwidth");
    if (!a.is_object()) return NotApplicable("no transient specs to translate into a random reference");
    out_ << "The step specs become a random reference of bandwidth Omega_a (" << Theory(4) << "):\n"
         << "F_d(s) = wn^2 / (s^2 + 2 zeta wn s + wn^2) meets the transient specs and, with sigma = zeta wn,\n"
         << "wd = wn sqrt(1 - zeta^2),\n\n"
         << "    Omega_a = sqrt(2) wn exp(-(sigma/wd) atan(wd/sigma))\n\n";
    Header({"quantity", "value"});
    Row({"zeta", Num(a, "zeta")});
    Row({"wn (rad/s)", Num(a, "wn")});
    Row({"Omega_a (rad/s)", Num(a, "omega_a")});
  }

  void Quasilinear() {
    Heading(kQuasilinear);
    const json& q = Get(r_, "quasilinear");
    if (!q.is_object()) return NotApplicable("the quasilinear analysis did not run");
    out_ << "Stochastic linearization of the saturation, v = N u + m (" << Theory(1) << "), and the gain equations\n"
         << "(" << Theory(2) << "):\n\n"
         << "    sigma_u(N) = sigma_r || F_Omega G_C / (1 + N G_C G_P) ||_2\n"
         << "    N = F_N(sigma_u, mu_u),  F_M(sigma_u, mu_u) = mu_r/P0 - mu_u/(C0 P0)\n\n"
         << "Every solution in N in (0, 1] is listed (several mean the loop can jump between them); the residual is\n"
         << "that of the gain equations at the solution.\n\n";
    const json& sols = Get(q, "solutions");
    if (!sols.is_array() || sols.empty()) {
      out_ << "No solution in (0, 1].\n";
    } else {
      std::size_t selected = 0;
      if (auto s = ReadNumber(q, "selected")) selected = static_cast<std::size_t>(*s);
      Header({"#", "N", U("mu_u"), U("sigma_u"), U("m"), "asymmetry A", Y("sigma_e"), "residual"});
      for (std::size_t i = 0; i < sols.size(); ++i) {
        const json& s = sols[i];
        Row({std::to_string(i + 1) + (i == selected && sols.size() > 1 ? " (used)" : ""), Num(s, "N"), Num(s, "mu_u"),
             Num(s, "sigma_u"), Num(s, "m"), Num(s, "asymmetry"), Num(s, "sigma_e"), Num(s, "residual")});
      }
    }
    if (q.contains("srs") || q.contains("truncation_indicator")) {
      out_ << "\nIndicators (" << Theory(5) << "): ";
      std::vector<std::string> parts;  // joined by "; ", so no dangling separator
      if (q.contains("srs")) parts.push_back("SRS = sigma_e / sigma_r = " + Num(q, "srs"));
      if (q.contains("truncation_indicator")) {
        auto i0 = ReadNumber(q, "truncation_indicator");
        const std::string level = FormatNumber(qlc::kTruncationLevel);
        parts.push_back("I0 = " + Num(i0) +
                        (i0 && *i0 < qlc::kTruncationLevel ? " (< " + level + ": small truncation)"
                                                           : " (>= " + level + ": truncation not small)"));
      }
      out_ << fmt::format("{}", fmt::join(parts, "; ")) << ".\n";
    }
    const json& mc = Get(q, "monte_carlo");
    if (mc.is_object()) {
      out_ << "\nMonte Carlo check of the prediction on the simulated saturated loop (" << Theory(9) << "): "
           << Num(mc, "samples") << " samples, seed " << Num(mc, "seed") << ".\n\n";
      Header({"statistic", "simulated", "95 % half-width"});
      for (const char* key : {"sigma_u", "mu_u", "sigma_e", "mu_e"}) {
        const json& est = Get(mc, key);
        if (est.is_object())
          Row({std::string(key).find("_u") != std::string::npos ? U(key) : Y(key), Num(est, "mean"),
               Num(est, "half_width_95")});
      }
      if (mc.contains("N_effective")) Row({"N (fraction of samples inside the limits)", Num(mc, "N_effective"), ""});
      if (mc.contains("saturated_fraction")) Row({"saturated fraction", Num(mc, "saturated_fraction"), ""});
    } else if (q.contains("monte_carlo_note")) {
      // The simulation did not finish (it diverged, or could not start): said
      // here, in the section the figures would have been in.
      out_ << "\nMonte Carlo check of the prediction on the simulated saturated loop (" << Theory(9)
           << "): " << Text(Get(q, "monte_carlo_note")) << ".\n";
    }
    Plot("u_histogram.svg");
  }

  void Locus() {
    Heading(kLocus);
    const json& rl = At(r_, "/quasilinear/root_locus");
    bool plots = false;
    for (const char* f : {"s_root_locus.svg", "tracking_error_locus.svg"})
      if (const json& p = Get(r_, "plots"); p.is_array())
        for (const json& x : p) plots = plots || Get(x, "file") == f;
    if (!rl.is_object() && !plots) return NotApplicable("the loop has no gain parameter K to sweep");
    out_ << "S-poles: roots of 1 + K_e G_C G_P = 0 with K_e = K N(K); the locus ends at the termination gain K_e*\n"
         << "(infinite: it reaches the zeros), and amplitude truncation sets in at K0 = min{K : I0(K) = "
         << FormatNumber(qlc::kTruncationLevel) << "} ("
         << Theory(5) << ").\n\n";
    if (rl.is_object()) {
      Header({"quantity", "value"});
      Row({"termination gain K_e*", Num(rl, "termination_gain")});
      Row({"termination points", ComplexList(Get(rl, "termination_points"))});
      Row({"truncation gain K0", Num(rl, "truncation_gain")});
      Row({"truncation points", ComplexList(Get(rl, "truncation_points"))});
      if (Get(rl, "truncation_note").is_string()) Row({"why no truncation point", Text(Get(rl, "truncation_note"))});
      const json& region = Get(rl, "admissible_region");
      if (region.is_object())
        Row({"admissible region of the S-poles", "Re s <= " + Num(region, "max_real_part") + ", damping >= " +
                                                     Num(region, "min_damping") + " (from the transient specs, " +
                                                     Theory(4) + ")"});
    }
    const json& in_region = Get(rl, "region_effective_gains");
    if (in_region.is_array() && Get(rl, "admissible_region").is_object()) {
      if (in_region.empty()) {
        out_ << "\nNo point of the S-locus has all its S-poles in the admissible region: up to the largest "
                "effective gain it reaches, K_e = "
             << Num(rl, "max_effective_gain")
             << ", some S-pole stays outside, so no K can meet the transient specs with this controller "
                "structure and these limits.\n";
      } else {
        std::string intervals;
        for (const json& iv : in_region)
          if (iv.is_array() && iv.size() == 2)
            intervals += (intervals.empty() ? "" : ", ") + std::string("[") + Num(iv[0]) + ", " + Num(iv[1]) + "]";
        out_ << "\nEvery S-pole lies in the admissible region for the effective gains K_e in " << intervals
             << " (of the S-locus up to K_e = " << Num(rl, "max_effective_gain") << ").\n";
      }
    }
    const json& te = Get(rl, "tracking_error_locus");
    if (te.is_object()) {
      out_ << "\nThe tracking-error locus mu_e(K) = mu_u(K) / (K C0) (" << Theory(5)
           << ") is drawn for the reference class with the largest step as its mean, mu_r = "
           << Num(te, "reference_mean") << ", sigma_r = " << Num(te, "reference_sigma")
           << " (the design's class is zero-mean, where mu_e = 0 for every K)";
      if (te.contains("permissible_error"))
        out_ << ", against the steady-state spec |mu_e| <= " << Num(te, "permissible_error");
      out_ << ".\n";
    } else if (Get(rl, "tracking_error_locus_note").is_string()) {
      out_ << "\nNo tracking-error locus: " << Text(Get(rl, "tracking_error_locus_note")) << ".\n";
    }
    Plot("s_root_locus.svg");
    Plot("tracking_error_locus.svg");
  }

  void Design() {
    Heading(kDesign);
    const json& d = Get(r_, "design");
    if (!d.is_object()) return NotApplicable("no design was made");
    std::string arch = Text(Get(d, "architecture"));
    int section = arch == "servo" ? 6 : arch == "adrc" ? 7 : 2;
    out_ << "Architecture **" << arch << "**";
    if (Get(d, "intent").is_string()) out_ << ", intent **" << Text(Get(d, "intent")) << "**";
    if (arch == "pid") {
      out_ << ": u = kp (b r - y) + integral + derivative, the integral xi+ = xi + (kp / ti) T (r - y) + (T / tt) "
              "(v - u) with back-calculation from the applied command v = sat(u), the derivative of -y through the "
              "filter Tf = td / n (backward difference); tuned on the simulated saturated sampled loop.";
    } else {
      out_ << " (" << Theory(section) << ").";
    }
    if (const json& used = SelectedSolution(); used.is_object()) out_ << " Quasilinear gain used: N = " << Num(used, "N") << ".";
    if (const json& ts = At(d, "/controller/sample_time"); !ts.is_null()) out_ << " Sample time " << Num(ts) << " s.";
    if (const json& c = At(d, "/search/limiting_constraint"); c.is_string() && !Text(c).empty())
      out_ << " The search stopped at: " << Text(c) << ".";
    out_ << "\n";
    const json& alternatives = Get(d, "alternatives");
    if (alternatives.is_array() && !alternatives.empty()) {
      out_ << "\nqlcc's other designs for the same spec (each verified in float64 as its own design):\n\n";
      Header({"architecture", "intent", "meets every spec", "settling time (s)", "peak limit use", "why not"});
      for (const json& a : alternatives)
        Row({Text(Get(a, "architecture")), Text(Get(a, "intent")), YesNo(Get(a, "meets_specs")),
             Num(a, "settling_time_s"), Num(a, "limit_usage"), Text(Get(a, "reason"))});
    }
    const json& gains = Get(d, "gains");
    if (gains.is_object() && !gains.empty()) {
      out_ << "\n";
      Header({"gain", "value"});
      for (const auto& [k, v] : gains.items()) Row({"`" + Text(k) + "`", Num(v)});
    }
    const json& poles = Get(d, "closed_loop_poles");
    if (poles.is_object()) {
      const json& cont = Get(poles, "continuous");
      const json& disc = Get(poles, "discrete");
      std::size_t n = std::max(cont.is_array() ? cont.size() : 0, disc.is_array() ? disc.size() : 0);
      if (n > 0) {
        out_ << "\nClosed-loop poles (quasilinear loop), each s beside the discrete pole nearest to exp(s T):\n\n";
        Header({"continuous s", "discrete z", "abs(z)"});
        const std::optional<double> T = ReadNumber(At(r_, "/spec/implementation"), "sample_time_s");
        // The pairs nearest of all first (|z - exp(s T)|), so that a pole
        // early in the list cannot take a later one's partner; without T, in
        // the lists' order.
        const std::size_t ns = cont.is_array() ? cont.size() : 0, nz = disc.is_array() ? disc.size() : 0;
        std::vector<std::optional<std::size_t>> partner(ns);
        std::vector<bool> used(nz, false);
        if (T) {
          std::vector<std::tuple<double, std::size_t, std::size_t>> pairs;
          for (std::size_t i = 0; i < ns; ++i)
            for (std::size_t j = 0; j < nz; ++j) {
              const std::optional<std::complex<double>> sp = ReadComplex(cont[i]), zp = ReadComplex(disc[j]);
              if (sp && zp) pairs.emplace_back(std::abs(*zp - std::exp(*sp * *T)), i, j);
            }
          std::sort(pairs.begin(), pairs.end());
          for (const auto& [distance, i, j] : pairs)
            if (!partner[i] && !used[j]) {
              partner[i] = j;
              used[j] = true;
            }
        } else {
          for (std::size_t i = 0; i < std::min(ns, nz); ++i) {
            partner[i] = i;
            used[i] = true;
          }
        }
        auto row = [&](const std::string& s, std::optional<std::size_t> j) {
          std::string z, mag;
          if (j) {
            z = Complex(disc[*j]);
            if (auto c = ReadComplex(disc[*j])) mag = Num(std::optional<double>(std::abs(*c)));
          }
          Row({s, z, mag});
        };
        for (std::size_t i = 0; i < ns; ++i) row(Complex(cont[i]), partner[i]);
        for (std::size_t j = 0; j < nz; ++j)
          if (!used[j]) row("", j);
      }
    }
    // The observer's poles, which the state feedback's list above leaves out
    // (servo) or holds among the loop's (ADRC).
    if (const json& servo = Get(d, "servo"); servo.is_object())
      out_ << "\nObserver poles (current form): placed at s = " << ComplexList(Get(servo, "observer_poles_s"))
           << "; achieved z = " << ComplexList(Get(servo, "achieved_observer_poles_z")) << ".\n";
    if (const json& adrc = Get(d, "adrc"); adrc.is_object() && Get(adrc, "achieved_observer_poles_z").is_array())
      out_ << "\nExtended state observer poles (current form), placed at exp(-wo T) with wo = "
           << Num(adrc, "observer_bandwidth_rad_s") << " rad/s: achieved z = "
           << ComplexList(Get(adrc, "achieved_observer_poles_z"))
           << " (a repeated root: each copy is determined only to about eps^(1/(n + 1))).\n";
    const json& m = At(r_, "/verification/sampled_loop");
    if (m.is_object()) {
      out_ << "\nStability margins of the loop at N = 1: gain " << Num(m, "gain_margin_db") << " dB, phase "
           << Num(m, "phase_margin_deg") << " deg";
      out_ << ".\n";
    }
  }

  void Predicted() {
    Heading(kPredicted);
    const json& v = Get(r_, "verification");
    if (!v.is_object()) return NotApplicable("the design was not verified");
    out_ << "Every figure below is from simulation of the saturated loop; relative difference = "
            "(simulated - predicted) / |predicted| (stochastic linearization is an approximation, "
         << Theory(9) << ").\n\n";
    // The step figures of the design's prediction against the simulated
    // saturated loop, then the used quasilinear solution against the Monte
    // Carlo estimate of the random reference class (qlc-theory.md section 9).
    bool comparison = false;
    auto compare = [&](const std::string& quantity, const char* source, std::optional<double> p,
                       std::optional<double> s) {
      if (!p || !s) return;
      if (!comparison) Header({"quantity", "source", "predicted", "simulated", "relative difference"});
      comparison = true;
      Row({quantity, source, Num(p), Num(s), FormatRelativeDifference(*p, *s)});
    };
    // The step runs against two predictions: the quasilinear loop (v = N u)
    // and the linear one (N = 1).
    const json& quasilinear = At(r_, "/design/predicted_quasilinear");
    const json& linear = At(r_, "/design/predicted");
    const std::string quasilinear_source = "step, quasilinear (N = " + Num(quasilinear, "N") + ")";
    for (const char* key :
         {"overshoot_pct", "settling_time_s", "rise_time_s", "steady_state_error", "max_abs_u", "saturated_fraction"}) {
      compare(key, quasilinear_source.c_str(), ReadNumber(quasilinear, key), ReadNumber(v, key));
      compare(key, "step, linear (N = 1)", ReadNumber(linear, key), ReadNumber(v, key));
    }
    const json& used = SelectedSolution();
    const json& mc = At(r_, "/quasilinear/monte_carlo");
    if (used.is_object() && mc.is_object()) {
      for (const char* key : {"sigma_u", "mu_u", "sigma_e", "mu_e"})
        compare(key, "random reference", ReadNumber(used, key), ReadNumber(Get(mc, key), "mean"));
      compare("N", "random reference", ReadNumber(used, "N"), ReadNumber(mc, "N_effective"));
    }
    if (comparison) out_ << "\n";
    if (quasilinear.is_object())
      out_ << "The quasilinear prediction is the verified loop with the saturation replaced by its equivalent gain "
              "v = N u (for the plant and for the controller's own input), N = "
           << Num(quasilinear, "N")
           << " of the design's quasilinear solution; the linear one is the same loop with N = 1; both over the "
              "declared steps from rest, while the simulated figures include the transition. N is the gain "
              "of a Gaussian command for the random reference class ("
           << Theory(4)
           << "), not of a step: a step's command is large at its start and small once the loop settles, so "
              "one constant gain cannot follow it. The quasilinear loop has the reduced gain N over the whole "
              "step, the saturated loop only while its command is beyond the limits; with N = 1 the two "
              "predictions coincide, and a step that saturates shows it in the simulation only. The "
              "differences above are that approximation.\n\n";
    Header({"figure", "simulated"});
    Row({"overshoot (%)", Num(v, "overshoot_pct")});
    Row({"settling time 2 % (s)", Num(v, "settling_time_s")});
    Row({"rise time 10-90 % (s)", Num(v, "rise_time_s")});
    Row({"steady-state error (relative)", Num(v, "steady_state_error")});
    Row({U("max abs u"), Num(v, "max_abs_u")});
    Row({"saturated fraction", Num(v, "saturated_fraction")});
    Row({"meets specs", YesNo(Get(v, "meets_specs"))});
    const std::vector<Check> checks = Checks(v);
    if (!checks.empty()) {
      out_ << "\n";
      Header({"spec", "required", "simulated", "met"});
      for (const Check& c : checks)
        Row({c.name, Num(*c.check, "limit"), Num(c.value), YesNo(Get(*c.check, "met"))});
    }
    const json& steps = Get(v, "runs");
    if (steps.is_array() && !steps.empty()) {
      out_ << "\nPer simulated run (the ladder of declared steps from rest, then the transition between the "
              "extremes: settled at the most negative step, then r steps to the largest; the transition is a "
              "larger step than any declared one, so its actuator may saturate, and its overshoot, settling, rise "
              "and error must still meet the specs). The hold is the second half of each run: a limit cycle "
              "there fails the run when y moves by more than a quarter of the steady-state error tolerance of "
              "the step, or u by more than 1 % of the actuator range:\n\n";
      Header({"run", "overshoot (%)", "settling (s)", "rise (s)", "e_ss", U("max abs u"), "saturated fraction",
              Y("hold: y p-p"), U("hold: u p-p"), "limit cycle", "met"});
      for (const json& s : steps) {
        const json& h = Get(s, "hold");
        const std::string cycle =
            Get(h, "limit_cycle") == true
                ? (Get(h, "period_s").is_number() ? "yes, period " + Num(h, "period_s") + " s" : std::string("yes"))
                : std::string("no");
        const bool from_level = Get(s, "kind") != "transition" && Get(s, "from").is_number() && Get(s, "from") != 0;
        Row({Get(s, "kind") == "transition" ? Num(s, "from") + " -> " + Num(s, "to")
             : from_level                   ? Num(s, "step") + " from rest at " + Num(s, "from")
                                            : Num(s, "step"),
             Num(s, "overshoot_pct"), Num(s, "settling_time_s"), Num(s, "rise_time_s"), Num(s, "steady_state_error"),
             Num(s, "max_abs_u"), Num(s, "saturated_fraction"), Num(h, "peak_to_peak_y"), Num(h, "peak_to_peak_u"),
             cycle, YesNo(Get(s, "meets_specs"))});
      }
    }
    const json& bumpless = Get(v, "bumpless_start");
    if (bumpless.is_object()) {
      if (bumpless.contains("not_run")) {
        out_ << "\nBumpless start: not run (" << Text(Get(bumpless, "not_run")) << ").\n";
      } else {
        out_ << "\nBumpless start: the plant at rest at y = " << Num(bumpless, "level")
             << ", the controller initialized there and r held: y moves by at most " << Num(bumpless, "peak_deviation")
             << " (the settling band allows " << Num(bumpless, "limit") << "); met: " << YesNo(Get(bumpless, "met"))
             << ".\n";
      }
    }
    ShippedArithmetic(v);
    NonlinearModel(v);
    Plot("step_response.svg");
    Plot("control_effort.svg");
  }

  // The load step runs of the verdict's verification.
  void Disturbance() {
    Heading(kDisturbance);
    const json& v = Get(r_, "verification");
    const json& loads = v.is_object() ? Get(v, "load_steps") : json();
    const json& random = v.is_object() ? Get(v, "disturbance") : json();
    if ((!loads.is_array() || loads.empty()) && !random.is_object())
      return NotApplicable(v.is_object() ? "the spec declares no load disturbance" : "the design was not verified");
    if (random.is_object())
      out_ << "The random load disturbance (sigma " << Num(random, "sigma") << ", mean " << Num(random, "mean")
           << ", bandwidth " << Num(random, "bandwidth") << " rad/s, seed " << Num(random, "seed")
           << "), one run of the verified loop at rest: y deviates by " << Num(random, "rms_deviation")
           << " rms and at most " << Num(random, "peak_deviation") << ", u reaches [" << Num(random, "min_u") << ", "
           << Num(random, "max_u") << "] with saturated fraction " << Num(random, "saturated_fraction")
           << ". This run shows its trajectory; its statistics at every level (and the bound of "
              "specs.disturbance.sigma_y, when given) are in the section Noise.\n\n";
    if (!loads.is_array() || loads.empty()) return;
    out_ << "Each load step d at the plant input, in the loop verified above, at rest and at the extreme levels "
            "of the reference: the loop holds the level (r steps there at t = 0), then d steps at the time shown "
            "and stays. The figures are timed from the load step and measured on the fine grid relative to the "
            "level: the peak deviation max |y - level|, and the recovery time, after which |y - level| stays "
            "within the band (the settling band of the reference's largest positive step). Effort is over the samples "
            "from the load step on.\n\n";
    Header({U("d"), Y("level"), "at (s)", Y("peak deviation"), "peak at (s)", "recovery (s)", Y("band"), U("max abs u"),
            "saturated fraction", "met"});
    for (const json& r : loads)
      Row({Num(r, "size"), Num(r, "level"), Num(r, "start_s"), Num(r, "peak_deviation"), Num(r, "peak_time_s"),
           Num(r, "recovery_time_s"), Num(r, "band"), Num(r, "max_abs_u"), Num(r, "saturated_fraction"),
           YesNo(Get(r, "meets_specs"))});
    const json& ds = At(r_, "/spec/specs/disturbance");
    if (ds.is_object())
      out_ << "\nRequired: peak deviation at most "
           << (ds.contains("peak_deviation") ? Num(ds, "peak_deviation") : std::string("(no bound)"))
           << ", recovery within "
           << (ds.contains("recovery_time_s") ? Num(ds, "recovery_time_s") + " s" : std::string("(no bound)"))
           << " (specs.disturbance).\n";
    else
      out_ << "\nNo bound on the response is given (specs.disturbance); the effort of each run is judged as a step "
              "run's.\n";
    Plot("load_step_response.svg");
    Plot("load_step_effort.svg");
  }

  // The random runs of the verdict's verification, beside the quasilinear
  // prediction of each.
  void Noise() {
    Heading(kNoise);
    const json& v = Get(r_, "verification");
    const json& ri = v.is_object() ? Get(v, "random_inputs") : json();
    if (!ri.is_object())
      return NotApplicable(v.is_object() ? "the spec declares no sensor noise and no random load"
                                         : "the design was not verified");
    const json& n = Get(ri, "noise");
    const json& d = Get(ri, "load");
    out_ << "The random inputs:";
    if (n.is_object())
      out_ << " sensor noise of sigma " << Num(n, "sigma") << UnitSuffix("output")
           << (Get(n, "bandwidth").is_number() ? ", bandwidth " + Num(n, "bandwidth") + " rad/s" : ", white samples")
           << " (seed " << Num(n, "seed") << ")" << (d.is_object() ? ";" : ".");
    if (d.is_object())
      out_ << " a random load at the plant input of sigma " << Num(d, "sigma") << UnitSuffix("input") << ", mean "
           << Num(d, "mean") << UnitSuffix("input") << ", bandwidth " << Num(d, "bandwidth") << " rad/s (seed "
           << Num(d, "seed") << ").";
    out_ << " One long run per level of the verified loop (r steps to the level, the loop settles for one run "
            "length, then the statistics of the samples), with both inputs on; the step and load step runs above "
            "are noise-free. Simulated sigma_u is std(u) of the unsaturated command, N the fraction of samples "
            "inside the limits, sigma_y the RMS of y - level; +- is the 95 % half-width from 20 batch means. "
            "Predicted: "
         << Text(Get(ri, "prediction_model")) << ", " << Theory(2) << " with every random input; linear: the same "
         << "loop with N = 1.\n\n";
    const json& runs = Get(v, "random_runs");
    const json& predicted = Get(ri, "predicted");
    Header({Y("level"), "N predicted", "N simulated", U("sigma_u predicted"), U("sigma_u simulated"),
            U("sigma_u linear"), Y("sigma_y predicted"), Y("sigma_y simulated"), U("mu_u simulated"), "met"});
    for (std::size_t i = 0; runs.is_array() && i < runs.size(); ++i) {
      const json& r = runs[i];
      const json& p = predicted.is_array() && i < predicted.size() ? Get(predicted[i], "principal") : json();
      const json& lin = predicted.is_array() && i < predicted.size() ? Get(predicted[i], "linear") : json();
      auto estimate = [&](const char* key) {
        const json& e = Get(r, key);
        return Num(e, "value") + " +- " + Num(e, "half_width_95");
      };
      auto pred = [&](const json& o, const char* key) { return o.is_object() ? Num(o, key) : std::string("n/a"); };
      Row({Num(r, "level"), pred(p, "N"), Num(r, "N"), pred(p, "sigma_u"), estimate("sigma_u"), pred(lin, "sigma_u"),
           pred(p, "sigma_y"), estimate("sigma_y"), estimate("mu_u"), YesNo(Get(r, "meets_specs"))});
    }
    const json& limit_u = At(r_, "/spec/specs/noise/sigma_u_limit");
    const json& limit_y = At(r_, "/spec/specs/disturbance/sigma_y");
    if (limit_u.is_number() || limit_y.is_number()) {
      out_ << "\nRequired at every level:";
      if (limit_u.is_number()) out_ << " sigma_u at most " << Num(limit_u) << " (specs.noise)";
      if (limit_u.is_number() && limit_y.is_number()) out_ << ",";
      if (limit_y.is_number()) out_ << " sigma_y at most " << Num(limit_y) << " (specs.disturbance.sigma_y)";
      out_ << ".\n";
    } else {
      out_ << "\nNo spec bounds sigma_u or sigma_y (specs.noise, specs.disturbance.sigma_y): the runs are "
              "reported and do not enter the verdict.\n";
    }
    Plot("random_u_histogram.svg");
  }

  // plant.uncertainty: the verification on every plant of the gain range.
  void Robustness() {
    Heading(kRobustness);
    if (At(r_, "/verification/sampled_loop").is_object()) {
      StabilityMargins();
      out_ << "\n### Over the plant's uncertainty\n\n";
    }
    UncertaintySet();
  }

  // The margins of the sampled linear loop, every crossover, the plots.
  void StabilityMargins() {
    const json& m = At(r_, "/verification/sampled_loop");
    // A frequency that is not there (no such crossover) shows as "-".
    auto at = [this](const json& j, const char* key) {
      const std::optional<double> w = ReadNumber(j, key);
      return w && std::isfinite(*w) ? Num(w) : std::string("-");
    };
    out_ << "### Stability margins\n\n"
            "Of the sampled linear loop (the plant's linear model sampled by zero-order hold, the design's "
            "controller, no saturation: N = 1), broken at the plant input: L = -K P, the closed loop 1 + L = 0, "
            "S = 1 / (1 + L), T = L / (1 + L). Frequencies up to the Nyquist frequency "
         << Num(m, "nyquist_rad_s")
         << " rad/s. The delay margin treats a delay as the phase lag of e^(-j w tau) on L; it is exact for "
            "whole samples of delay. The disk margin alpha is the balanced one: it guarantees the gain changes "
            "alone within its range, or the phase changes alone up to its angle, and combined changes only "
            "inside the disk |2 (f - 1) / (f + 1)| < alpha of the complex factor f on the loop.\n\n";
    if (Get(m, "stable") != true) {
      out_ << "**The closed loop is unstable** (max abs(pole) = " << Num(m, "max_pole_modulus")
           << "): the figures below are of an unstable loop and guarantee nothing.\n\n";
    }
    Header({"margin", "value", "at w (rad/s)", "meaning"});
    Row({"gain, upper", Num(m, "gain_margin_db") + " dB", at(m, "phase_crossover_rad_s"),
         "loop gain increase that destabilizes (inf: none)"});
    Row({"gain, lower", Num(m, "lower_gain_margin_db") + " dB", at(m, "lower_phase_crossover_rad_s"),
         "loop gain decrease that destabilizes (-inf: none)"});
    Row({"phase", Num(m, "phase_margin_deg") + " deg", at(m, "gain_crossover_rad_s"),
         "least over the gain crossovers"});
    const json& gc = Get(m, "gain_crossovers");
    const json& pc = Get(m, "phase_crossovers");
    std::string delay_at = "-";  // the crossover whose delay margin is the loop's
    const std::optional<double> delay = ReadNumber(m, "delay_margin_s");
    if (gc.is_array() && delay && std::isfinite(*delay))
      for (const json& c : gc)
        if (ReadNumber(c, "delay_margin_s") == delay) delay_at = at(c, "w_rad_s");
    Row({"delay", Num(m, "delay_margin_s") + " s (" + Num(m, "delay_margin_samples") + " samples)", delay_at,
         "added delay that destabilizes"});
    Row({"modulus", Num(m, "modulus_margin"), at(m, "modulus_margin_rad_s"), "min abs(1 + L) = 1 / max abs(S)"});
    const json& disk = Get(m, "disk_margin");
    if (disk.is_object() && Get(m, "stable") == true)
      Row({"disk", "alpha = " + Num(disk, "alpha"), at(disk, "w_rad_s"),
           "gain alone from " + Num(disk, "gain_margin_lower_db") + " to " + Num(disk, "gain_margin_upper_db") +
               " dB, or phase alone +-" + Num(disk, "phase_margin_deg") + " deg"});
    if (gc.is_array() && !gc.empty()) {
      out_ << "\nGain crossovers (abs(L) = 1):";
      for (const json& c : gc)
        out_ << " " << Num(c, "w_rad_s") << " rad/s (phase margin " << Num(c, "phase_margin_deg")
             << " deg, delay margin " << Num(c, "delay_margin_s") << " s);";
      out_ << "\n";
    }
    if (pc.is_array() && !pc.empty()) {
      out_ << "\nPhase crossovers (L real negative):";
      for (const json& c : pc) out_ << " " << Num(c, "w_rad_s") << " rad/s (" << Num(c, "gain_margin_db") << " dB);";
      out_ << "\n";
    }
    Plot("loop_bode_magnitude.svg");
    Plot("loop_bode_phase.svg");
    Plot("nyquist.svg");
  }

  // The runs over plant.uncertainty: the gain range or the operating range.
  void UncertaintySet() {
    const json& range = At(r_, "/verification/operating_range");
    if (range.is_object()) return OperatingRange(range);
    const json& u = At(r_, "/verification/uncertain_plants");
    if (!u.is_object()) {
      if (At(r_, "/spec/plant/operating_range").is_object())
        return NotApplicable("the design was not verified over plant.uncertainty.operating_point");
      if (At(r_, "/spec/plant/gain_range").is_array())
        return NotApplicable(
            "the other plants of plant.uncertainty were not verified: the design missed the specs "
            "on the nominal plant, or was not verified");
      return NotApplicable(Get(r_, "verification").is_object() ? "the spec declares no plant.uncertainty"
                                                               : "the design was not verified");
    }
    out_ << "The runs of the verification on the plant k G for every k below (in the emitted arithmetic: the "
            "step ladder, the transition, the bumpless start and the load steps; in the float64 design loop: the "
            "steps and the load steps): the corners of plant.uncertainty.gain and seeded samples inside it (seed "
         << Num(u, "gain_samples_seed") << "), in " << Text(Get(u, "loop"))
         << ". The design is accepted only when every row meets every spec. The tightest check is the one closest "
            "to its limit (value / limit).\n\n";
    Header({"k", "plant", "overshoot (%)", "settling (s)", "rise (s)", "e_ss", "limit usage", Y("load peak"),
            "load recovery (s)", "tightest check", "met"});
    for (const json& p : Get(u, "plants")) {
      const json& t = Get(p, "tightest_check");
      Row({Num(p, "gain"), Text(Get(p, "kind")), Num(p, "overshoot_pct"), Num(p, "settling_time_s"),
           Num(p, "rise_time_s"), Num(p, "steady_state_error"), Num(p, "limit_usage"),
           p.contains("load_peak_deviation") ? Num(p, "load_peak_deviation") : std::string("-"),
           p.contains("load_recovery_time_s") ? Num(p, "load_recovery_time_s") : std::string("-"),
           t.is_object() ? Text(Get(t, "metric")) + " at " + Num(t, "ratio") : std::string("-"),
           YesNo(Get(p, "meets_specs"))});
    }
    const json& w = Get(u, "worst_plant");
    const json& wt = Get(w, "tightest_check");
    out_ << "\nWorst plant: k = " << Num(w, "gain") << " (" << Text(Get(w, "kind")) << ")";
    if (wt.is_object())
      out_ << ", where " << Text(Get(wt, "metric")) << " reaches " << Num(wt, "ratio") << " of its limit";
    out_ << ".\n";
  }

  // plant.uncertainty.operating_point: the step runs from rest at every
  // point of the range, on the plant's equations.
  void OperatingRange(const json& range) {
    out_ << "The loop verified above, on the plant's equations, from rest at every point below of "
            "plant.uncertainty.operating_point: its corners and seeded samples inside (seed "
         << Num(range, "samples_seed") << "). At each point the equations are solved for the equilibrium ("
         << Text(Get(range, "name"))
         << " moved, the rest as the spec gives it), the plant starts at rest there (held by an input inside the "
            "limits), the controller is started by its init at the measured output as the firmware starts it, and r "
            "steps by the reference's extreme steps; each run is judged as a step from rest (the runs "
            "table above lists them as \"from rest at\" the level). The design is accepted only when every row "
            "meets every spec.\n\n";
    Header({Text(Get(range, "name")), "point", UnitSuffix("output").empty() ? "level (y)" : Y("level y"),
            U("rest input"), "overshoot (%)", "settling (s)", "rise (s)", "limit usage", "tightest check", "met"});
    for (const json& p : Get(range, "points")) {
      const json& t = Get(p, "tightest_check");
      Row({Num(p, "value"), Text(Get(p, "kind")), Num(p, "level"), Num(p, "rest_input"), Num(p, "overshoot_pct"),
           Num(p, "settling_time_s"), Num(p, "rise_time_s"), Num(p, "limit_usage"),
           t.is_object() ? Text(Get(t, "metric")) + " at " + Num(t, "ratio") : std::string("-"),
           YesNo(Get(p, "meets_specs"))});
    }
    const json& w = Get(range, "worst_point");
    const json& wt = Get(w, "tightest_check");
    out_ << "\nWorst point: " << Text(Get(range, "name")) << " = " << Num(w, "value");
    if (wt.is_object())
      out_ << ", where " << Text(Get(wt, "metric")) << " reaches " << Num(wt, "ratio") << " of its limit";
    out_ << ".\n";
  }

  // Which arithmetic the runs above are in, and the float64 loops beside.
  void ShippedArithmetic(const json& v) {
    if (Get(v, "shipped") != true) {
      out_ << "\nThese runs are of the float64 design loop: the emitted arithmetic was not simulated (see the "
              "failure above).\n";
      return;
    }
    out_ << "\nThe runs above are of the loop the emitted C runs: its controller in " << Text(Get(v, "arithmetic"))
         << " (the bit-exact model of the C";
    if (Get(v, "arithmetic") != "float64") out_ << ", command resolution " << Num(v, "command_resolution");
    out_ << "), in closed loop with the plant.";
    const json& ref = Get(v, "float64_reference");
    if (ref.is_object()) {
      out_ << " The same runs with the float64 update, for reference:\n\n";
      Header({"figure", "float64 update", Text(Get(v, "arithmetic")) + " (shipped)"});
      for (const char* key :
           {"overshoot_pct", "settling_time_s", "rise_time_s", "steady_state_error", "max_abs_u", "saturated_fraction"})
        Row({key, Num(ref, key), Num(v, key)});
      Row({"meets specs", YesNo(Get(ref, "meets_specs")), YesNo(Get(v, "shipped_meets_specs"))});
    } else {
      out_ << "\n";
    }
  }

  // When the plant was given as equations, the runs above are on the
  // nonlinear model; the linearized model's figures stand beside them, and the
  // largest steps of each sign that still meet the specs follow.
  void NonlinearModel(const json& v) {
    const json& nl = Get(v, "nonlinear");
    if (Get(v, "plant_model") != "nonlinear" || !nl.is_object()) return;
    const json& lin = Get(v, "design_loop");
    out_ << "\n### On the nonlinear model\n\n"
            "The figures above are simulated on the nonlinear equations of the plant (adaptive "
            "Runge-Kutta, the sampled controller and the saturation as in the C); the float64 design loop on "
            "the linearized model, at the extreme steps, stands beside them.\n\n";
    Header({"figure", "linearized model", "nonlinear model"});
    for (const char* key : {"overshoot_pct", "settling_time_s", "rise_time_s", "steady_state_error",
                            "max_abs_u", "saturated_fraction"})
      Row({key, Num(lin, key), Num(v, key)});
    Row({"meets specs", YesNo(Get(lin, "meets_specs")), YesNo(Get(v, "meets_specs"))});
    const json& steps = Get(nl, "largest_passing_steps");
    if (steps.is_object()) {
      out_ << "\nLargest steps for which the nonlinear loop still meets every spec (bisection):\n\n";
      Header({"direction", "largest passing", "smallest failing"});
      for (const char* side : {"positive", "negative"}) {
        const json& s = Get(steps, side);
        if (s.is_object()) Row({side, Num(s, "largest_passing"), Num(s, "smallest_failing")});
      }
    }
  }

  void Baselines() {
    Heading(kBaselines);
    const json& b = Get(r_, "baselines");
    if (!b.is_array() || b.empty()) return NotApplicable("no baseline design was simulated");
    out_ << "Each design simulated on the same saturated loop.\n\n";
    Header({"design", "overshoot (%)", "settling (s)", "rise (s)", "e_ss", U("max abs u"), "saturated fraction",
            "meets specs", "note"});
    const json& v = Get(r_, "verification");
    if (v.is_object())
      Row({"**qlcc design**", Num(v, "overshoot_pct"), Num(v, "settling_time_s"), Num(v, "rise_time_s"),
           Num(v, "steady_state_error"), Num(v, "max_abs_u"), Num(v, "saturated_fraction"),
           YesNo(Get(v, "meets_specs")), ""});
    for (const json& row : b)
      Row({Text(Get(row, "name")), Num(row, "overshoot_pct"), Num(row, "settling_time_s"), Num(row, "rise_time_s"),
           Num(row, "steady_state_error"), Num(row, "max_abs_u"), Num(row, "saturated_fraction"),
           YesNo(Get(row, "meets_specs")), Text(Get(row, "note"))});
    Comparison();
  }

  // The same controllers in one run under the step and the random load.
  void Comparison() {
    const json& c = Get(r_, "comparison");
    if (!c.is_object()) return;
    const json& s = Get(c, "scenario");
    const json& load = Get(s, "random_load");
    out_ << "\n### The step and the random load together\n\n"
         << "Every controller above in one run: r steps by " << Num(s, "step")
         << " at t = 0 while the random load (sigma " << Num(load, "sigma") << ", mean " << Num(load, "mean")
         << ", bandwidth " << Num(load, "bandwidth") << " rad/s, seed " << Num(s, "load_seed") << ")";
    const json& noise = Get(s, "noise");
    if (noise.is_object())
      out_ << " and the sensor noise (sigma " << Num(noise, "sigma") << ", seed " << Num(noise, "seed") << ")";
    out_ << " act from t = 0, for " << Num(s, "duration_s")
         << " s; the same realization for every row, each controller's float64 update on the saturated sampled "
            "loop. Overshoot and rise time (10-90 %) are of y as a step response over the first half (the "
            "positive step only, the load included, so they differ from the table above); no settling time, "
            "since under the random load y leaves any fixed band now and then; max abs u and the saturated fraction "
            "over the "
            "run; the rms of y - r and sigma_u from "
         << Num(s, "window_start_s") << " s on.\n\n";
    Header({"design", "overshoot (%)", "rise (s)", U("max abs u"), "saturated fraction", Y("rms of y - r"),
            U("sigma_u"), "note"});
    for (const json& row : Get(c, "rows"))
      Row({Text(Get(row, "name")), Num(row, "overshoot_pct"), Num(row, "rise_time_s"), Num(row, "max_abs_u"),
           Num(row, "saturated_fraction"), Num(row, "deviation_rms"), Num(row, "sigma_u"), Text(Get(row, "note"))});
    Plot("comparison_response.svg");
    Plot("comparison_effort.svg");
  }

  // report.json's conventions: what each figure means.
  void Conventions() {
    Heading(kConventions);
    const json& c = Get(r_, "conventions");
    if (!c.is_object()) return NotApplicable("the report has no conventions block");
    out_ << "What the figures of the verification's runs, its load step and random runs and the comparison rows "
            "mean (report.json `conventions`; y0 the output at rest, T the sample time):\n\n";
    Header({"figure", "definition"});
    for (const auto& [key, text] : Get(c, "metrics").items()) Row({"`" + Text(key) + "`", Text(text)});
    for (const auto& [key, label] :
         {std::pair{"run_lengths", "Run lengths"}, std::pair{"worst_figures", "Worst figures"},
          std::pair{"margins", "Margins"}, std::pair{"predictions", "Predictions"},
          std::pair{"closed_loop_poles", "Closed-loop poles"}})
      if (Get(c, key).is_string()) out_ << "\n" << label << ": " << Text(Get(c, key)) << ".\n";
    if (const json& fields = Get(c, "fields"); fields.is_object())
      out_ << "\nEvery other number of report.json is defined in `conventions.fields`, by the pattern of its JSON "
              "pointer ("
           << fields.size() << " definitions for this report; `conventions.lookup` says how a pointer finds its "
           << "entry).\n";
  }

  void Code() {
    Heading(kCode);
    const json& c = Get(r_, "codegen");
    if (!c.is_object()) return NotApplicable("no C code was generated");
    if (Get(c, "forced") == true)
      out_ << "**Forced**: this code implements a design that fails verification; its header says so.\n\n";
    Header({"item", "value"});
    Row({"numeric type", "`" + Text(Get(c, "numeric")) + "`"});
    Row({"controller state (bytes)", Num(c, "state_bytes")});
    if (const json& b = Get(c, "step_cost"); b.is_object()) {
      Row({"multiply-accumulates per step (M)", Num(b, "macs")});
      Row({"rows stored per step (R: u and the states)", Num(b, "stored_rows")});
      // The bound of compiler/codegen/step_cost.h; make bench measures against it.
      Row({"instruction bound per step",
           fmt::format("m (w M + s R + F) = {} ({} x {} + {} x {} + {}) = {}; w, s, F: instructions of one "
                       "multiply-accumulate, of one row's store, fixed overhead ({}, layout {}), m the margin for "
                       "the compiler; the callgrind count is measured by `make bench` "
                       "(`bench/step_instructions.sh`)",
                       Num(b, "margin"), Num(b, "instructions_per_mac"), Num(b, "macs"), Num(b, "instructions_per_row"),
                       Num(b, "stored_rows"), Num(b, "fixed_overhead"), Num(b, "instruction_bound"),
                       Text(Get(c, "numeric")), Text(Get(c, "layout")))});
      if (const json& t = Get(b, "cortex_m4"); t.is_object()) {
        Row({"Cortex-M4 instruction bound per step",
             fmt::format("{} ({} x {} + {} x {} + {}) = {}; counted under QEMU by `make bench` "
                         "(`bench/cortex_m4_step_instructions.sh`)",
                         Num(t, "margin"), Num(t, "instructions_per_mac"), Num(b, "macs"),
                         Num(t, "instructions_per_row"), Num(b, "stored_rows"), Num(t, "fixed_overhead"),
                         Num(t, "instruction_bound"))});
      }
    }
    if (const json& t = Get(c, "target_size"); t.is_object()) {
      const std::string target = Text(Get(t, "target"));
      if (Get(t, "measured") == true) {
        std::string flags;
        for (const json& f : Get(t, "flags")) flags += (flags.empty() ? "" : " ") + Text(f);
        Row({target + " `.text` / `.data` / `.bss` (bytes)",
             fmt::format("{} / {} / {}", Num(t, "text_bytes"), Num(t, "data_bytes"), Num(t, "bss_bytes"))});
        Row({target + " compiler", fmt::format("{}, `{}`, sizes by `arm-none-eabi-size` (`.text` includes "
                                                 "the `static const` tables)",
                                                 Text(Get(t, "compiler")), flags)});
      } else {
        Row({target + " `.text` / `.data` / `.bss`", Text(Get(t, "reason"))});
      }
    }
    const json& files = Get(c, "files");
    if (files.is_array() && !files.empty()) {
      out_ << "\n";
      Header({"file", "bytes"});
      for (const json& f : files) {
        if (f.is_string())
          Row({"`" + Text(f) + "`", ""});
        else
          Row({"`" + Text(Get(f, "name")) + "`", Num(f, "bytes")});
      }
    }
    // Each fixed-point signal's format beside the bound it was derived from
    // (raw = round(a 2^f), the largest f with headroom * bound * 2^f inside
    // the word; codegen/fixed_point_format.h), in the order of their names.
    std::map<std::string, const json*> signals;
    const json& fx = Get(c, "fixed_point");
    for (const char* list : {"signals", "states"}) {
      const json& items = Get(fx, list);
      if (!items.is_array()) continue;
      for (const json& item : items)
        if (Get(item, "name").is_string()) signals[Get(item, "name").get<std::string>()] = &item;
    }
    if (!signals.empty()) {
      out_ << "\n";
      Header({"quantity", "Q format", "bound", "headroom", "where the bound comes from"});
      for (const auto& [name, item] : signals)
        Row({"`" + Text(name) + "`", Text(Get(*item, "q_format")), Num(*item, "bound"), Num(*item, "headroom"),
             Text(Get(*item, "bound_source"))});
    }
    const json& raw = Get(fx, "offsets_raw");
    if (raw.is_object() && (Get(raw, "r0") != 0 || Get(raw, "y0") != 0 || Get(raw, "u0") != 0))
      out_ << "\nThe operating point in these formats (the C subtracts r0 and y0 from its raw r and y, and adds "
              "u0 to its command): r0 = "
           << Get(raw, "r0").dump() << ", y0 = " << Get(raw, "y0").dump() << ", u0 = " << Get(raw, "u0").dump()
           << ".\n";
    // Each row's accumulator and the bound of its error before the store
    // (FixedRow::ErrorBound): what the aligned q31 coefficients cost.
    const json& rows = Get(fx, "rows");
    if (rows.is_array() && !rows.empty()) {
      out_ << "\nThe rows of the step ("
           << (Get(fx, "products") == "aligned"
                   ? "aligned coefficients: each product lands in the row's accumulator format, one rounding at "
                     "the store"
                   : "each product shifted with rounding into the row's accumulator")
           << "). The bound is on the accumulator's difference from the exact sum of the real coefficients "
              "(the dropped ones included) times the operands, over every operand value, before the store's "
              "rounding (half a step of the output format) and saturation:\n\n";
      Header({"row", "terms", "dropped", "accumulator fraction bits", "output fraction bits", "error bound",
              "in steps of the output format"});
      for (const json& row : rows)
        Row({Text(Get(row, "row")), Num(row, "terms"), Num(row, "dropped"), Num(row, "acc_frac_bits"),
             Num(row, "out_frac_bits"), Num(row, "error_bound"), Num(row, "error_bound_output_steps")});
    }
  }

  const json& r_;
  const MarkdownOptions& o_;
  std::ostringstream out_;
};

}  // namespace

const std::vector<std::string>& MarkdownSectionTitles() {
  static const std::vector<std::string> titles = {"Verdict",
                                                  "Spec",
                                                  "Plant",
                                                  "Trackable domain and existence",
                                                  "Adjoint bandwidth",
                                                  "Quasilinear solutions",
                                                  "S-root locus and truncation",
                                                  "Design",
                                                  "Predicted against simulated",
                                                  "Disturbance rejection",
                                                  "Noise",
                                                  "Robustness",
                                                  "Baseline designs",
                                                  "Code",
                                                  "Conventions"};
  return titles;
}

std::string RenderMarkdownReport(const json& report, const MarkdownOptions& options) {
  return Writer(report, options).Render();
}

}  // namespace qlcc::report
