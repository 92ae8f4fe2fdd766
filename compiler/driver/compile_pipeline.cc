#include "compiler/driver/compile_pipeline.h"

#include <cmath>
#include <limits>
#include <memory>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "compiler/codegen/generate_code.h"
#include "compiler/codegen/manifest.h"
#include "compiler/codegen/shipped_controller.h"
#include "compiler/codegen/word_length_diagnosis.h"
#include "compiler/design/architecture_search.h"
#include "compiler/design/baselines.h"
#include "compiler/design/design_controller.h"
#include "compiler/design/sampled_plant.h"
#include "compiler/design/tf_loci.h"
#include "compiler/driver/simulator_loop_runner.h"
#include "compiler/lti/controllability.h"
#include "compiler/lti/discretize.h"
#include "compiler/lti/eigenvalues.h"
#include "compiler/lti/numerical_error.h"
#include "compiler/lti/state_space.h"
#include "compiler/qlc/monte_carlo.h"
#include "compiler/report/report_document.h"
#include "compiler/report/theory_page.h"
#include "compiler/report/write_report.h"
#include "compiler/spec/uncertain_plants.h"
#include "compiler/verify/nonlinear_check.h"
#include "compiler/verify/plant_factory.h"
#include "compiler/verify/recovery_limits.h"
#include "compiler/verify/sampled_monte_carlo.h"
#include "compiler/verify/verify_design.h"

