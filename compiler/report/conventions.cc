#include "compiler/report/conventions.h"

#include <algorithm>
#include <array>
#include <string_view>

#include "compiler/report/field_definitions.h"

namespace qlcc::report {
namespace {

using nlohmann::json;

// Where the verification's set of runs recurs with the same structure: the
// design-arithmetic loop, the float64 reference and the nonlinear model's
// extreme steps.
constexpr std::array<std::string_view, 3> kRunSets = {"/verification/design_loop", "/verification/float64_reference",
                                                      "/verification/nonlinear/float64_extreme_steps"};

// The objects whose figures `metrics` defines by key.
constexpr std::array<std::string_view, 8> kMetricsScope = {
    "/verification",      "/verification/runs/*", "/verification/load_steps/*", "/verification/random_runs/*",
    "/comparison/rows/*", "/baselines/*",         "/design/predicted",          "/design/predicted_quasilinear"};

// The last tokens the lookup drops to reach a container's entry: an array
// element, a part of a complex number or of a statistic.
constexpr std::array<std::string_view, 6> kContainerTokens = {"*", "re", "im", "value", "half_width_95", "mean"};

bool DefinedByContainer(const std::string& token) {
  return std::find(kContainerTokens.begin(), kContainerTokens.end(), token) != kContainerTokens.end();
}

std::string Pointer(const std::vector<std::string>& path, size_t length) {
  std::string out;
  for (size_t i = 0; i < length; ++i) {
    out += '/';
    for (char c : path[i]) {
      if (c == '~')
        out += "~0";
      else if (c == '/')
        out += "~1";
      else
        out += c;
    }
  }
  return out;
}

// `path` with a run set's prefix read as /verification.
std::vector<std::string> InVerification(const std::vector<std::string>& path) {
  const std::string whole = Pointer(path, path.size()) + "/";
  for (std::string_view set : kRunSets) {
    if (whole.starts_with(std::string(set) + "/")) {
      const size_t depth = static_cast<size_t>(std::count(set.begin(), set.end(), '/'));
      std::vector<std::string> out = {"verification"};
      out.insert(out.end(), path.begin() + static_cast<std::ptrdiff_t>(depth), path.end());
      return out;
    }
  }
  return path;
}

bool IsNumber(const json& v) { return v.is_number() || (v.is_string() && (v == "inf" || v == "-inf" || v == "nan")); }

void VisitNumbers(const json& v, std::vector<std::string>& path,
                  const std::function<void(const std::vector<std::string>&)>& visit) {
  if (IsNumber(v)) {
    visit(path);
  } else if (v.is_array()) {
    path.push_back("*");
    for (const json& e : v) VisitNumbers(e, path, visit);
    path.pop_back();
  } else if (v.is_object()) {
    for (const auto& [key, e] : v.items()) {
      if (path.empty() && (key == "spec" || key == "conventions")) continue;
      path.push_back(key);
      VisitNumbers(e, path, visit);
      path.pop_back();
    }
  }
}

}  // namespace

void ForEachNumber(const json& report, const std::function<void(const std::vector<std::string>&)>& visit) {
  std::vector<std::string> path;
  VisitNumbers(report, path, visit);
}

std::string DefinitionOf(const json& conventions, const std::vector<std::string>& path) {
  // A block without one of its parts defines nothing by that part.
  static const json kNone = json::object();
  auto part = [&](const char* key) -> const json& {
    if (!conventions.is_object()) return kNone;
    const auto it = conventions.find(key);
    return it == conventions.end() ? kNone : *it;
  };
  const json& fields = part("fields");
  const json& metrics = part("metrics");
  const json& scope = part("metrics_scope");
  const std::vector<std::string> p = InVerification(path);
  for (size_t n = p.size(); n > 0; --n) {
    const std::string exact = Pointer(p, n);
    if (fields.contains(exact)) return "fields" + exact;
    // The last token may match a pattern's "*" (a map's key: design.gains).
    const std::string any_key = Pointer(p, n - 1) + "/*";
    if (fields.contains(any_key)) return "fields" + any_key;
    const std::string parent = Pointer(p, n - 1);
    if (metrics.contains(p[n - 1]) && std::find(scope.begin(), scope.end(), parent) != scope.end())
      return "metrics/" + p[n - 1];
    if (!DefinedByContainer(p[n - 1])) break;
  }
  return "";
}

json ConventionsJson(const json& report) {
  json block = ConventionsJson();
  json used = json::object();
  ForEachNumber(report, [&](const std::vector<std::string>& path) {
    const std::string entry = DefinitionOf(block, path);
    if (entry.starts_with("fields/")) {
      const std::string pattern = entry.substr(std::string_view("fields").size());
      used[pattern] = block["fields"][pattern];
    }
  });
  block["fields"] = std::move(used);
  return block;
}

json ConventionsJson() {
  const json metrics = {
      {"overshoot_pct",
       "100 max(0, max yn - yn_f) / |yn_f|, yn = (y - (y0 + from)) / step the response normalized by the step "
       "(from = 0 for a step from rest at the operating point; times from the step), yn_f its final value; y on the "
       "fine grid (every plant sub-step), so a peak between samples counts; comparison row: over the first half "
       "of its run, the random load included, the positive step only"},
      {"final_value", "yn_f: the mean of yn over the last 10 % of the run (1 = on target)"},
      {"settling_time_s",
       "the last time |yn - yn_f| leaves the band 0.02 |yn_f| (2 % of the final value, not of the step), "
       "interpolated between fine-grid points; inf when the run ends outside the band"},
      {"settled", "whether the run ends inside the settling band"},
      {"rise_time_s",
       "time from yn first reaching 0.1 yn_f to first reaching 0.9 yn_f, each interpolated; inf if never; "
       "comparison row: over the first half of its run"},
      {"steady_state_error", "|1 - yn_f|, a fraction of the step"},
      {"peak_time_s", "the time of the largest yn (of the largest |y - level| for a load step)"},
      {"max_abs_u",
       "max |u| over the samples of the commanded, unsaturated controller output u (deviation from the operating "
       "point), from the run's step on (a transition's, a load step's); the actuator applies v = sat(u)"},
      {"min_u", "least commanded u over the samples"},
      {"max_u", "largest commanded u over the samples"},
      {"saturated_fraction", "fraction of the samples with u outside [min, max] of the limits, from the run's step on"},
      {"limit_usage", "max(max_u / max, min_u / min) with the limits as deviations (1 = a limit is touched)"},
      {"peak_deviation", "load step: max |y - (y0 + level)| on the fine grid from the load step on"},
      {"recovery_time_s",
       "load step: from the load step to the first fine-grid point after |y - (y0 + level)| last leaves the band "
       "(not interpolated); 0 when it never leaves, inf when outside at the end"},
      {"band", "load step: the recovery band, 0.02 times reference.step.max (0 without a step reference)"},
      {"sigma_u",
       "random run: standard deviation of u about its mean over the samples after settle_s, with 95 % "
       "half-widths from 20 batch means; comparison row: the sample standard deviation (n - 1) of u over the "
       "second half of its run, no half-width"},
      {"mu_u", "random run: mean of u over the samples after settle_s"},
      {"sigma_y", "random run: root mean square of y - level at the samples after settle_s"},
      {"N",
       "random run: the fraction of samples with u inside the limits, E[sat'(u)], the simulated counterpart of the "
       "quasilinear gain"},
      {"deviation_rms", "comparison row: root mean square of y - r at the samples over the second half of its run"},
  };
  std::string dropped;
  for (std::string_view token : kContainerTokens)
    dropped += (dropped.empty() ? "" : token == kContainerTokens.back() ? " or " : ", ") + std::string(token);
  const std::string lookup =
      "the definition of the number at a JSON pointer of this report: first read a pointer under one of run_sets as "
      "the same pointer under /verification and write every array index as *; then fields[pointer], where the last "
      "token may also match a pattern's * (a map's key); else metrics[key] when the number's object is one of "
      "metrics_scope; else drop a last token that is " +
      dropped +
      " (an element, a part of a complex number or of a statistic, defined with its container) and look again";
  json run_sets = json::array();
  for (std::string_view set : kRunSets) run_sets.push_back(set);
  json metrics_scope = json::array();
  for (std::string_view object : kMetricsScope) metrics_scope.push_back(object);
  return {
      {"lookup", lookup},
      {"run_sets", run_sets},
      {"metrics_scope", metrics_scope},
      {"fields", FieldDefinitions()},
      {"metrics", metrics},
      {"run_lengths",
       "a verification run lasts max(200 T, 20 time constants of the slowest closed-loop pole, 3 times the "
       "settling-time spec, 3 times the recovery-time spec), at most 200000 T; the transition settles at `from` "
       "for one run length and then runs another; a load step run lasts its start plus one run length; a random "
       "run lasts settle_s plus `samples` samples; a baseline run and the comparison run last max(5 s, 20 times "
       "the settling-time spec (0.2 s without one))"},
      {"worst_figures",
       "verification's own overshoot_pct, settling_time_s, rise_time_s and steady_state_error are the worst over "
       "every run of the verdict's verification (the step ladder, the transition, the operating levels, in the "
       "emitted arithmetic), its max_abs_u and saturated_fraction the worst over the step and load step runs; "
       "a baseline row is the worst over the two extreme steps from rest in float64, so a baseline row of the "
       "design's own architecture can differ from the design's row; its controller is the spec's baselines entry "
       "(spec.baselines, in the same order): a tf entry u = G_C (r - y) discretized by Tustin, no anti-windup; an "
       "adrc entry linear ADRC with its b0, wc (default design.pole_selection.wn) and wo = ratio wc; an architecture "
       "entry qlcc's own design of that architecture; and a last row qlcc's PID unless the spec lists one"},
      {"margins",
       "of the sampled linear loop (N = 1) broken at the plant input, L = -K P, closed loop 1 + L = 0, on a "
       "logarithmic grid of 4000 frequencies up to pi / T, crossings refined by bisection and minima by golden "
       "section: phase margin at every gain crossover, gain margins upper (> 0 dB) and lower (< 0 dB, a gain "
       "decrease) at every crossing of the negative real axis, delay margin as the phase lag e^(-j w tau), "
       "modulus margin min |1 + L| and the balanced disk margin (verification.sampled_loop)"},
      {"predictions",
       "design.predicted: the step runs of the verified loop with the saturation removed (N = 1, the linear "
       "prediction); design.predicted_quasilinear: the same runs with the saturation replaced by v = N u, for "
       "the plant and for the controller's own input, N of the design's quasilinear solution for its reference "
       "class (quasilinear.selected, or the tf design's N); both over the declared steps from rest (not the "
       "transition), each run duration_s long, with the worst figures over those runs, in float64"},
      {"closed_loop_poles",
       "design.closed_loop_poles for the servo: .continuous the target poles, .discrete the poles the sampled "
       "state feedback achieves, placed before design.servo.gain_boost multiplies the gains (with a boost, the "
       "poles of v = N u at N = 1 / gain_boost; the observer's are in design.servo); for ADRC: .continuous the "
       "continuous loop "
       "with its extended state observer, .discrete its sampled loop; verification.sampled_loop."
       "closed_loop_poles_z: every pole of the sampled linear loop of the design's float64 controller (plant, "
       "controller and observer states)"},
  };
}

}  // namespace qlcc::report
