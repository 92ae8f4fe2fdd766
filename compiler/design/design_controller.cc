#include "compiler/design/design_controller.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include <fmt/format.h>

#include "compiler/design/architecture_search.h"
#include "compiler/spec/uncertain_plants.h"
#include "compiler/lti/numerical_error.h"

namespace qlcc::design {
namespace {

double LargestMagnitude(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

// tf: the gain K of the given structure by the S-root locus; fixed: the
// given controller analysed and verified (tf_gain_design.h).
void DesignTfArchitecture(const Problem& problem, const std::vector<double>& steps, DesignResult* r) {
  const Spec& spec = problem.spec;
  if (!spec.controller.tf) {
    r->diagnostics.Error("/controller/tf", "missing", "the tf and fixed architectures need a controller tf");
    r->failure = DesignFailureCode::kNoControllerTf;
    r->reason = "no controller tf";
    return;
  }
  TfGainDesignOptions o;
  o.verify = verify::VerifyOptionsForSpec(spec);
  const double T = spec.implementation->sample_time_s;
  TfGainDesign d =
      spec.controller.architecture == Architecture::kTf
          ? DesignTfGain(problem.plant_tf, *spec.controller.tf, spec.saturation, steps, spec.specs, T, o)
          : AnalyzeFixedController(problem.plant_tf, *spec.controller.tf, spec.saturation, steps,
                                   spec.specs, T, o);
  r->adjoint_bandwidth = d.prototype;
  r->reference_class = d.reference_class;
  r->speed = d.K;
  r->speed_meaning = "controller gain K";
  if (d.realization) r->controller = d.realization->controller;
  r->verification = d.verification;
  r->feasible = d.feasible;
  r->reason = d.reason;
  for (const std::string& note : d.notes) r->diagnostics.Warning("/controller/tf", "tf-analysis", note);
  r->architecture_design = std::move(d);
}

// The inactive intent keeps every command within (1 - effort_margin) of the
// limits; a load step held at a level needs, once recovered, the steady input
// level / P0 - d (-d with a free integrator in the plant). When that alone
// uses more of a limit than the margin leaves, no speed of any design helps:
// an error at the load's size (not a proof that no controller exists: the
// margin is the spec's choice).
std::optional<Diagnostic> LoadHoldOutsideMargin(const Problem& problem) {
  const Spec& spec = problem.spec;
  if (spec.controller.intent != Intent::kInactive) return std::nullopt;
  const lti::DcGain& p0 = problem.plant_dc;
  if (!p0.infinite && p0.value == 0.0) return std::nullopt;
  const double allowed = 1.0 - spec.controller.effort_margin;
  for (const LoadStep& load : spec.load_steps) {
    for (double level : verify::LoadStepLevels(spec.reference)) {
      const double v = (p0.infinite ? 0.0 : level / p0.value) - load.size;
      const double usage = v >= 0.0 ? v / spec.saturation.max : v / spec.saturation.min;
      if (usage <= allowed) continue;
      Diagnostic d;
      d.severity = Severity::kError;
      d.code = "load-outside-margin";
      d.pointer = load.pointer + "/size";
      d.message = fmt::format(
          "holding the level {:.6g} against the load step {:.6g} needs the steady input {:.6g} (= level / P0 - d), "
          "{:.3g} % of the limit {:.6g}; the inactive intent allows {:.3g} % (controller.effort_margin {:.6g})",
          level, load.size, v, 100.0 * usage, v >= 0.0 ? spec.saturation.max : spec.saturation.min, 100.0 * allowed,
          spec.controller.effort_margin);
      d.hint = usage > 1.0 ? std::string(
                                 "the load is beyond the actuator's authority at this level: reduce the load "
                                 "step or widen the actuator limits")
                           : fmt::format(
                                 "lower controller.effort_margin below {:.3g}, set controller.intent to "
                                 "\"boost\", or reduce the load step",
                                 1.0 - usage);
      return d;
    }
  }
  return std::nullopt;
}

// The design's own verification on every other plant of plant.uncertainty:
// feasible only when each meets every spec.
void VerifyOnUncertainPlants(const Problem& problem, const std::vector<double>& steps, DesignResult* r) {
  for (const UncertainPlant& p : UncertainPlants(problem)) {
    verify::VerifyOptions o = verify::VerifyOptionsForSpec(problem.spec);
    o.keep_trajectories = false;
    verify::PlantVerification pv{p.gain, p.kind, {}};
    try {
      pv.verification = verify::VerifyDesign(p.problem.plant_ss, *r->controller, steps, problem.spec.specs, o);
    } catch (const NumericalError& e) {
      pv.verification.meets_specs = false;
      pv.verification.failures.push_back(e.what());
    }
    if (!pv.verification.meets_specs && r->feasible) {
      r->feasible = false;
      std::string f;
      for (const std::string& line : pv.verification.failures) f += (f.empty() ? "" : "; ") + line;
      r->reason = fmt::format(
          "the design meets the specs on the nominal plant but not at the plant gain {:.6g} ({} "
          "of plant.uncertainty): {}",
          p.gain, p.kind, f);
    }
    r->uncertain_plants.push_back(std::move(pv));
  }
}

// The designed architectures other than the spec's own, and the servo's
// boost intent when the spec asks for the inactive one.
std::vector<std::pair<Architecture, Intent>> AlternativesTo(const ControllerSpec& c) {
  std::vector<std::pair<Architecture, Intent>> out;
  for (Architecture a : {Architecture::kServo, Architecture::kAdrc, Architecture::kPid})
    if (a != c.architecture) out.emplace_back(a, Intent::kInactive);
  if (c.intent == Intent::kInactive && c.architecture != Architecture::kAdrc)
    out.emplace_back(Architecture::kServo, Intent::kBoost);
  return out;
}

}  // namespace

std::vector<DesignResult::Alternative> DesignAlternatives(const Problem& problem, const DesignOptions& options) {
  std::vector<DesignResult::Alternative> alternatives;
  DesignOptions o = options;
  o.design_alternatives = false;
  for (const auto& [architecture, intent] : AlternativesTo(problem.spec.controller)) {
    Problem p = problem;
    p.spec.controller.architecture = architecture;
    p.spec.controller.intent = intent;
    const DesignResult d = DesignController(p, o);
    DesignResult::Alternative alt{architecture,          intent,      d.feasible, 0.0, 0.0, d.reason,
                                  d.limiting_constraint, d.controller};
    if (d.verification) {
      for (const verify::StepRun& run : d.verification->runs) {
        alt.settling_time_s = std::max(alt.settling_time_s, run.response.settling_time_s);
        alt.limit_usage = std::max(alt.limit_usage, run.effort.limit_usage);
      }
    }
    alternatives.push_back(std::move(alt));
  }
  return alternatives;
}

DesignResult DesignController(const Problem& problem, const DesignOptions& options) {
  DesignResult r;
  const Spec& spec = problem.spec;
  r.architecture = spec.controller.architecture;
  r.intent = spec.controller.intent;
  r.effort_margin = spec.controller.effort_margin;
  r.n_min = spec.controller.n_min;
  r.far_pole_ratio = options.poles.far_pole_ratio;
  r.observer_ratio = options.servo_observer_ratio;

  // 1. Existence.
  r.existence = CheckStepExistence(problem);
  const std::vector<double> steps = r.existence.steps;
  if (steps.empty()) {
    r.diagnostics.Error("/reference", "design-needs-steps",
                        "the servo and ADRC designs are specified by step references",
                        "declare a step reference");
    r.failure = DesignFailureCode::kNoStepReference;
    r.reason = "no step reference";
    return r;
  }
  if (!r.existence.exists) {
    r.failure = DesignFailureCode::kInfeasible;
    r.reason = r.existence.reason;
    r.diagnostics.Error(r.existence.pointer == "/reference/step" ? "/reference" : r.existence.pointer, "infeasible",
                        r.existence.reason,
                        r.existence.hint.empty() ? "reduce the step or widen the limits" : r.existence.hint);
    return r;
  }
  // Existence over the gain range: a corner with less gain tracks less.
  for (const UncertainPlant& p : UncertainPlants(problem)) {
    if (p.kind != "corner") continue;
    const StepExistence corner = CheckStepExistence(p.problem);
    if (corner.exists) continue;
    r.existence = corner;  // the corner's figures: its trackable steps and domain
    r.existence.reason = fmt::format("at the plant gain {:.6g} of plant.uncertainty: {}", p.gain, corner.reason);
    r.existence.pointer = "/plant/uncertainty/gain";
    r.existence.hint = "narrow the gain range, reduce the steps or loads, or widen the actuator limits";
    r.failure = DesignFailureCode::kInfeasible;
    r.reason = r.existence.reason;
    r.diagnostics.Error(r.existence.pointer, "infeasible", r.existence.reason, r.existence.hint);
    return r;
  }
  if (!spec.implementation || !(spec.implementation->sample_time_s > 0.0)) {
    r.diagnostics.Error("/implementation/sample_time_s", "missing",
                        "the design is made in discrete time and needs a sample time");
    r.failure = DesignFailureCode::kNoSampleTime;
    r.reason = "no sample time";
    return r;
  }
  if (!spec.specs.settling_time_s && !spec.specs.rise_time_s) {
    r.diagnostics.Error("/specs", "missing",
                        "a settling or rise time is needed to choose the closed-loop speed");
    r.failure = DesignFailureCode::kNoTimeSpec;
    r.reason = "no time spec";
    return r;
  }
  if (std::optional<Diagnostic> held = LoadHoldOutsideMargin(problem)) {
    r.failure = DesignFailureCode::kNoAdmissibleDesign;
    r.reason = held->message;
    r.diagnostics.Add(*held);
    return r;
  }
  // A static plant has no poles to place: refused here with the reason
  // (SelectClosedLoopPoles throws std::invalid_argument on it, an internal
  // error).
  if ((spec.controller.architecture == Architecture::kServo || spec.controller.architecture == Architecture::kAdrc ||
       spec.controller.architecture == Architecture::kPid) &&
      problem.plant_tf.den.size() < 2) {
    r.diagnostics.Error("/plant", "static-plant",
                        "the plant has no dynamics (order 0): the servo, ADRC and PID designs need a "
                        "plant of order 1 or more",
                        "model the actuator or sensor lag (e.g. den [tau, 1]), or use the \"tf\" "
                        "or \"fixed\" architecture");
    r.failure = DesignFailureCode::kStaticPlant;
    r.reason = "static plant";
    return r;
  }

  // 2. Adjoint bandwidth and the reference class.
  r.adjoint_bandwidth = qlc::ComputeAdjointBandwidth(spec.specs.overshoot_pct,
                                                     spec.specs.settling_time_s,
                                                     spec.specs.rise_time_s);
  r.reference_class.sigma = LargestMagnitude(steps);
  r.reference_class.bandwidth = r.adjoint_bandwidth->omega_a;
  r.reference_class.mean = 0.0;
  r.pair = DominantPairFromSpecs(spec.specs, options.poles);

  // 3. The architecture.
  try {
    switch (spec.controller.architecture) {
      case Architecture::kServo:
        DesignServoArchitecture(problem, options, steps, &r);
        break;
      case Architecture::kAdrc:
        if (spec.controller.intent == Intent::kBoost) {
          r.diagnostics.Warning("/controller/intent", "boost-not-for-adrc",
                                "intent \"boost\" applies to the servo; the ADRC is designed "
                                "with saturation inactive");
        }
        DesignAdrcArchitecture(problem, options, steps, &r);
        break;
      case Architecture::kPid:
        DesignPidArchitecture(problem, options, steps, &r);
        break;
      case Architecture::kTf:
      case Architecture::kFixed:
        DesignTfArchitecture(problem, steps, &r);
        break;
    }
  } catch (const NumericalError& e) {
    r.diagnostics.Error("/controller", "numerical", e.what(), e.hint());
    r.failure = DesignFailureCode::kNumerical;
    r.reason = e.what();
    r.feasible = false;
  }
  if (r.controller) r.controller->offsets = problem.offsets;
  if (r.controller && r.feasible) VerifyOnUncertainPlants(problem, steps, &r);
  if (!r.feasible && r.failure == DesignFailureCode::kNone)
    r.failure = r.controller ? DesignFailureCode::kMissesSpecs : DesignFailureCode::kNoAdmissibleDesign;
  if (!r.feasible && !r.reason.empty()) {
    r.diagnostics.Error("/specs", "design-failed", r.reason);
  }
  if (!r.feasible && options.design_alternatives &&
      (r.failure == DesignFailureCode::kMissesSpecs || r.failure == DesignFailureCode::kNoAdmissibleDesign ||
       r.failure == DesignFailureCode::kNumerical)) {
    r.alternatives = DesignAlternatives(problem, options);
  }
  return r;
}

bool IsSpecFailure(DesignFailureCode code) {
  switch (code) {
    case DesignFailureCode::kNoStepReference:
    case DesignFailureCode::kNoSampleTime:
    case DesignFailureCode::kNoTimeSpec:
    case DesignFailureCode::kNoControllerTf:
      return true;
    default:
      return false;
  }
}

}  // namespace qlcc::design
