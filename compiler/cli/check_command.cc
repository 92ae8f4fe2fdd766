// `qlcc check SPEC [--json]`: validate the spec, then the plant's poles, DC
// gain and open-loop stability, the step trackable domain and the existence
// verdict of qlc-theory.md section 3.
#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "compiler/cli/analysis_output.h"
#include "compiler/cli/command.h"
#include "compiler/cli/human_number.h"
#include "compiler/cli/json_output.h"
#include "compiler/cli/spec_loading.h"
#include "compiler/lti/non_finite.h"
#include "compiler/lti/numerical_error.h"
#include "compiler/lti/pole_stability.h"
#include "compiler/lti/state_space.h"
#include "compiler/design/step_existence.h"
#include "compiler/qlc/trackable_domain.h"
#include "compiler/spec/uncertain_plants.h"

namespace qlcc::cli {

namespace {

const char* kCheckHelp = R"(usage: qlcc check SPEC [--json]

Validate the spec SPEC and say whether a controller can exist.

Every error of the spec is reported, one per line on stderr, as
  FILE: /json/pointer: error: message
followed by a "note:" line with a hint where there is one. For a valid spec,
check prints the plant's poles, its DC gain P0 (infinite for an integrating
plant), whether it is open-loop unstable, the step trackable domain
  (1/C0 + P0) lo < r0 < (1/C0 + P0) hi
(with C0 = inf, i.e. P0 [lo, hi], unless the architecture is "fixed", whose
controller gives C0), and the existence verdict of qlc-theory.md section 3:
a controller tracking steps up to r0* with relative error e_ss* exists iff
  r0* <= hi P0 / (1 - e_ss*)        (always when P0 = inf)
for both step signs and either sign of P0, with the largest trackable step.

options:
  --json      print one JSON object on stdout: plant {poles, dc_gain,
              unstable}, trackable_domain {min, max}, existence {exists,
              max_step, ...}; infinite values are the strings "inf"/"-inf"
  -h, --help  this text

exit status: 0 valid (and a controller exists, for a step reference),
1 valid but no controller can track the steps, 2 invalid spec or usage.

examples:
  qlcc check examples/maglev/maglev.json
  qlcc check examples/maglev/maglev-seed.json --json
)";

std::string PlantForm(PlantSpec::Kind k) {
  switch (k) {
    case PlantSpec::Kind::kTf: return "tf";
    case PlantSpec::Kind::kZpk: return "zpk";
    case PlantSpec::Kind::kSs: return "ss";
    case PlantSpec::Kind::kNonlinear: return "nonlinear";
  }
  return "tf";
}

struct PlantFacts {
  std::vector<std::complex<double>> poles;  // sorted: real part descending, then imaginary
  lti::DcGain dc;
  int unstable_poles = 0;  // Re > tol
  int marginal_poles = 0;  // |Re| <= tol
  // Two of the poles on the axis coincide (a double integrator): the plant's
  // response grows without bound, so it is unstable, not marginally stable.
  bool repeated_axis_pole = false;
};

PlantFacts ComputePlantFacts(const Problem& problem) {
  PlantFacts f;
  // A given realization may have modes the transfer function cancels: its
  // eigenvalues are the honest poles.
  const Eigen::VectorXcd poles = problem.spec.plant.kind == PlantSpec::Kind::kSs
                                     ? lti::Poles(problem.plant_ss)
                                     : lti::Poles(problem.plant_tf);
  double scale = 1.0;
  for (Eigen::Index i = 0; i < poles.size(); ++i) {
    f.poles.push_back(poles(i));
    scale = std::max(scale, std::abs(poles(i)));
  }
  std::sort(f.poles.begin(), f.poles.end(), [](auto a, auto b) {
    return a.real() != b.real() ? a.real() > b.real() : a.imag() > b.imag();
  });
  const lti::PoleStability stability = lti::ClassifyPoles(f.poles);
  f.unstable_poles = stability.right_half_plane;
  f.marginal_poles = stability.on_axis;
  f.repeated_axis_pole = stability.repeated_on_axis;
  f.dc = problem.plant_dc;
  return f;
}