namespace qlcc::driver {
namespace {

using report::PipelineFailure;
using report::PipelineStage;

// The Monte Carlo of a tf design's continuous loop: 2000 time constants
// (seconds of compile time, not minutes).
constexpr double kTfMonteCarloHorizon = 2000.0;

void Report(ProgressSink* progress, std::string_view stage) {
  if (progress) progress->StageStarted(stage);
}

std::string Human(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (std::isnan(v)) return "nan";
  return fmt::format("{:.6g}", v);
}

// The equivalent gain of the design's quasilinear solution for its reference
// class (the servo's, ADRC's and PID's sampled loop; the tf design's
// continuous one), when there is one in (0, 1].
std::optional<double> QuasilinearGain(const design::DesignResult& d) {
  double N = std::numeric_limits<double>::quiet_NaN();
  if (d.quasilinear) N = d.quasilinear->principal.N;
  if (d.tf()) N = d.tf()->N;
  if (!(N > 0.0 && N <= 1.0)) return std::nullopt;
  return N;
}

// A prediction of the step runs: the verified loop with the saturation
// replaced by the gain v = N u (qlc-theory.md sections 2 and 6): the plant's
// input and the controller's own input v both get N u, the loop of
// design::SampledClosedLoop at N, simulated as the verification simulates
// the saturated one, over the declared steps from rest (no transition, which
// stands for the larger step a saturating loop must also take). N = 1 is the
// linear prediction (the saturation removed; x * 1.0 is exact), N of the
// quasilinear solution the quasilinear one.
std::optional<verify::Verification> PredictWithGain(const Problem& problem, const design::DesignResult& d, double N) {
  DiscreteController quasilinear = *d.controller;
  quasilinear.limits.min = -std::numeric_limits<double>::infinity();
  quasilinear.limits.max = std::numeric_limits<double>::infinity();
  quasilinear.Bv *= N;
  lti::StateSpace plant = problem.plant_ss;
  plant.B *= N;
  verify::VerifyOptions o = verify::VerifyOptionsForSpec(problem.spec);
  o.load_steps.clear();
  o.random_inputs = {};
  o.require_unsaturated = false;
  o.keep_trajectories = false;
  if (d.verification) o.duration_s = d.verification->duration_s;
  try {
    return verify::VerifyDesign(plant, quasilinear, d.existence.steps, problem.spec.specs, o);
  } catch (const NumericalError&) {
    return std::nullopt;
  }
}

// The quasilinear prediction of the random runs: the design's loop on the
// nominal linear model, the inputs held as the verification holds them.
std::vector<design::RandomInputPrediction> PredictRandomRuns(const Problem& problem, const design::DesignResult& d) {
  std::vector<design::RandomInputPrediction> out;
  const verify::VerifyOptions vo = verify::VerifyOptionsForSpec(problem.spec);
  if (!vo.random_inputs.any()) return out;
  design::RandomInputOptions o;
  o.sub_steps = vo.simulation.sub_steps;
  o.computation_delay = vo.simulation.computation_delay;
  try {
    for (double level : vo.random_levels)
      out.push_back(
          design::PredictRandomInputs(problem.plant_ss, problem.plant_dc, *d.controller, vo.random_inputs, level, o));
  } catch (const NumericalError&) {
    out.clear();
  }
  return out;
}

// The slowest time constant of the sampled loop and of the reference filter.
double LoopTimeConstant(const design::DesignResult& d) {
  double tau = d.reference_class.bandwidth > 0 ? 1.0 / d.reference_class.bandwidth : 0.0;
  if (d.verification) {
    const double rho = d.verification->sampled_loop.max_pole_modulus;
    if (rho > 0.0 && rho < 1.0) tau = std::max(tau, -d.controller->sample_time / std::log(rho));
  }
  return tau;
}

// The Monte Carlo of the design's random reference class on the loop it
// linearizes: the continuous u = K G_C (r - y) of a tf design, the sampled
// two-degree-of-freedom loop of the others.
void RunMonteCarlo(const Problem& problem, const design::DesignResult& d, double fraction,
                   report::CompileResults& results) {
  try {
    if (d.tf()) {
      lti::TransferFunction controller = *problem.spec.controller.tf;
      controller.num *= d.tf()->K;
      qlc::MonteCarloOptions mo;
      mo.horizon_time_constants = kTfMonteCarloHorizon * fraction;
      if (d.tf()->solutions.empty()) throw NumericalError("no quasilinear solution at the chosen gain");
      results.monte_carlo = qlc::SimulateSaturatedLoop(problem.plant_tf, controller, problem.spec.saturation,
                                                       d.reference_class, std::nullopt, mo);
    } else {
      verify::SampledMonteCarloOptions so;
      so.computation_delay = problem.spec.implementation->computation_delay;
      so.horizon_time_constants *= fraction;
      so.max_samples = static_cast<std::int64_t>(static_cast<double>(so.max_samples) * fraction);
      results.monte_carlo = verify::SimulateSampledSaturatedLoop(problem.plant_ss, *d.controller, d.reference_class,
                                                                 LoopTimeConstant(d), so);
    }
  } catch (const NumericalError& e) {
    results.monte_carlo_note = std::string("not run: ") + e.what();
  }
}

using verify::MakePlantFactory;

// The plant as the controller sees it (with the computation delay's state).
codegen::DiscretePlant ZohPlant(const Problem& problem, double T) {
  const lti::DiscreteStateSpace zoh = design::SampledPlant(problem, T);
  return {zoh.A, zoh.B.col(0), zoh.C.row(0)};
}

// The parsed JSON dumped with sorted keys and no whitespace; the text itself
// when it is not JSON.
std::string CanonicalSpecText(const std::string& text) {
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  return j.is_discarded() ? text : j.dump();
}

PipelineFailure Failure(PipelineStage stage, std::string pointer, std::string code, std::string message,
                        std::string hint) {
  Diagnostic d;
  d.code = std::move(code);
  d.pointer = std::move(pointer);
  d.message = std::move(message);
  d.hint = std::move(hint);
  return {stage, d};
}

// The sample time is too short to compile: the design search's runs need
// more samples than a run may have (a bound on time and memory), or the sampled
// plant loses controllability that the continuous one has (its poles
// exp(p T) crowd at 1 in double arithmetic, or T hits a pathological
// sampling period of a lightly damped pole).
std::optional<PipelineFailure> CheckSampleTime(const Problem& problem) {
  const Spec& spec = problem.spec;
  const double T = spec.implementation->sample_time_s;
  // The longest runs per candidate are the design search's (ten settling
  // times); the final verification's (three) are shorter.
  const long max_samples = verify::VerifyOptions{}.max_samples;
  const double run_s = design::SearchVerifyOptions(problem).duration_s;
  const double samples = run_s / T;
  const bool timed = spec.specs.settling_time_s || spec.specs.rise_time_s;  // else the design says what is missing
  if (timed && samples > static_cast<double>(max_samples)) {
    return Failure(PipelineStage::kSpec, "/implementation/sample_time_s", "sample-time-too-short",
                   fmt::format("the sample time {:g} s is too short for the specs' time scale: each run of the "
                               "design search ({:g} s) would take {:.3g} samples, more than the {} that qlcc "
                               "simulates per run",
                               T, run_s, samples, max_samples),
                   fmt::format("use a sample time of at least {:.3g} s, or a shorter settling time",
                               run_s / static_cast<double>(max_samples)));
  }
  const lti::StateSpace& plant = problem.plant_ss;
  if (plant.order() == 0) return std::nullopt;
  // Only where the sampled model means something: finite, and ||A|| T not
  // so large that exp(A T) is rounding noise (the design reports those).
  if (!plant.A.allFinite() || !plant.B.allFinite()) return std::nullopt;
  const double norm_at = plant.A.lpNorm<Eigen::Infinity>() * T;
  if (!(norm_at < 1e3)) return std::nullopt;
  if (lti::UncontrollableEigenvalues(plant.A, plant.B).size() > 0) return std::nullopt;  // the plant's own
  Eigen::VectorXcd lost;
  try {
    const lti::DiscreteStateSpace zoh = lti::DiscretizeZoh(plant, T);
    if (!zoh.A.allFinite() || !zoh.B.allFinite()) return std::nullopt;
    lost = lti::UncontrollableEigenvalues(zoh.A, zoh.B);
  } catch (const NumericalError&) {
    return std::nullopt;  // the design reports the discretization's failure, where it belongs
  }
  if (lost.size() == 0) return std::nullopt;
  const Eigen::VectorXcd poles = lti::Eigenvalues(plant.A);
  double fastest = 0.0;
  for (Eigen::Index i = 0; i < poles.size(); ++i) fastest = std::max(fastest, std::abs(poles(i)));
  const bool crowded = fastest * T < 1e-6;
  return Failure(
      PipelineStage::kSpec, "/implementation/sample_time_s", "sample-time-uncontrollable",
      fmt::format("the plant sampled every {:g} s is not controllable (its sampled pole at {:.9g}), though the "
                  "continuous plant is: {}",
                  T, lost(0).real(),
                  crowded ? fmt::format("the sample time is so short that every sampled pole exp(p T) is within "
                                        "{:.3g} of 1, where double arithmetic cannot tell them apart",
                                        fastest * T)
                          : std::string("the sample time is a pathological sampling period of a lightly damped "
                                        "pole (T times its frequency is a multiple of pi)")),
      crowded ? "use a longer sample time" : "change the sample time slightly");
}

// What compile needs beyond a valid spec.
std::optional<PipelineFailure> CheckCompilable(const Problem& problem) {
  const Spec& spec = problem.spec;
  if (!spec.implementation) {
    return Failure(PipelineStage::kSpec, "", "compile-needs-implementation",
                   "qlcc compile needs an \"implementation\" block (sample time, numeric type, C prefix)",
                   "add \"implementation\": {\"sample_time_s\": 0.0002, \"numeric\": \"float64\", "
                   "\"prefix\": \"ctl\"}; `qlcc check` and `qlcc analyze` work without it");
  }
  if (const std::string why = codegen::CheckPrefix(spec.implementation->prefix); !why.empty()) {
    return Failure(PipelineStage::kSpec, "/implementation/prefix", "codegen-prefix",
                   fmt::format("prefix '{}' cannot be used: {}", spec.implementation->prefix, why),
                   "use a short C identifier of letters, digits and '_', starting with a letter");
  }
  if (spec.implementation->numeric == Numeric::kFloat32) {
    // Every limit and offset the float C embeds: the deviation limits and,
    // with an operating point, u0, y0 and the absolute limits.
    constexpr double kFloatMax = std::numeric_limits<float>::max();
    const SignalOffsets& o = problem.offsets;
    const bool range = spec.actuator_range.has_value();
    const char* op = spec.plant.kind == PlantSpec::Kind::kNonlinear ? "/plant" : "/plant/operating_point";
    const std::pair<std::string, double> embedded[] = {
        {range ? "/actuator/range/min" : "/actuator/saturation/min", spec.saturation.min},
        {range ? "/actuator/range/max" : "/actuator/saturation/max", spec.saturation.max},
        {range ? "/actuator/range/min" : "/actuator/saturation/min", o.u_min},
        {range ? "/actuator/range/max" : "/actuator/saturation/max", o.u_max},
        {std::string(op) + (spec.plant.kind == PlantSpec::Kind::kNonlinear ? "" : "/u0"), o.u0},
        {std::string(op) + (spec.plant.kind == PlantSpec::Kind::kNonlinear ? "" : "/y0"), o.y0}};
    for (const auto& [pointer, value] : embedded) {
      if (std::abs(value) > kFloatMax) {
        return Failure(
            PipelineStage::kSpec, pointer, "float32-range",
            fmt::format("the limit {:g} is beyond the float32 range (+-{:.6g}) of the emitted C", value, kFloatMax),
            "give the limit in the float range, or use numeric \"float64\"");
      }
    }
  }
  return CheckSampleTime(problem);
}

PipelineFailure ExistenceFailure(const design::StepExistence& ex) {
  return Failure(PipelineStage::kExistence, ex.pointer, "infeasible", "no controller exists: " + ex.reason,
                 !ex.hint.empty()
                     ? ex.hint
                     : fmt::format("the steady state needs an input beyond the actuator limits: keep the steps "
                                   "within ({}, {}) or widen the actuator limits",
                                   Human(ex.largest_negative_step), Human(ex.largest_positive_step)));
}

std::string JoinFailures(const verify::Verification& v) {
  std::string s;
  for (const std::string& f : v.failures) s += (s.empty() ? "" : "; ") + f;
  return s;
}

// What to change when qlcc found no design: first an alternative of qlcc's
// own that meets (another architecture, the boost intent), then its own
// settings, then the specs and the limits.
std::string WhatToChange(const Spec& spec, const design::DesignResult& d) {
  std::vector<std::string> changes;
  for (const design::DesignResult::Alternative& alt : d.alternatives) {
    if (!alt.meets_specs) continue;
    const bool same_architecture = alt.architecture == spec.controller.architecture;
    changes.push_back(fmt::format(
        "qlcc's {} meets every spec in its design verification (settling {} s, peak limit use {}): set {}",
        same_architecture ? fmt::format("\"{}\" intent", IntentKeyword(alt.intent))
                          : fmt::format("\"{}\" architecture", ArchitectureKeyword(alt.architecture)),
        Human(alt.settling_time_s), Human(alt.limit_usage),
        same_architecture ? fmt::format("controller.intent to \"{}\"", IntentKeyword(alt.intent))
                          : fmt::format("controller.architecture to \"{}\"", ArchitectureKeyword(alt.architecture))));
    break;
  }
  if (spec.controller.n_min)
    changes.push_back("remove controller.n_min (a veto on the quasilinear gain beyond what the simulated loop needs)");
  if (!d.limiting_constraint.empty()) changes.push_back("the constraint that binds is " + d.limiting_constraint);
  if (d.limiting_constraint.find("sigma_u") != std::string::npos)
    changes.push_back(
        "a quieter sensor (noise.sigma), a noise bandwidth below the loop's (noise.bandwidth) or a larger "
        "specs.noise.sigma_u lets the loop be faster");
  changes.push_back(
      "relax the specs (a slower settling time, more overshoot) or widen the actuator limits; --force emits the C "
      "anyway");
  std::string hint;
  for (const std::string& c : changes) hint += (hint.empty() ? "" : "; ") + c;
  return hint;
}

// No plant of plant.uncertainty but the nominal one misses in the shipped arithmetic.
bool NominalMissOnly(const report::CompileResults& results) {
  for (const verify::PlantVerification& p : results.shipped_uncertain)
    if (!p.verification.meets_specs) return false;
  return true;
}

PipelineFailure VerificationFailure(const design::DesignResult& d, const std::optional<verify::NonlinearCheck>& nl,
                                    const report::CompileResults& results) {
  std::string why = d.reason;
  if (why.empty() && d.verification) why = JoinFailures(*d.verification);
  if (nl && !nl->meets_specs()) {
    std::string n = nl->error;
    if (n.empty() && nl->verification) n = JoinFailures(*nl->verification);
    why += (why.empty() ? "" : "; ") + std::string("on the nonlinear model: ") + n;
  }
  const std::string arithmetic = codegen::NumericName(results.problem->spec.implementation->numeric);
  if (results.shipped && !results.shipped->meets_specs)
    why += (why.empty() ? "" : "; ") +
           fmt::format("in the emitted {} arithmetic: {}", arithmetic, JoinFailures(*results.shipped));
  for (const verify::PlantVerification& p : results.shipped_uncertain)
    if (!p.verification.meets_specs)
      why += (why.empty() ? "" : "; ") + fmt::format(
                                             "in the emitted {} arithmetic at the plant gain {:.6g} ({} of "
                                             "plant.uncertainty): {}",
                                             arithmetic, p.gain, p.kind, JoinFailures(p.verification));
  if (!results.shipped_error.empty())
    why +=
        (why.empty() ? "" : "; ") + fmt::format("in the emitted {} arithmetic: {}", arithmetic, results.shipped_error);
  // Only the nominal plant has a float64 reference of the shipped runs: a miss
  // on another plant of plant.uncertainty is not called the arithmetic's.
  const bool arithmetic_only = NominalMissOnly(results) && d.feasible && (!nl || nl->meets_specs()) &&
                               results.shipped_reference && results.shipped_reference->meets_specs;
  std::string hint;
  if (arithmetic_only) {
    hint = fmt::format("the float64 update meets every spec and the {} C does not", arithmetic);
    if (results.word_length && !results.word_length->signals.empty()) {
      const codegen::SignalResolution& worst = results.word_length->signals.front();
      hint += fmt::format(
          ": {} lacks resolution (LSB {:.3g} moves y by up to {:.3g}, the spec needs {:.3g}: {} more fraction "
          "bits, a {}-bit word)",
          worst.signal, worst.lsb, worst.y_bound, results.word_length->needed, worst.extra_bits,
          results.word_length->needed_word_bits);
    }
    hint += results.numeric_that_meets.empty()
                ? "; no other numeric type met the specs either"
                : fmt::format("; numeric \"{}\" meets every spec", results.numeric_that_meets);
    hint += "; --force emits the C anyway";
  } else {
    hint = WhatToChange(results.problem->spec, d);
  }
  return Failure(
      PipelineStage::kVerification, arithmetic_only ? "/implementation/numeric" : "/specs", "verification-failed",
      "qlcc found no design that meets every spec (none is proven impossible); the closest misses: " + why, hint);
}

// The verification of the loop the C runs: the emitted arithmetic, over the
// step ladder, the transition between the extremes, a bumpless start at the
// largest step, the hold of every run, the load steps and a random load
// disturbance, on the plant's own simulator (the nonlinear equations when
// given). Same run length as the design's.
verify::VerifyOptions ShippedOptions(const Problem& problem, const design::DesignResult& d) {
  const Spec& spec = problem.spec;
  verify::VerifyOptions o = verify::VerifyOptionsForSpec(spec);
  // On the nonlinear model the effort margin is spent (verify/nonlinear_check.h).
  if (spec.plant.kind == PlantSpec::Kind::kNonlinear) o.effort_margin = 0.0;
  if (d.verification) o.duration_s = d.verification->duration_s;
  const double hi = spec.reference.step_max;
  const double lo = spec.reference.step_min.value_or(-hi);
  o.transition = verify::VerifyOptions::Transition{lo, hi};
  o.bumpless_level = hi;
  o.check_hold = true;
  verify::AddOperatingLevels(spec, false, &o);
  // A random load disturbance: one seeded run, reported (no spec bounds it).
  if (spec.disturbance) {
    o.disturbance = verify::LoadDisturbance{};
    o.disturbance->kind = verify::LoadDisturbance::Kind::kRandom;
    o.disturbance->random = *spec.disturbance;
  }
  return o;
}

// The shipped loop of realization `cg` in `numeric`; throws NumericalError
// when a run diverges.
verify::Verification VerifyRealization(const Problem& problem, const design::DesignResult& d,
                                       const codegen::CodegenResult& cg, Numeric numeric, bool keep_trajectories) {
  const codegen::FixedPointRealization* fixed = cg.fixed_point ? &*cg.fixed_point : nullptr;
  const std::unique_ptr<ControllerImplementation> shipped = codegen::ShippedController(*d.controller, numeric, fixed);
  const DiscreteController coefficients = codegen::ShippedCoefficients(*d.controller, numeric, fixed);
  verify::VerifyOptions o = ShippedOptions(problem, d);
  o.keep_trajectories = keep_trajectories;
  const std::unique_ptr<verify::PlantSimulator> plant = MakePlantFactory(problem)();
  return verify::VerifyDesign(*plant, problem.plant_ss, coefficients, *shipped,
                              verify::StepLadder(problem.spec.reference), problem.spec.specs, o);
}

codegen::CodegenInput MakeCodegenInput(const Problem& problem, const design::DesignResult& d,
                                       const CompileOptions& options, bool forced);

// A loop that misses the specs in its arithmetic where the float64 update
// meets them: for fixed point, which signal lacks resolution; for every
// type, the first wider one whose shipped loop meets every spec.
void DiagnoseArithmetic(const Problem& problem, const design::DesignResult& d, const CompileOptions& options,
                        report::CompileResults& results) {
  const Spec& spec = problem.spec;
  const Numeric numeric = spec.implementation->numeric;
  if (IsFixedPoint(numeric) && results.codegen->fixed_point) {
    const double needed = verify::OutputResolutionNeeded(spec.specs, verify::SmallestStep(spec.reference));
    results.word_length = codegen::DiagnoseWordLength(
        ZohPlant(problem, d.controller->sample_time),
        codegen::ShippedCoefficients(*d.controller, numeric, &*results.codegen->fixed_point),
        *results.codegen->fixed_point, needed);
  }
  std::vector<Numeric> wider = {Numeric::kFloat64};
  if (IsFixedPoint(numeric)) wider.insert(wider.begin(), Numeric::kFloat32);
  if (numeric == Numeric::kQ15) wider.insert(wider.begin(), Numeric::kQ31);
  for (Numeric candidate : wider) {
    Problem alternative = problem;
    alternative.spec.implementation->numeric = candidate;
    const codegen::CodegenResult cg = codegen::RealizeCode(MakeCodegenInput(alternative, d, options, false));
    if (cg.diagnostics.HasErrors()) continue;
    try {
      if (VerifyRealization(alternative, d, cg, candidate, false).meets_specs) {
        results.numeric_that_meets = codegen::NumericName(candidate);
        return;
      }
    } catch (const NumericalError&) {
    }
  }
}

// For a plant that is not asymptotically stable, how large an upset the
// saturated shipped loop recovers from (verify/recovery_limits.h): pulses of
// one sample, ten samples and the loop's time constant, initial deviations.
void MeasureRecovery(const Problem& problem, const design::DesignResult& d, report::CompileResults& results) {
  if (lti::IsHurwitz(problem.plant_ss.A) || !results.codegen) return;
  const Spec& spec = problem.spec;
  const Numeric numeric = spec.implementation->numeric;
  const codegen::FixedPointRealization* fixed = results.codegen->fixed_point ? &*results.codegen->fixed_point : nullptr;
  const std::unique_ptr<ControllerImplementation> shipped = codegen::ShippedController(*d.controller, numeric, fixed);
  const double T = d.controller->sample_time;
  verify::RecoveryOptions o;
  o.pulse_durations_s = {T, 10.0 * T};
  const double tau = LoopTimeConstant(d);
  if (tau > 10.0 * T) o.pulse_durations_s.push_back(std::round(tau / T) * T);
  o.run_s = results.shipped->duration_s;
  o.band = verify::StepMetricsOptions{}.settling_band * spec.reference.step_max;
  o.pulse_scale = spec.saturation.max - spec.saturation.min;
  o.computation_delay = spec.implementation->computation_delay;
  o.deviation_scale = spec.reference.step_max;
  o.input_limits = d.controller->limits;
  results.recovery = verify::MeasureRecoveryLimits(MakePlantFactory(problem), *shipped, T, o);
}

void VerifyShipped(const Problem& problem, const design::DesignResult& d, const CompileOptions& options,
                   report::CompileResults& results) {
  const Numeric numeric = problem.spec.implementation->numeric;
  try {
    results.shipped = VerifyRealization(problem, d, *results.codegen, numeric, true);
  } catch (const NumericalError& e) {
    results.shipped_error = e.what();
  }
  if (results.shipped) MeasureRecovery(problem, d, results);
  // The same arithmetic on every other plant of plant.uncertainty.
  for (const UncertainPlant& p : UncertainPlants(problem)) {
    verify::PlantVerification pv{p.gain, p.kind, {}};
    try {
      pv.verification = VerifyRealization(p.problem, d, *results.codegen, numeric, false);
    } catch (const NumericalError& e) {
      pv.verification.meets_specs = false;
      pv.verification.failures.push_back(e.what());
    }
    results.shipped_uncertain.push_back(std::move(pv));
  }
  if (numeric == Numeric::kFloat64) return;
  // The same verification of the float64 update: the reference beside the
  // shipped loop, and what tells an arithmetic failure from a design's.
  try {
    verify::VerifyOptions o = ShippedOptions(problem, d);
    o.keep_trajectories = false;
    const std::unique_ptr<verify::PlantSimulator> plant = MakePlantFactory(problem)();
    results.shipped_reference = verify::VerifyDesign(*plant, problem.plant_ss, *d.controller,
                                                     verify::StepLadder(problem.spec.reference), problem.spec.specs, o);
  } catch (const NumericalError&) {
  }
  const bool shipped_ok = results.shipped && results.shipped->meets_specs;
  if (!shipped_ok && results.shipped_reference && results.shipped_reference->meets_specs)
    DiagnoseArithmetic(problem, d, options, results);
}

codegen::CodegenInput MakeCodegenInput(const Problem& problem, const design::DesignResult& d,
                                       const CompileOptions& options, bool forced) {
  codegen::CodegenInput input;
  input.controller = *d.controller;
  input.spec = problem.spec;
  input.spec_text = CanonicalSpecText(options.spec_text);
  input.plant = ZohPlant(problem, d.controller->sample_time);
  input.runner = MakeSimulatorLoopRunner(
      MakePlantFactory(problem), d.controller->sample_time,
      codegen::DefaultLoopScenarios(problem.spec.reference, codegen::CodegenOptions{}.loop_steps),
      problem.spec.implementation->computation_delay);
  input.forced = forced;
  return input;
}

// The realization in the numeric type; false (with the failure recorded)
// when code generation refuses it.
bool Realize(const codegen::CodegenInput& input, ProgressSink* progress, CompileRun& run) {
  report::CompileResults& results = run.results;
  Report(progress, "codegen");
  results.codegen = codegen::RealizeCode(input);
  if (!results.codegen->diagnostics.HasErrors()) return true;
  std::string message;
  const Diagnostic* first = nullptr;
  for (const Diagnostic& dg : results.codegen->diagnostics.items()) {
    if (dg.severity != Severity::kError) continue;
    message += (message.empty() ? "" : "; ") + dg.message;
    if (!first) first = &dg;
  }
  if (!results.failure)
    results.failure = Failure(PipelineStage::kCodegen, first->pointer, first->code, message, first->hint);
  run.diagnostics.Append(results.codegen->diagnostics);
  return false;
}

// The software-in-the-loop program's scenario: the shipped verification's
// step runs on the plant it used, sampled at its sub-step. None for a plant
// given as equations (the runs are on the integrated nonlinear model, which
// the program does not carry) or when the shipped loop was not simulated.
std::optional<codegen::SilScenario> SilScenarioOf(const Problem& problem, const report::CompileResults& results) {
  // Nor with a computation delay: the program applies each command at once.
  if (problem.spec.plant.kind == PlantSpec::Kind::kNonlinear || !results.shipped ||
      problem.spec.implementation->computation_delay != 0)
    return std::nullopt;
  const verify::Verification& v = *results.shipped;
  const double T = v.sample_time;
  codegen::SilScenario sil;
  sil.sub_steps = v.sub_steps;
  const lti::DiscreteStateSpace fine = lti::DiscretizeZoh(problem.plant_ss, T / v.sub_steps);
  sil.fine_plant = {fine.A, fine.B.col(0), fine.C.row(0)};
  for (const verify::StepRun& r : v.runs) {
    if (!r.trajectory || r.trajectory->r.empty()) return std::nullopt;
    codegen::SilRun s;
    // The references the run fed the controller (deviations; the rest
    // output of a linear plant is 0).
    s.from = r.trajectory->r.front() - r.trajectory->y0;
    s.to = r.trajectory->r.back() - r.trajectory->y0;
    if (r.kind == verify::StepRun::Kind::kStep) s.from = 0.0;
    s.step = r.step;
    s.first_sample = std::lround(r.step_time_s / T);
    s.samples = static_cast<long>(r.trajectory->t.size());
    sil.runs.push_back(s);
  }
  sil.specs = problem.spec.specs;
  sil.require_unsaturated = v.require_unsaturated;
  const verify::StepMetricsOptions metrics;
  sil.settling_band = metrics.settling_band;
  sil.rise_low = metrics.rise_low;
  sil.rise_high = metrics.rise_high;
  sil.final_window = metrics.final_window;
  return sil;
}

void Emit(const Problem& problem, codegen::CodegenInput input, const CompileOptions& options, bool forced,
          CompileRun& run, ProgressSink* progress) {
  report::CompileResults& results = run.results;
  input.forced = forced;
  input.sil = SilScenarioOf(problem, results);
  codegen::EmitCode(input, *results.codegen);
  results.code_emitted = true;
  results.forced = forced;
  if (options.measure_target_size) {
    Report(progress, "target size");
    results.codegen->target_size =
        codegen::MeasureCortexM4Size(results.codegen->files, problem.spec.implementation->prefix, options.target_size);
  }
}

}  // namespace

int CompileRun::exit_code() const {
  if (results.failure && results.failure->stage == PipelineStage::kSpec) return kCompileInvalid;
  return verified ? kCompileMet : kCompileFailed;
}

CompileRun RunCompilePipeline(const Problem& problem, const CompileOptions& options, ProgressSink* progress) {
  CompileRun run;
  report::CompileResults& results = run.results;
  results.spec_file = options.spec_file;
  results.problem = &problem;
  const Spec& spec = problem.spec;
  if (std::optional<PipelineFailure> f = CheckCompilable(problem)) {
    run.diagnostics.Add(f->diagnostic);
    results.failure = std::move(f);
    return run;
  }
  const bool force = options.force || spec.implementation->force;

  Report(progress, "design");
  results.design = design::DesignController(problem);
  const design::DesignResult& d = *results.design;
  // The design's failures that are about the spec (no step reference, no
  // time spec, a missing controller tf) stop here as the spec's failure.
  if (design::IsSpecFailure(d.failure)) {
    run.diagnostics.Append(d.diagnostics);
    for (const Diagnostic& dg : d.diagnostics.items())
      if (dg.severity == Severity::kError && !results.failure) results.failure = PipelineFailure{PipelineStage::kSpec, dg};
    results.design.reset();
    return run;
  }
  for (const Diagnostic& dg : d.diagnostics.items())
    if (dg.severity != Severity::kError) run.diagnostics.Add(dg);

  if (!d.existence.exists) {
    results.failure = ExistenceFailure(d.existence);
    run.diagnostics.Add(results.failure->diagnostic);
  } else if (!d.controller) {
    Diagnostic failure;
    for (const Diagnostic& dg : d.diagnostics.items())
      if (dg.severity == Severity::kError && failure.message.empty()) failure = dg;
    if (failure.message.empty()) {
      failure.code = "design-failed";
      failure.pointer = "/specs";
      failure.message = "no design was produced";
    }
    if (failure.hint.empty()) failure.hint = WhatToChange(spec, d);
    results.failure = PipelineFailure{PipelineStage::kDesign, failure};
    run.diagnostics.Add(failure);
  } else {
    bool verified = d.feasible;
    Report(progress, "analysis");
    results.predicted = PredictWithGain(problem, d, 1.0);
    if (const std::optional<double> N = QuasilinearGain(d)) {
      results.quasilinear_gain = *N;
      results.quasilinear_predicted = PredictWithGain(problem, d, *N);
    }
    results.random_predictions = PredictRandomRuns(problem, d);
    // The Monte Carlo checks the quasilinear prediction of the design that
    // ships; a design that misses (the closest found, often a slow loop whose
    // time constants would set a long horizon) is not run.
    if (d.feasible)
      RunMonteCarlo(problem, d, options.monte_carlo_fraction, results);
    else
      results.monte_carlo_note = "not run: the design misses the specs";
    if (spec.plant.kind == PlantSpec::Kind::kNonlinear) {
      Report(progress, "nonlinear");
      results.nonlinear = verify::CheckOnNonlinearPlant(problem, *d.controller, d.existence.steps,
                                                        d.existence.exact_tracking_max,
                                                        d.existence.exact_tracking_min);
      if (!results.nonlinear->meets_specs()) verified = false;
    }
    // qlcc's other designs when this one misses (before the baselines, which
    // reuse the PID among them).
    if (!verified && d.feasible && d.alternatives.empty())
      results.design->alternatives = design::DesignAlternatives(problem);
    Report(progress, "baselines");
    results.baselines = design::MeasureBaselines(problem, d);
    results.design_random_load = design::MeasureUnderRandomLoad(problem, *d.controller);
    // A design that failed says so first, whatever code generation does
    // after it under --force.
    if (!verified) {
      results.failure = VerificationFailure(d, results.nonlinear, results);
      run.diagnostics.Add(results.failure->diagnostic);
    }
    // The arithmetic that ships, verified before anything is emitted.
    std::optional<codegen::CodegenInput> input;
    bool realized = false;
    if (verified || force) {
      try {
        input = MakeCodegenInput(problem, d, options, !verified);
        realized = Realize(*input, progress, run);
      } catch (const NumericalError& e) {
        if (!results.failure)
          results.failure =
              Failure(PipelineStage::kCodegen, "/implementation", "codegen-numerical", e.what(), e.hint());
        run.diagnostics.Add(results.failure->diagnostic);
      }
      if (realized) {
        Report(progress, "shipped arithmetic");
        VerifyShipped(problem, d, options, results);
      }
      bool shipped_ok = results.shipped && results.shipped->meets_specs && results.shipped_error.empty();
      for (const verify::PlantVerification& p : results.shipped_uncertain)
        shipped_ok = shipped_ok && p.verification.meets_specs;
      if (verified && !shipped_ok) {
        verified = false;
        const bool arithmetic_only =
            NominalMissOnly(results) && results.shipped_reference && results.shipped_reference->meets_specs;
        if (!arithmetic_only && d.alternatives.empty())
          results.design->alternatives = design::DesignAlternatives(problem);
        if (!results.failure) {
          results.failure = VerificationFailure(d, results.nonlinear, results);
          run.diagnostics.Add(results.failure->diagnostic);
        }
      }
    }
    run.verified = verified;
    // Fail closed: C only for a design verified in its own arithmetic,
    // unless forced.
    if (realized && (verified || force)) Emit(problem, *input, options, !verified, run, progress);
  }

  Report(progress, "report");
  if (results.design && results.design->tf() && results.design->tf()->gain_designed && spec.controller.tf)
    results.tf_loci = design::ComputeTfLoci(problem, *spec.controller.tf, *results.design->tf());
  report::ReportOptions ro;
  // The page report.md's formula links point to, beside it in DIR (and in
  // DIR.failed): embedded in the binary, never read from the source tree.
  ro.theory_page = std::string(report::TheoryPage());
  const report::ReportFiles report_files =
      report::WriteReport(report::BuildReportDocument(results), report::BuildPlotData(results), ro);
  run.files.insert(report_files.begin(), report_files.end());
  if (results.code_emitted)
    for (const auto& [name, text] : results.codegen->files) run.files[name] = text;
  return run;
}

}  // namespace qlcc::driver
