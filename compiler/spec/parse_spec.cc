#include "compiler/spec/parse_spec.h"

#include <fmt/format.h>

#include "compiler/spec/c_identifier.h"
#include "compiler/spec/json_document.h"
#include "compiler/spec/parse_plant.h"
#include "compiler/spec/spec_field_reader.h"

namespace qlcc {

namespace {

// The current (and only) version of the spec language.
constexpr int kSpecVersion = 1;

// Each Parse* reads one section, adds every error it finds, and returns the
// value only when the section is valid.

// actuator: exactly one of saturation (deviations from the operating point,
// min < 0 < max) and range (absolute, min < max; Lower checks that it holds
// the operating point's input).
struct ActuatorSpec {
  Saturation saturation;
  std::optional<ActuatorRange> range;
};

std::optional<ActuatorSpec> ParseActuator(SpecFieldReader& r, const SpecJson& j) {
  const std::string p = "/actuator";
  if (!r.Object(j, p, {"saturation", "range"}, "actuator")) return std::nullopt;
  if (j.contains("saturation") && j.contains("range")) {
    r.Error(p + "/range", "exclusive",
            "the actuator limits are given twice, as \"saturation\" and \"range\": give exactly one",
            "\"saturation\" is in deviations from the operating point (min < 0 < max), \"range\" in "
            "absolute units (e.g. 0 to 12 V)");
    return std::nullopt;
  }
  const bool absolute = j.contains("range");
  const SpecJson* sat = absolute ? &j.at("range")
                                 : r.Required(j, p, "saturation",
                                              "the actuator limits: \"saturation\" {min, max} in deviations "
                                              "or \"range\" {min, max} in absolute units");
  if (sat == nullptr) return std::nullopt;
  const char* key = absolute ? "range" : "saturation";
  const std::string ps = p + "/" + key;
  if (!r.Object(*sat, ps, {"min", "max"}, std::string("actuator.") + key)) return std::nullopt;
  auto lo = r.RequiredNumber(*sat, ps, "min");
  auto hi = r.RequiredNumber(*sat, ps, "max");
  if (!lo || !hi) return std::nullopt;
  if (!(*lo < *hi)) {
    r.Error(ps + "/min", "range",
            fmt::format("{} min ({}) must be less than max ({})", key, FormatNumber(*lo), FormatNumber(*hi)));
    return std::nullopt;
  }
  if (absolute) return ActuatorSpec{{}, ActuatorRange{*lo, *hi}};
  bool ok = true;
  const char* around =
      "the limits are deviations from the operating point, so min < 0 < max; absolute limits go in "
      "\"actuator\": {\"range\": {min, max}}";
  if (!(*lo < 0)) {
    r.Error(ps + "/min", "range",
            fmt::format("saturation min must be negative, got {}", FormatNumber(*lo)), around);
    ok = false;
  }
  if (!(*hi > 0)) {
    r.Error(ps + "/max", "range",
            fmt::format("saturation max must be positive, got {}", FormatNumber(*hi)), around);
    ok = false;
  }
  if (!ok) return std::nullopt;
  return ActuatorSpec{Saturation{*lo, *hi}, std::nullopt};
}

// {sigma > 0, mean = 0, bandwidth > 0}.
std::optional<RandomSignal> ParseRandom(SpecFieldReader& r, const SpecJson& j,
                                        const std::string& p, const std::string& what) {
  if (!r.Object(j, p, {"sigma", "mean", "bandwidth"}, what)) return std::nullopt;
  RandomSignal s;
  bool ok = true;
  auto sigma = r.RequiredNumber(j, p, "sigma");
  ok = ok && sigma && r.CheckPositive(*sigma, p + "/sigma", "sigma");
  auto bandwidth = r.RequiredNumber(j, p, "bandwidth");
  ok = bandwidth && r.CheckPositive(*bandwidth, p + "/bandwidth", "bandwidth") && ok;
  auto mean = r.OptionalNumber(j, p, "mean");
  if (j.is_object() && j.contains("mean") && !mean) ok = false;
  if (!ok) return std::nullopt;
  s.sigma = *sigma;
  s.bandwidth = *bandwidth;
  s.mean = mean.value_or(0.0);
  return s;
}

// Exactly one member of `j` among `forms`; "" after reporting an error.
std::string OneOf(SpecFieldReader& r, const SpecJson& j, const std::string& p,
                  const std::vector<std::string>& forms, const std::string& what) {
  std::vector<std::string> given;
  for (const std::string& f : forms) {
    if (j.contains(f)) given.push_back(f);
  }
  if (given.empty()) {
    r.Error(p, "missing-field", fmt::format("the {} needs one of {}", what, QuotedList(forms)));
    return "";
  }
  if (given.size() > 1) {
    r.Error(JsonPointerAppend(p, given[1]), "exclusive",
            fmt::format("the {} is given more than once, as {}: give exactly one", what,
                        QuotedList(given, "and")));
    return "";
  }
  return given[0];
}

std::optional<Reference> ParseReference(SpecFieldReader& r, const SpecJson& j) {
  const std::string p = "/reference";
  if (!r.Object(j, p, {"step", "random"}, "reference")) return std::nullopt;
  const std::string form = OneOf(r, j, p, {"step", "random"}, "reference");
  if (form.empty()) return std::nullopt;
  Reference ref;
  if (form == "random") {
    auto s = ParseRandom(r, j.at("random"), p + "/random", "reference.random");
    if (!s) return std::nullopt;
    ref.kind = Reference::Kind::kRandom;
    ref.random = *s;
    return ref;
  }
  const std::string ps = p + "/step";
  const SpecJson& step = j.at("step");
  if (!r.Object(step, ps, {"max", "min", "smallest"}, "reference.step")) return std::nullopt;
  bool ok = true;
  auto max = r.RequiredNumber(step, ps, "max");
  ok = max && r.CheckPositive(*max, ps + "/max", "the largest step max");
  auto min = r.OptionalNumber(step, ps, "min");
  if (min) {
    ok = r.CheckNegative(*min, ps + "/min", "the most negative step min") && ok;
  } else if (step.contains("min")) {
    ok = false;
  }
  auto smallest = r.OptionalNumber(step, ps, "smallest");
  if (smallest) {
    ok = r.CheckPositive(*smallest, ps + "/smallest", "the smallest step") && ok;
    const double largest = max ? std::max(*max, min ? -*min : *max) : 0.0;
    if (ok && *smallest > largest) {
      r.Error(ps + "/smallest", "range",
              fmt::format("the smallest step to track, {}, is larger than the largest step, {}",
                          FormatNumber(*smallest), FormatNumber(largest)),
              "give a magnitude not larger than the larger of max and -min");
      ok = false;
    }
  } else if (step.contains("smallest")) {
    ok = false;
  }
  if (!ok) return std::nullopt;
  ref.kind = Reference::Kind::kStep;
  ref.step_max = *max;
  ref.step_min = min;
  ref.step_smallest = smallest;
  return ref;
}

// The load disturbances: one {"step": ...} or {"random": ...}, or an array
// of them; at most one random (the quasilinear analysis takes one).
struct Disturbances {
  std::optional<RandomSignal> random;
  std::vector<LoadStep> steps;
};

// At most this many load steps, each verified at every level of the reference.
constexpr std::size_t kMaxLoadSteps = 8;

std::optional<LoadStep> ParseLoadStep(SpecFieldReader& r, const SpecJson& j, const std::string& p) {
  if (!r.Object(j, p, {"size", "time_s"}, "disturbance.step")) return std::nullopt;
  auto size = r.RequiredNumber(j, p, "size");
  bool ok = size && r.CheckNonZero(*size, p + "/size", "the load step's size");
  auto time = r.OptionalNumber(j, p, "time_s");
  if (time && !(*time >= 0.0)) {
    r.Error(p + "/time_s", "range",
            fmt::format("the load step's time_s must not be negative, got {}", FormatNumber(*time)),
            "it is the time after the reference's step; leave it out to apply the load once that step has settled");
    ok = false;
  } else if (!time && j.contains("time_s")) {
    ok = false;
  }
  if (!ok) return std::nullopt;
  return LoadStep{*size, time, p};
}

std::optional<Disturbances> ParseDisturbance(SpecFieldReader& r, const SpecJson& j) {
  const std::string p = "/disturbance";
  std::vector<std::pair<const SpecJson*, std::string>> items;
  if (j.is_array()) {
    if (j.empty() || j.size() > kMaxLoadSteps + 1) {
      r.Error(p, "range", fmt::format("disturbance lists {} disturbances: give 1 to {}", j.size(), kMaxLoadSteps + 1));
      return std::nullopt;
    }
    for (std::size_t i = 0; i < j.size(); ++i) items.emplace_back(&j[i], JsonPointerAppend(p, std::to_string(i)));
  } else {
    items.emplace_back(&j, p);
  }
  Disturbances d;
  bool ok = true;
  for (const auto& [item, pi] : items) {
    if (!r.Object(*item, pi, {"step", "random"}, "disturbance")) {
      ok = false;
      continue;
    }
    const std::string form = OneOf(r, *item, pi, {"step", "random"}, "disturbance");
    if (form.empty()) {
      ok = false;
    } else if (form == "random") {
      if (d.random) {
        r.Error(pi + "/random", "exclusive", "a second random disturbance: the quasilinear analysis takes one",
                "give one random disturbance: the analysis has one colouring filter for it");
        ok = false;
        continue;
      }
      d.random = ParseRandom(r, item->at("random"), pi + "/random", "disturbance.random");
      ok = d.random.has_value() && ok;
    } else if (std::optional<LoadStep> s = ParseLoadStep(r, item->at("step"), pi + "/step")) {
      if (d.steps.size() == kMaxLoadSteps) {
        r.Error(pi, "range", fmt::format("more than {} load steps", kMaxLoadSteps));
        ok = false;
      }
      d.steps.push_back(*s);
    } else {
      ok = false;
    }
  }
  if (!ok) return std::nullopt;
  return d;
}

// The optional positive number `key` of object `j` into `out`; false after
// reporting an error (an absent key is no error).
bool ReadOptionalPositive(SpecFieldReader& r, const SpecJson& j, const std::string& p, const char* key,
                          std::optional<double>& out) {
  auto v = r.OptionalNumber(j, p, key);
  if (!v) return !j.contains(key);
  if (!r.CheckPositive(*v, JsonPointerAppend(p, key), key)) return false;
  out = v;
  return true;
}

std::optional<DisturbanceSpecs> ParseDisturbanceSpecs(SpecFieldReader& r, const SpecJson& j, const std::string& p) {
  if (!r.Object(j, p, {"peak_deviation", "recovery_time_s", "sigma_y"}, "specs.disturbance")) return std::nullopt;
  DisturbanceSpecs d;
  bool ok = true;
  auto read = [&](const char* key, std::optional<double>& out) { ok = ReadOptionalPositive(r, j, p, key, out) && ok; };
  read("peak_deviation", d.peak_deviation);
  read("recovery_time_s", d.recovery_time_s);
  read("sigma_y", d.sigma_y);
  if (!ok) return std::nullopt;
  return d;
}

std::optional<NoiseSpecs> ParseNoiseSpecs(SpecFieldReader& r, const SpecJson& j, const std::string& p) {
  if (!r.Object(j, p, {"sigma_u", "sigma_u_pct"}, "specs.noise")) return std::nullopt;
  NoiseSpecs n;
  bool ok = true;
  auto read = [&](const char* key, std::optional<double>& out) { ok = ReadOptionalPositive(r, j, p, key, out) && ok; };
  read("sigma_u", n.sigma_u);
  read("sigma_u_pct", n.sigma_u_pct);
  if (ok && n.sigma_u && n.sigma_u_pct) {
    r.Error(p + "/sigma_u_pct", "exclusive", "specs.noise gives both sigma_u and sigma_u_pct",
            "give the bound once: in the input's units (sigma_u) or in percent of half the actuator's span");
    ok = false;
  } else if (ok && !n.any()) {
    r.Error(p, "missing-field", "specs.noise needs sigma_u or sigma_u_pct");
    ok = false;
  }
  if (!ok) return std::nullopt;
  return n;
}

// The sensor noise: {"sigma": s} (white samples) or {"sigma": s, "bandwidth": w}.
std::optional<SensorNoise> ParseNoise(SpecFieldReader& r, const SpecJson& j) {
  const std::string p = "/noise";
  if (!r.Object(j, p, {"sigma", "bandwidth"}, "noise")) return std::nullopt;
  SensorNoise n;
  auto sigma = r.RequiredNumber(j, p, "sigma");
  bool ok = sigma && r.CheckPositive(*sigma, p + "/sigma", "the noise's sigma");
  ok = ReadOptionalPositive(r, j, p, "bandwidth", n.bandwidth) && ok;
  if (!ok) return std::nullopt;
  n.sigma = *sigma;
  return n;
}

std::optional<PerformanceSpecs> ParsePerformance(SpecFieldReader& r, const SpecJson& j) {
  const std::string p = "/specs";
  if (!r.Object(j, p, {"overshoot_pct", "settling_time_s", "rise_time_s", "steady_state_error", "disturbance", "noise"},
                "specs")) {
    return std::nullopt;
  }
  PerformanceSpecs specs;
  bool ok = true;
  auto read = [&](const char* key, std::optional<double>& out) { ok = ReadOptionalPositive(r, j, p, key, out) && ok; };
  read("overshoot_pct", specs.overshoot_pct);
  read("settling_time_s", specs.settling_time_s);
  read("rise_time_s", specs.rise_time_s);
  read("steady_state_error", specs.steady_state_error);
  if (j.contains("disturbance")) {
    if (std::optional<DisturbanceSpecs> d = ParseDisturbanceSpecs(r, j.at("disturbance"), p + "/disturbance"))
      specs.disturbance = *d;
    else
      ok = false;
  }
  if (j.contains("noise")) {
    if (std::optional<NoiseSpecs> n = ParseNoiseSpecs(r, j.at("noise"), p + "/noise"))
      specs.noise = *n;
    else
      ok = false;
  }
  if (specs.steady_state_error && !(*specs.steady_state_error < 1)) {
    r.Error(p + "/steady_state_error", "range",
            fmt::format("steady_state_error is a fraction of the step and must be below 1, got {}",
                        FormatNumber(*specs.steady_state_error)),
            "write 1 % as 0.01");
    ok = false;
  }
  if (!ok) return std::nullopt;
  return specs;
}

// The spec keywords of the architectures, in the order of the messages.
const std::vector<std::string>& ArchitectureNames() {
  static const std::vector<std::string> names = {"fixed", "tf", "servo", "adrc", "pid"};
  return names;
}

std::optional<Architecture> ArchitectureFromName(SpecFieldReader& r, const std::string& name,
                                                 const std::string& pointer) {
  for (Architecture a :
       {Architecture::kFixed, Architecture::kTf, Architecture::kServo, Architecture::kAdrc, Architecture::kPid})
    if (name == ArchitectureKeyword(a)) return a;
  const std::string close = ClosestMatch(name, ArchitectureNames());
  r.Error(pointer, "enum", fmt::format("unknown architecture \"{}\"", name),
          close.empty() ? fmt::format("use one of {}", QuotedList(ArchitectureNames()))
                        : fmt::format("did you mean \"{}\"?", close));
  return std::nullopt;
}

std::optional<ControllerSpec> ParseController(SpecFieldReader& r, const SpecJson& j) {
  const std::string p = "/controller";
  if (!r.Object(j, p,
                {"architecture", "tf", "b0", "observer_bandwidth_ratio", "intent", "n_min",
                 "effort_margin"},
                "controller")) {
    return std::nullopt;
  }
  ControllerSpec c;
  bool ok = true;
  const SpecJson* arch = r.Required(j, p, "architecture", "\"fixed\", \"tf\", \"servo\", \"adrc\" or \"pid\"");
  std::optional<std::string> name;
  if (arch != nullptr) name = r.String(*arch, p + "/architecture");
  if (!name) return std::nullopt;
  const std::optional<Architecture> architecture = ArchitectureFromName(r, *name, p + "/architecture");
  if (!architecture) return std::nullopt;
  c.architecture = *architecture;
  const bool needs_tf = c.architecture == Architecture::kFixed || c.architecture == Architecture::kTf;
  if (const SpecJson* tf = r.Optional(j, "tf")) {
    if (!needs_tf) {
      r.Error(p + "/tf", "not-applicable",
              fmt::format("a controller tf is used by the \"fixed\" and \"tf\" architectures, not \"{}\"",
                          *name),
              "remove it, or change the architecture");
      ok = false;
    } else {
      auto g = ParseTransferFunctionSpec(r, *tf, p + "/tf", "controller");
      ok = ok && g.has_value();
      c.tf = g;
    }
  } else if (needs_tf) {
    r.Error(p, "missing-field",
            fmt::format("missing required field \"tf\": the \"{}\" architecture needs {}", *name,
                        c.architecture == Architecture::kFixed
                            ? "the controller transfer function"
                            : "the controller structure whose gain K is designed"));
    ok = false;
  }
  const bool adrc = c.architecture == Architecture::kAdrc;
  for (const char* key : {"b0", "observer_bandwidth_ratio"}) {
    if (j.contains(key) && !adrc) {
      r.Error(JsonPointerAppend(p, key), "not-applicable",
              fmt::format("{} is an \"adrc\" setting, the architecture is \"{}\"", key, *name));
      ok = false;
    }
  }
  if (adrc) {
    if (auto b0 = r.OptionalNumber(j, p, "b0")) {
      if (r.CheckNonZero(*b0, p + "/b0", "b0")) {
        c.b0 = b0;
      } else {
        ok = false;
      }
    } else if (j.contains("b0")) {
      ok = false;
    }
    if (auto ratio = r.OptionalNumber(j, p, "observer_bandwidth_ratio")) {
      if (r.CheckPositive(*ratio, p + "/observer_bandwidth_ratio", "observer_bandwidth_ratio")) {
        c.observer_bandwidth_ratio = *ratio;
      } else {
        ok = false;
      }
    } else if (j.contains("observer_bandwidth_ratio")) {
      ok = false;
    }
  }
  if (const SpecJson* intent = r.Optional(j, "intent")) {
    auto s = r.String(*intent, p + "/intent");
    if (s && *s != "inactive" && *s != "boost") {
      const std::string close = ClosestMatch(*s, {"inactive", "boost"});
      r.Error(p + "/intent", "enum", fmt::format("unknown intent \"{}\"", *s),
              close.empty() ? "use \"inactive\" (keep the saturation inactive) or \"boost\" "
                              "(accept it and boost the gain by 1/N)"
                            : fmt::format("did you mean \"{}\"?", close));
      s.reset();
    }
    ok = ok && s.has_value();
    if (s) c.intent = *s == "boost" ? Intent::kBoost : Intent::kInactive;
  }
  if (auto n_min = r.OptionalNumber(j, p, "n_min")) {
    if (*n_min > 0 && *n_min <= 1) {
      c.n_min = *n_min;
    } else {
      r.Error(p + "/n_min", "range",
              fmt::format("n_min is a quasilinear gain N and must be in (0, 1], got {}",
                          FormatNumber(*n_min)));
      ok = false;
    }
  } else if (j.contains("n_min")) {
    ok = false;
  }
  if (auto margin = r.OptionalNumber(j, p, "effort_margin")) {
    if (*margin >= 0 && *margin < 1) {
      c.effort_margin = *margin;
    } else {
      r.Error(p + "/effort_margin", "range",
              fmt::format("effort_margin is a fraction of the limits and must be in [0, 1), got {}",
                          FormatNumber(*margin)));
      ok = false;
    }
  } else if (j.contains("effort_margin")) {
    ok = false;
  }
  if (!ok) return std::nullopt;
  return c;
}

std::optional<BaselineSpec> ParseBaseline(SpecFieldReader& r, const SpecJson& j, const std::string& p) {
  if (!r.Object(j, p, {"name", "note", "tf", "adrc", "architecture"}, "baseline")) return std::nullopt;
  BaselineSpec b;
  bool ok = true;
  if (const SpecJson* name = r.Required(j, p, "name", "the row's name in the report")) {
    auto s = r.String(*name, p + "/name");
    ok = s.has_value();
    if (s) b.name = *s;
  } else {
    ok = false;
  }
  if (const SpecJson* note = r.Optional(j, "note")) {
    auto s = r.String(*note, p + "/note");
    ok = ok && s.has_value();
    if (s) b.note = *s;
  }
  const std::string form = OneOf(r, j, p, {"tf", "adrc", "architecture"}, "baseline");
  if (form.empty()) return std::nullopt;
  if (form == "tf") {
    b.kind = BaselineSpec::Kind::kTransferFunction;
    b.tf = ParseTransferFunctionSpec(r, j.at("tf"), p + "/tf", "baseline controller");
    ok = ok && b.tf.has_value();
  } else if (form == "adrc") {
    b.kind = BaselineSpec::Kind::kAdrc;
    const std::string pa = p + "/adrc";
    const SpecJson& a = j.at("adrc");
    if (!r.Object(a, pa, {"b0", "wc", "observer_bandwidth_ratio"}, "baseline adrc")) return std::nullopt;
    auto b0 = r.RequiredNumber(a, pa, "b0");
    ok = b0 && r.CheckNonZero(*b0, pa + "/b0", "b0") && ok;
    if (b0) b.b0 = *b0;
    if (auto wc = r.OptionalNumber(a, pa, "wc")) {
      ok = r.CheckPositive(*wc, pa + "/wc", "wc") && ok;
      b.wc = wc;
    } else if (a.contains("wc")) {
      ok = false;
    }
    if (auto ratio = r.OptionalNumber(a, pa, "observer_bandwidth_ratio")) {
      ok = r.CheckPositive(*ratio, pa + "/observer_bandwidth_ratio", "observer_bandwidth_ratio") && ok;
      b.observer_bandwidth_ratio = *ratio;
    } else if (a.contains("observer_bandwidth_ratio")) {
      ok = false;
    }
  } else {
    b.kind = BaselineSpec::Kind::kArchitecture;
    auto s = r.String(j.at("architecture"), p + "/architecture");
    std::optional<Architecture> arch = s ? ArchitectureFromName(r, *s, p + "/architecture") : std::nullopt;
    if (arch && *arch != Architecture::kServo && *arch != Architecture::kAdrc && *arch != Architecture::kPid) {
      r.Error(p + "/architecture", "enum",
              fmt::format("a baseline architecture is \"servo\", \"adrc\" or \"pid\", not \"{}\"", *s),
              "compare a given controller with \"tf\": {\"num\": [...], \"den\": [...]}");
      arch.reset();
    }
    ok = ok && arch.has_value();
    if (arch) b.architecture = *arch;
  }
  if (!ok) return std::nullopt;
  return b;
}

// At most kMaxBaselines rows: each one is a simulation (or a design) more.
constexpr std::size_t kMaxBaselines = 16;

std::optional<std::vector<BaselineSpec>> ParseBaselines(SpecFieldReader& r, const SpecJson& j) {
  const std::string p = "/baselines";
  if (!j.is_array()) {
    r.Error(p, "type", fmt::format("baselines must be an array, got {}", JsonTypeName(j)),
            "a list of {\"name\", and one of \"tf\", \"adrc\", \"architecture\"}");
    return std::nullopt;
  }
  if (j.size() > kMaxBaselines) {
    r.Error(p, "range", fmt::format("{} baselines given, at most {} are simulated", j.size(), kMaxBaselines));
    return std::nullopt;
  }
  std::vector<BaselineSpec> out;
  bool ok = true;
  for (std::size_t i = 0; i < j.size(); ++i) {
    auto b = ParseBaseline(r, j[i], p + "/" + std::to_string(i));
    ok = ok && b.has_value();
    if (b) out.push_back(std::move(*b));
  }
  if (!ok) return std::nullopt;
  return out;
}

std::optional<ImplementationSpec> ParseImplementation(SpecFieldReader& r, const SpecJson& j) {
  const std::string p = "/implementation";
  if (!r.Object(j, p,
                {"sample_time_s", "numeric", "prefix", "y_range", "r_range", "force", "layout", "computation_delay"},
                "implementation")) {
    return std::nullopt;
  }
  ImplementationSpec impl;
  bool ok = true;
  auto ts = r.RequiredNumber(j, p, "sample_time_s");
  ok = ts && r.CheckPositive(*ts, p + "/sample_time_s", "sample_time_s");
  if (ok) impl.sample_time_s = *ts;
  if (const SpecJson* numeric = r.Optional(j, "numeric")) {
    auto s = r.String(*numeric, p + "/numeric");
    const std::vector<std::string> names = {"float32", "float64", "q15", "q31"};
    if (s) {
      if (*s == "float32") {
        impl.numeric = Numeric::kFloat32;
      } else if (*s == "float64") {
        impl.numeric = Numeric::kFloat64;
      } else if (*s == "q15") {
        impl.numeric = Numeric::kQ15;
      } else if (*s == "q31") {
        impl.numeric = Numeric::kQ31;
      } else {
        const std::string close = ClosestMatch(*s, names);
        r.Error(p + "/numeric", "enum", fmt::format("unknown numeric type \"{}\"", *s),
                close.empty() ? fmt::format("use one of {}", QuotedList(names))
                              : fmt::format("did you mean \"{}\"?", close));
        ok = false;
      }
    } else {
      ok = false;
    }
  }
  if (const SpecJson* prefix = r.Required(j, p, "prefix", "the C identifier prefix of the emitted code")) {
    auto s = r.String(*prefix, p + "/prefix");
    if (s) {
      const std::string why = CheckCPrefix(*s);
      if (why.empty()) {
        impl.prefix = *s;
      } else {
        r.Error(p + "/prefix", "identifier",
                fmt::format("prefix \"{}\" cannot start C identifiers: {}", *s, why),
                "use a short lowercase name such as \"maglev\" or \"pitch_ctl\"");
        ok = false;
      }
    } else {
      ok = false;
    }
  } else {
    ok = false;
  }
  for (const char* key : {"y_range", "r_range"}) {
    if (const SpecJson* range = r.Optional(j, key)) {
      auto v = r.Range(*range, JsonPointerAppend(p, key));
      ok = ok && v.has_value();
      (std::string(key) == "y_range" ? impl.y_range : impl.r_range) = v;
    }
  }
  if (const SpecJson* force = r.Optional(j, "force")) {
    auto b = r.Bool(*force, p + "/force");
    ok = ok && b.has_value();
    impl.force = b.value_or(false);
  }
  const bool floating = impl.numeric == Numeric::kFloat32 || impl.numeric == Numeric::kFloat64;
  impl.layout = floating ? ImplementationSpec::Layout::kUnrolled : ImplementationSpec::Layout::kTables;
  if (const SpecJson* layout = r.Optional(j, "layout")) {
    auto s = r.String(*layout, p + "/layout");
    const std::vector<std::string> names = {"tables", "unrolled"};
    if (!s) {
      ok = false;
    } else if (*s == "unrolled") {
      impl.layout = ImplementationSpec::Layout::kUnrolled;
    } else if (*s == "tables" && floating) {
      r.Error(p + "/layout", "layout-floating",
              "the floating-point step is always written out term by term: \"tables\" is a fixed-point layout",
              "remove layout, or give \"unrolled\"");
      ok = false;
    } else if (*s == "tables") {
      impl.layout = ImplementationSpec::Layout::kTables;
    } else {
      const std::string close = ClosestMatch(*s, names);
      r.Error(
          p + "/layout", "enum", fmt::format("unknown layout \"{}\"", *s),
          close.empty() ? fmt::format("use one of {}", QuotedList(names)) : fmt::format("did you mean \"{}\"?", close));
      ok = false;
    }
  }
  if (const SpecJson* delay = r.Optional(j, "computation_delay")) {
    if (delay->is_number_integer() && (delay->get<long long>() == 0 || delay->get<long long>() == 1)) {
      impl.computation_delay = static_cast<int>(delay->get<long long>());
    } else {
      r.Error(p + "/computation_delay", "enum",
              fmt::format("computation_delay must be 0 or 1 (samples), got {}", delay->dump()),
              "1: the command computed from y at sample k is applied at sample k + 1");
      ok = false;
    }
  }
  if (!ok) return std::nullopt;
  return impl;
}

}  // namespace

ParseResult ParseSpec(const std::string& json_text) {
  ParseResult result;
  JsonDocument doc = ReadJsonDocument(json_text);
  result.diagnostics.Append(doc.diagnostics);
  if (!doc.json) return result;
  const SpecJson& j = *doc.json;
  SpecFieldReader r(result.diagnostics);
  if (!r.Object(j, "",
                {"qlcc", "name", "plant", "actuator", "reference", "disturbance", "noise", "specs", "controller",
                 "implementation", "baselines"},
                "the spec")) {
    return result;
  }
  Spec spec;
  bool ok = true;
  if (const SpecJson* version = r.Required(j, "", "qlcc", "the spec language version: \"qlcc\": 1")) {
    if (!version->is_number_integer() || version->get<long long>() != kSpecVersion) {
      r.Error("/qlcc", "version",
              fmt::format("unsupported spec language version {}", version->dump()),
              fmt::format("this qlcc reads version {}", kSpecVersion));
      ok = false;
    }
  } else {
    ok = false;
  }
  if (const SpecJson* name = r.Required(j, "", "name")) {
    auto s = r.String(*name, "/name");
    if (s) {
      const std::string why = CheckSpecName(*s);
      if (why.empty()) {
        spec.name = *s;
      } else {
        r.Error("/name", "name", fmt::format("name \"{}\" is not allowed: {}", *s, why),
                "the name becomes file names: use letters, digits, '_' and '-'");
        ok = false;
      }
    } else {
      ok = false;
    }
  } else {
    ok = false;
  }
  // Each section is read even after an earlier one failed, so that every
  // error is reported in one run.
  auto section = [&](const char* key, bool required, auto parse, auto& out) {
    const SpecJson* member = required ? r.Required(j, "", key) : r.Optional(j, key);
    if (member == nullptr) {
      ok = ok && !required;
      return false;
    }
    auto v = parse(r, *member);
    if (!v) {
      ok = false;
      return false;
    }
    out = std::move(*v);
    return true;
  };
  section("plant", true, [](SpecFieldReader& rr, const SpecJson& m) {
    return ParsePlantSpec(rr, m, "/plant");
  }, spec.plant);
  ActuatorSpec actuator;
  if (section("actuator", true, ParseActuator, actuator)) {
    spec.saturation = actuator.saturation;
    spec.actuator_range = actuator.range;
  }
  const bool has_reference = j.contains("reference");
  if (has_reference) {
    section("reference", false, ParseReference, spec.reference);
  } else {
    spec.reference.kind = Reference::Kind::kNone;
  }
  bool disturbance_read = false;
  if (j.contains("disturbance")) {
    Disturbances d;
    if (section("disturbance", false, ParseDisturbance, d)) {
      spec.disturbance = d.random;
      spec.load_steps = std::move(d.steps);
      disturbance_read = true;
    }
  }
  if (!has_reference && !j.contains("disturbance")) {
    r.Error("", "missing-field", "missing required field \"reference\"",
            "a spec without a reference regulates against a \"disturbance\": give one of the two");
    ok = false;
  } else if (!has_reference && disturbance_read && !spec.disturbance) {
    r.Error("/disturbance", "missing-field",
            "a spec without a reference is analysed against a random disturbance, and this one has none",
            "add {\"random\": {sigma, bandwidth}}, or a step \"reference\" to verify the load steps against");
    ok = false;
  }
  if (j.contains("noise")) {
    SensorNoise n;
    if (section("noise", false, ParseNoise, n)) spec.noise = n;
  }
  const bool specs_read = section("specs", false, ParsePerformance, spec.specs);
  if (spec.plant.operating_range && has_reference && spec.reference.kind != Reference::Kind::kStep) {
    r.Error(spec.plant.operating_range->pointer, "not-applicable",
            "a range of operating points is verified by steps from rest at each point, and the reference is not a "
            "step",
            "give \"reference\": {\"step\": {...}}");
    ok = false;
  } else if (spec.plant.operating_range && !has_reference) {
    r.Error(spec.plant.operating_range->pointer, "not-applicable",
            "a range of operating points is verified by steps from rest at each point, and the spec has no "
            "reference",
            "give \"reference\": {\"step\": {...}}");
    ok = false;
  }
  if (specs_read && spec.specs.noise.any() && !j.contains("noise") &&
      (!j.contains("disturbance") || (disturbance_read && !spec.disturbance))) {
    r.Error("/specs/noise", "not-applicable",
            "specs.noise bounds the command's response to the random inputs, and the spec has none (no \"noise\", "
            "no random \"disturbance\")",
            "add \"noise\": {\"sigma\": ...} (the measurement's noise, the output's units)");
    ok = false;
  }
  if (specs_read && spec.specs.disturbance.sigma_y &&
      (!j.contains("disturbance") || (disturbance_read && !spec.disturbance))) {
    r.Error("/specs/disturbance/sigma_y", "not-applicable",
            "specs.disturbance.sigma_y bounds the response to a random load, and the spec declares none",
            "add {\"random\": {\"sigma\": ..., \"bandwidth\": ...}} to \"disturbance\"");
    ok = false;
  }
  // A load step that comes before the reference's step has settled: its
  // figures, relative to the level, include that step's own transient.
  for (const LoadStep& load : spec.load_steps)
    if (load.time_s && spec.specs.settling_time_s && *load.time_s < *spec.specs.settling_time_s)
      r.diagnostics().Warning(load.pointer + "/time_s", "load-before-settling",
                              fmt::format("the load step comes {} s after the reference's step, before the {} s "
                                          "it may take to settle: at the levels away from rest its peak deviation "
                                          "and recovery include that step's own transient",
                                          FormatNumber(*load.time_s), FormatNumber(*spec.specs.settling_time_s)),
                              "leave time_s out to apply the load once the step has settled");
  if (specs_read && spec.specs.disturbance.any() && disturbance_read && spec.load_steps.empty()) {
    r.Error("/specs/disturbance", "not-applicable",
            "specs.disturbance bounds the response to a load step, and the spec declares none",
            "add {\"step\": {\"size\": ...}} to \"disturbance\"");
    ok = false;
  } else if (spec.specs.disturbance.any() && !j.contains("disturbance")) {
    r.Error("/specs/disturbance", "not-applicable",
            "specs.disturbance bounds the response to a load step, and the spec has no \"disturbance\"",
            "add \"disturbance\": {\"step\": {\"size\": ...}}");
    ok = false;
  }
  section("controller", true, ParseController, spec.controller);
  if (j.contains("implementation")) {
    ImplementationSpec impl;
    if (section("implementation", false, ParseImplementation, impl)) spec.implementation = impl;
  }
  if (j.contains("baselines")) section("baselines", false, ParseBaselines, spec.baselines);
  // A declared r_range is the range the fixed-point C can represent: a step
  // outside it would be saturated in the emitted code (and a "meets" verdict
  // would be about a reference the C never sees).
  if (spec.implementation && spec.implementation->r_range && spec.reference.kind == Reference::Kind::kStep) {
    const auto [lo, hi] = *spec.implementation->r_range;
    const double step_lo = spec.reference.step_min.value_or(-spec.reference.step_max);
    const double step_hi = spec.reference.step_max;
    if (step_lo < lo || step_hi > hi) {
      const bool low = step_lo < lo;
      r.Error("/implementation/r_range", "range-narrower-than-steps",
              fmt::format("r_range [{:g}, {:g}] does not hold the declared step {:g} (/reference/step/{}): the C "
                          "would saturate the reference",
                          lo, hi, low ? step_lo : step_hi, low ? "min" : "max"),
              fmt::format("widen r_range to at least [{:g}, {:g}], or remove it (the default holds every step)",
                          std::min(lo, step_lo), std::max(hi, step_hi)));
    }
  }
  if (ok && !result.diagnostics.HasErrors()) result.spec = std::move(spec);
  return result;
}

}  // namespace qlcc