struct Verdict {
  lti::DcGain controller_dc{true, 1.0, 0};  // C0 used for the domain
  bool controller_given = false;
  qlc::TrackableDomain domain;
  bool applicable = false;  // a step reference
  double required_max = 0.0, required_min = 0.0, e_ss = 0.0;
  qlc::Existence existence;
  // The steps are trackable but a load step cannot be recovered from
  // (design::CheckStepExistence, qlc/load_hold.h): the diagnostic's pointer
  // and reason; empty otherwise.
  // Or a corner of plant.uncertainty's gain range fails existence (its steps
  // or its loads): violated "plant_gain".
  std::string load_pointer, load_reason, load_hint;
  std::string load_violated = "load_step";
  bool exists() const { return existence.exists && load_reason.empty(); }
};

Verdict ComputeVerdict(const Problem& problem) {
  const Spec& spec = problem.spec;
  Verdict v;
  if (spec.controller.architecture == Architecture::kFixed && spec.controller.tf) {
    v.controller_dc = lti::ComputeDcGain(*spec.controller.tf);
    v.controller_given = true;
  }
  v.domain = qlc::ComputeTrackableDomain(problem.plant_dc, v.controller_dc, spec.saturation);
  v.e_ss = spec.specs.steady_state_error.value_or(0.0);
  v.applicable = spec.reference.kind == Reference::Kind::kStep;
  v.required_max = v.applicable ? spec.reference.step_max : 0.0;
  v.required_min = v.applicable ? spec.reference.step_min.value_or(-spec.reference.step_max) : 0.0;
  // With no step reference the largest trackable steps are still reported.
  v.existence = qlc::CheckControllerExistence(problem.plant_dc, spec.saturation, v.required_max,
                                              v.required_min, {v.e_ss});
  if (v.applicable && v.existence.exists) {
    const design::StepExistence load = design::CheckStepExistence(problem);
    if (!load.exists) {
      v.load_pointer = load.pointer;
      v.load_reason = load.reason;
      v.load_hint = load.hint;
    }
    for (const UncertainPlant& p : UncertainPlants(problem)) {
      if (p.kind != "corner" || !v.load_reason.empty()) continue;
      const design::StepExistence corner = design::CheckStepExistence(p.problem);
      if (corner.exists) continue;
      v.load_violated = "plant_gain";
      v.load_pointer = "/plant/uncertainty/gain";
      v.load_reason = fmt::format("at the plant gain {} of plant.uncertainty: {}", HumanNumber(p.gain), corner.reason);
      v.load_hint = "narrow the gain range, reduce the steps or loads, or widen the actuator limits";
    }
  }
  return v;
}

OutputJson CheckJson(const Problem& problem, const PlantFacts& f, const Verdict& v,
                     const Diagnostics& ds) {
  const Spec& spec = problem.spec;
  OutputJson poles = OutputJson::array();
  for (const auto& p : f.poles) poles.push_back({p.real() + 0.0, p.imag() + 0.0});
  OutputJson plant = {{"form", PlantForm(spec.plant.kind)},
                      {"order", problem.plant_tf.den.size() - 1},
                      {"transfer_function", lti::ToString(problem.plant_tf)},
                      {"poles", poles},
                      {"dc_gain", JsonNumber(qlc::DcGainValue(f.dc))},
                      {"dc_gain_infinite", f.dc.infinite},
                      {"integrators", f.dc.integrators},
                      {"unstable", f.unstable_poles > 0 || f.repeated_axis_pole},
                      {"unstable_poles", f.unstable_poles},
                      {"marginal_poles", f.marginal_poles},
                      {"repeated_axis_pole", f.repeated_axis_pole}};
  OutputJson domain = {{"min", JsonNumber(v.domain.min)},
                       {"max", JsonNumber(v.domain.max)},
                       {"unbounded", std::isinf(v.domain.min) || std::isinf(v.domain.max)},
                       {"controller_dc_gain", JsonNumber(qlc::DcGainValue(v.controller_dc))},
                       {"controller_given", v.controller_given},
                       {"steady_gain", JsonNumber(v.domain.steady_gain)}};
  OutputJson existence = {{"applicable", v.applicable}};
  if (v.applicable) {
    existence["exists"] = v.exists();
  } else {
    existence["reason"] = spec.reference.kind == Reference::Kind::kRandom
                              ? "the reference is random, not a step"
                              : "the spec has no reference";
  }
  existence["max_step"] = JsonNumber(v.existence.max_step);
  existence["min_step"] = JsonNumber(v.existence.min_step);
  existence["max_step_infinite"] = std::isinf(v.existence.max_step);
  if (v.applicable) {
    existence["required_max"] = v.required_max;
    existence["required_min"] = v.required_min;
    if (!v.existence.exists) existence["violated"] = v.existence.violated;
    if (!v.load_reason.empty()) {
      existence["violated"] = v.load_violated;
      existence[v.load_violated] = {{"pointer", v.load_pointer}, {"reason", v.load_reason}};
    }
  }
  existence["steady_state_error"] = v.e_ss;
  existence["reachable_output"] = {{"min", JsonNumber(v.existence.reachable_min)},
                                   {"max", JsonNumber(v.existence.reachable_max)}};
  existence["condition"] = "r0* <= hi P0 / (1 - e_ss*) (qlc-theory.md section 3)";
  return {{"valid", true},
          {"name", spec.name},
          {"architecture", ArchitectureKeyword(spec.controller.architecture)},
          {"plant", plant},
          {"saturation", {{"min", spec.saturation.min}, {"max", spec.saturation.max}}},
          {"trackable_domain", domain},
          {"existence", existence},
          {"diagnostics", DiagnosticListJson(ds)}};
}

void PrintText(const std::string& path, const Problem& problem, const PlantFacts& f,
               const Verdict& v, std::ostream& out) {
  const Spec& spec = problem.spec;
  out << fmt::format("{}: valid spec \"{}\" (plant {}, order {}; architecture {})\n", TerminalText(path), spec.name,
                     PlantForm(spec.plant.kind), problem.plant_tf.den.size() - 1,
                     ArchitectureKeyword(spec.controller.architecture));
  out << "plant:            G_P(s) = " << lti::ToString(problem.plant_tf) << "\n";
  std::string poles;
  for (const auto& p : f.poles) poles += (poles.empty() ? "" : ", ") + HumanComplex(p);
  out << "poles:            " << (poles.empty() ? "none (a static gain)" : poles) << "\n";
  if (f.dc.infinite) {
    out << fmt::format("DC gain:          P0 = {}inf ({} free integrator{})\n",
                       f.dc.value < 0 ? "-" : "+", f.dc.integrators,
                       f.dc.integrators == 1 ? "" : "s");
  } else {
    out << "DC gain:          P0 = " << HumanNumber(f.dc.value) << "\n";
  }
  if (f.unstable_poles > 0) {
    out << fmt::format("stability:        open-loop unstable ({} pole{} in the right half-plane)\n",
                       f.unstable_poles, f.unstable_poles == 1 ? "" : "s");
  } else if (f.repeated_axis_pole) {
    out << fmt::format("stability:        open-loop unstable ({} poles on the imaginary axis, repeated there)\n",
                       f.marginal_poles);
  } else if (f.marginal_poles > 0) {
    out << fmt::format("stability:        marginally stable ({} pole{} on the imaginary axis)\n",
                       f.marginal_poles, f.marginal_poles == 1 ? "" : "s");
  } else {
    out << "stability:        open-loop stable\n";
  }
  const std::string c0 = v.controller_given
                             ? "C0 = " + HumanNumber(qlc::DcGainValue(v.controller_dc)) + " (fixed controller)"
                             : std::string("C0 = inf");
  out << fmt::format("trackable domain: {} < r0 < {}   ((1/C0 + P0) [lo, hi], {}, limits [{}, {}])\n",
                     HumanNumber(v.domain.min), HumanNumber(v.domain.max), c0, HumanNumber(spec.saturation.min),
                     HumanNumber(spec.saturation.max));
  const std::string steps =
      fmt::format("largest trackable steps: {} .. {} (e_ss* = {})", HumanNumber(v.existence.min_step),
                  HumanNumber(v.existence.max_step), HumanNumber(v.e_ss));
  if (!v.applicable) {
    out << "existence:        not applicable (" <<
        (spec.reference.kind == Reference::Kind::kRandom ? "random reference" : "no reference")
        << "); " << steps << "\n";
  } else if (v.exists()) {
    out << fmt::format("existence:        a controller exists for steps {} .. {}; {}\n", HumanNumber(v.required_min),
                       HumanNumber(v.required_max), steps);
    if (!spec.load_steps.empty() && spec.specs.disturbance.recovery_time_s)
      out << "                  the load steps are not excluded (a necessary condition: the mean input that holds "
             "each level against its load lies inside the limits)\n";
  } else if (v.existence.exists) {
    out << fmt::format("existence:        no controller exists: the steps {} .. {} are trackable, but {}\n",
                       HumanNumber(v.required_min), HumanNumber(v.required_max), v.load_reason);
  } else {
    out << fmt::format("existence:        no controller exists for steps {} .. {}; {}\n", HumanNumber(v.required_min),
                       HumanNumber(v.required_max), steps);
  }
}

// The infeasibility as a diagnostic at the step that cannot be tracked.
Diagnostic InfeasibleDiagnostic(const Problem& problem, const Verdict& v) {
  const bool max_side = v.existence.violated != "min";
  Diagnostic d;
  d.code = "infeasible";
  d.pointer = max_side ? "/reference/step/max"
                       : (problem.spec.reference.step_min ? "/reference/step/min" : "/reference/step/max");
  const double required = max_side ? v.required_max : v.required_min;
  const double limit = max_side ? v.existence.max_step : v.existence.min_step;
  d.message = fmt::format(
      "no controller can track a step of {}: the largest {} step is {} (r0* <= hi P0 / (1 - e_ss*), "
      "qlc-theory.md section 3)",
      HumanNumber(required), max_side ? "positive" : "negative", HumanNumber(limit));
  d.hint = problem.plant_dc.value == 0.0 && !problem.plant_dc.infinite
               ? std::string(
                     "the plant's DC gain is 0 (a zero at s = 0): no input holds a constant "
                     "output, so no step can be tracked")
               : fmt::format(
                     "the steady state needs an input beyond the actuator limits: reduce the "
                     "step to {} or widen the actuator limits",
                     HumanNumber(limit));
  return d;
}

int RunCheck(const std::vector<std::string>& args, CommandIo& io) {
  std::string path;
  bool json = false;
  for (const std::string& a : args) {
    if (a == "--json") {
      json = true;
    } else if (!a.empty() && a[0] == '-' && a != "-") {
      io.err << fmt::format("qlcc check: error: unknown option '{}'\n", TerminalText(a))
             << "qlcc check: note: usage: qlcc check SPEC [--json] (see qlcc check --help)\n";
      return kExitInvalid;
    } else if (path.empty()) {
      path = a;
    } else {
      io.err << fmt::format("qlcc check: error: more than one spec given ('{}' and '{}')\n", TerminalText(path),
                            TerminalText(a))
             << "qlcc check: note: check one spec at a time: qlcc check SPEC [--json]\n";
      return kExitInvalid;
    }
  }
  if (path.empty()) {
    io.err << "qlcc check: error: no spec given\n"
           << "qlcc check: note: usage: qlcc check SPEC [--json], e.g. qlcc check examples/maglev/maglev.json\n";
    return kExitInvalid;
  }
  LoadedProblem loaded;
  try {
    loaded = LoadProblem(path);
    if (!loaded.problem) {
      PrintDiagnostics(path, loaded.diagnostics, io.err);
      if (json) io.out << WriteJson({{"valid", false}, {"diagnostics", DiagnosticListJson(loaded.diagnostics)}});
      return loaded.exit_code;
    }
    const Problem& problem = *loaded.problem;
    const PlantFacts facts = ComputePlantFacts(problem);
    const Verdict verdict = ComputeVerdict(problem);
    Diagnostics diagnostics = loaded.diagnostics;
    const bool infeasible = verdict.applicable && !verdict.exists();
    if (infeasible && !verdict.existence.exists) diagnostics.Add(InfeasibleDiagnostic(problem, verdict));
    if (infeasible && verdict.existence.exists)
      diagnostics.Error(verdict.load_pointer, "infeasible", "no controller exists: " + verdict.load_reason,
                        verdict.load_hint);
    PrintDiagnostics(path, diagnostics, io.err);
    if (json) {
      io.out << WriteJson(CheckJson(problem, facts, verdict, diagnostics));
    } else {
      PrintText(path, problem, facts, verdict, io.out);
    }
    return infeasible ? kExitInfeasible : kExitOk;
  } catch (const NumericalError& e) {
    io.err << fmt::format("{}: error: {}\n", TerminalText(path), e.what());
    if (!e.hint().empty()) io.err << fmt::format("{}: note: {}\n", TerminalText(path), e.hint());
    return kExitInfeasible;
  }
}

const bool kCheckRegistered = RegisterCommand({
    "check",
    "validate a spec; poles, DC gain, trackable domain, controller existence",
    kCheckHelp,
    10,
    &RunCheck,
});

}  // namespace

}  // namespace qlcc::cli
