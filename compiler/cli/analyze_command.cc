// `qlcc analyze SPEC [--json]`: the quasilinear analysis of the loop the spec
// declares. A thin wrapper: the numbers come from
// qlc::AnalyzeLoop (fixed and free-gain controllers) or from the design stage
// (servo / ADRC, whose sampled loop it analyses itself); this file picks the
// signals from the spec, maps failures to diagnostics and exit codes, and
// shows progress while the Monte Carlo runs.
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <optional>
#include <string>

#include <fmt/format.h>

#include "compiler/cli/analysis_output.h"
#include "compiler/cli/command.h"
#include "compiler/cli/human_number.h"
#include "compiler/cli/json_output.h"
#include "compiler/cli/progress_line.h"
#include "compiler/cli/spec_loading.h"
#include "compiler/design/design_controller.h"
#include "compiler/lti/numerical_error.h"
#include "compiler/qlc/adjoint_bandwidth.h"
#include "compiler/qlc/analysis.h"
#include "compiler/qlc/stochastic_linearization.h"
#include "compiler/qlc/trackable_domain.h"

namespace qlcc::cli {

namespace {

const char* kAnalyzeHelp = R"(usage: qlcc analyze SPEC [--json] [options]

The quasilinear analysis (qlc-theory.md) of the loop the spec declares.

For controller.architecture "fixed" (the loop u = G_C (r - y), v = sat(u),
y = G_P (v + d)) and "tf" (the same with G_C at K = 1, plus the S-root locus
of K G_C), analyze prints
  - every solution (N, mu_u) of the quasilinear gain equations with N in
    (0, 1] on which the loop is stable, with sigma_u, the bias m, the
    asymmetry A, sigma_e and the residual of the equations;
  - the stability of the loop against N and its critical N;
  - the Monte Carlo simulation of the real saturated loop beside the
    prediction, with the relative error of each figure;
  - for a step reference: the adjoint bandwidth Omega_a of the transient
    specs, the random reference class actually analysed (sigma_r = the
    largest step, bandwidth Omega_a), the trackable domain and the existence
    verdict (section 3);
  - for "tf": the S-root locus, its termination gain and truncation point.
For "servo" and "adrc" the controller is designed first (as qlcc compile
does) and the designed sampled loop's quasilinear analysis is printed.

options:
  --json                      one JSON object on stdout (quasilinear.solutions,
                              adjoint_bandwidth, root_locus, monte_carlo,
                              existence, trackable_domain, diagnostics, ...)
  --monte-carlo-horizon T     simulated time after burn-in, in slowest time
                              constants of the loop (default 20000: about 1 %
                              on sigma_u; 2000 is ten times faster, ~3 %)
  --seed S                    seed of the Monte Carlo noise (default 20261212)
  --no-monte-carlo            skip the simulation
  -q, --quiet                 no progress line and no warnings on stderr
  -v, --verbose               every root-locus point, confidence intervals,
                              solver details
  -h, --help                  this text

A progress line is shown on stderr when the analysis takes longer than a
second and stderr is a terminal.

exit status: 0 analysed; 1 the analysis fails or has no meaning (a
controller that leaves the loop unstable for every N, no solution with the
loop stable, a numerical failure, a step no controller can track); 2 invalid
spec or usage.

examples:
  qlcc analyze examples/seed/analysis-reference-sym.json
  qlcc analyze examples/seed/analysis-maglev-loop-shaping.json --json --monte-carlo-horizon 2000
)";

struct AnalyzeFlags {
  std::string path;
  bool json = false;
  bool quiet = false;
  bool verbose = false;
  bool monte_carlo = true;
  qlc::MonteCarloOptions monte_carlo_options;
};

void UsageError(CommandIo& io, const std::string& message) {
  io.err << "qlcc analyze: error: " << message << "\n"
         << "qlcc analyze: note: usage: qlcc analyze SPEC [--json] [options] (see qlcc analyze --help)\n";
}

// Option values as `--name value` or `--name=value`. nullopt after a usage error.
std::optional<AnalyzeFlags> ParseFlags(const std::vector<std::string>& args, CommandIo& io) {
  AnalyzeFlags f;
  for (std::size_t i = 0; i < args.size(); ++i) {
    std::string a = args[i];
    std::optional<std::string> value;
    if (a.rfind("--", 0) == 0 && a.find('=') != std::string::npos) {
      value = a.substr(a.find('=') + 1);
      a = a.substr(0, a.find('='));
    }
    auto take_value = [&]() -> std::optional<std::string> {
      if (value) return value;
      if (i + 1 < args.size()) return args[++i];
      UsageError(io, fmt::format("option '{}' needs a value", TerminalText(a)));
      return std::nullopt;
    };
    if (a == "--json") {
      f.json = true;
    } else if (a == "--quiet" || a == "-q") {
      f.quiet = true;
    } else if (a == "--verbose" || a == "-v") {
      f.verbose = true;
    } else if (a == "--no-monte-carlo") {
      f.monte_carlo = false;
    } else if (a == "--monte-carlo-horizon") {
      const auto v = take_value();
      if (!v) return std::nullopt;
      char* end = nullptr;
      const double t = std::strtod(v->c_str(), &end);
      if (v->empty() || *end != '\0' || !(t > 0.0) || !std::isfinite(t)) {
        UsageError(io, fmt::format("--monte-carlo-horizon wants a positive number of time constants, got '{}'",
                                   TerminalText(*v)));
        return std::nullopt;
      }
      f.monte_carlo_options.horizon_time_constants = t;
    } else if (a == "--seed") {
      const auto v = take_value();
      if (!v) return std::nullopt;
      char* end = nullptr;
      errno = 0;
      const unsigned long long s = std::strtoull(v->c_str(), &end, 10);
      if (v->empty() || (*v)[0] == '-' || *end != '\0' || errno != 0) {
        UsageError(io, fmt::format("--seed wants a non-negative integer, got '{}'", TerminalText(*v)));
        return std::nullopt;
      }
      f.monte_carlo_options.seed = static_cast<std::uint64_t>(s);
    } else if (!a.empty() && a[0] == '-' && a != "-") {
      UsageError(io, fmt::format("unknown option '{}'", TerminalText(args[i])));
      return std::nullopt;
    } else if (f.path.empty()) {
      f.path = a;
    } else {
      UsageError(io, fmt::format("more than one spec given ('{}' and '{}')", TerminalText(f.path), TerminalText(a)));
      return std::nullopt;
    }
  }
  if (f.path.empty()) {
    UsageError(io, "no spec given");
    return std::nullopt;
  }
  return f;
}

// Runs `work` with the shared progress line (progress_line.h: stderr only, a
// terminal only, after a second).
template <class Work>
auto WithProgress(const char* what, bool show, Work work) -> decltype(work()) {
  ProgressLine progress("qlcc analyze", show);
  progress.Stage(what);
  auto result = work();
  progress.Finish();
  return result;
}

// The random reference to analyse: the spec's own, the adjoint class of a
// step reference (sigma_r = the largest step, bandwidth Omega_a of the
// transient specs; qlc-theory.md section 4), or none. nullopt (with a
// diagnostic) when a step reference has no time spec to set Omega_a.
std::optional<ReferenceClass> ChooseReference(const Spec& spec, Diagnostics& ds) {
  ReferenceClass rc;
  switch (spec.reference.kind) {
    case Reference::Kind::kRandom:
      rc.source = "random";
      rc.signal = spec.reference.random;
      rc.statement = fmt::format("random, sigma_r = {:.6g}, mean = {:.6g}, bandwidth = {:.6g} rad/s",
                                 rc.signal->sigma, rc.signal->mean, rc.signal->bandwidth);
      if (spec.specs.any_transient()) {
        ds.Warning("/specs", "unused-specs",
                   "the transient specs describe a step response; with a random reference they are not used",
                   "give a step reference to analyse with the adjoint bandwidth of the specs");
      }
      return rc;
    case Reference::Kind::kNone:
      rc.source = "none";
      rc.statement = "none (regulation at r = 0 against the disturbance)";
      return rc;
    case Reference::Kind::kStep: break;
  }
  const PerformanceSpecs& s = spec.specs;
  if (!s.settling_time_s && !s.rise_time_s) {
    ds.Error("/specs", "no-adjoint-bandwidth",
             "a step reference is analysed with the random reference class of its adjoint bandwidth, which "
             "needs a settling_time_s or a rise_time_s",
             "add specs.settling_time_s (2 %) or specs.rise_time_s (10-90 %), or give a random reference");
    return std::nullopt;
  }
  const qlc::AdjointBandwidth ab = qlc::ComputeAdjointBandwidth(s.overshoot_pct, s.settling_time_s, s.rise_time_s);
  const double step_min = spec.reference.step_min.value_or(-spec.reference.step_max);
  const double step = std::max(spec.reference.step_max, std::abs(step_min));
  RandomSignal r;
  r.sigma = step;
  r.mean = 0.0;
  r.bandwidth = ab.omega_a;
  rc.source = "step";
  rc.signal = r;
  rc.statement = fmt::format(
      "steps {:.6g} .. {:.6g}, analysed as the random reference class sigma_r = {:.6g} (the largest |step|), "
      "bandwidth Omega_a = {:.6g} rad/s (adjoint bandwidth of the specs, qlc-theory.md section 4)",
      step_min, spec.reference.step_max, r.sigma, r.bandwidth);
  return rc;
}

StepExistenceVerdict StepVerdict(const Problem& problem) {
  const Spec& spec = problem.spec;
  StepExistenceVerdict v;
  v.required_max = spec.reference.step_max;
  v.required_min = spec.reference.step_min.value_or(-spec.reference.step_max);
  v.steady_state_error = spec.specs.steady_state_error.value_or(0.0);
  v.existence = qlc::CheckControllerExistence(problem.plant_dc, spec.saturation, v.required_max, v.required_min,
                                              {v.steady_state_error});
  return v;
}

// Diagnostics about an analysis that ran: no solution with the loop stable
// (an error: the prediction has no meaning), a Monte Carlo that could not
// run, a step outside the fixed controller's trackable domain (warnings).
void JudgeAnalysis(const Problem& problem, const qlc::Analysis& a, const AnalyzeFlags& f, Diagnostics& ds) {
  const auto& q = a.quasilinear;
  if (q.solutions.empty()) {
    const bool below_critical = !q.stability.stable_intervals.empty() && q.stability.stable_intervals.front().lower > 0.0;
    std::string message = "no solution of the quasilinear gain equations with the loop stable";
    if (below_critical) {
      message += fmt::format(
          ": the loop is stable only for N > {:.9g} (the critical N) and the saturation would drive N below it, "
          "where the loop is unstable and any candidate solution has no meaning",
          q.stability.stable_intervals.front().lower);
    } else if (!q.note.empty()) {
      message += ": " + q.note;
    }
    ds.Error(problem.spec.reference.kind == Reference::Kind::kNone ? "/disturbance" : "/reference", "no-solution",
             message,
             "the saturation is too heavy for this loop: reduce the reference (or disturbance), widen "
             "the actuator limits, or lower the controller gain");
  }
  if (f.monte_carlo && !a.monte_carlo) {
    for (const std::string& n : a.notes) {
      if (n.rfind("Monte Carlo not run", 0) != 0) continue;
      if (n.find("diverged") != std::string::npos) {
        // Not a failure of the analysis: a finding about the real loop.
        ds.Warning("", "monte-carlo-diverged",
                   "the simulated saturated loop diverged, so the prediction has no stationary counterpart: "
                   "the real loop is unstable under this input even where the quasilinear loop is stable (" +
                       n + ")",
                   "the quasilinear solutions are not confirmed; reduce the reference or disturbance, or widen "
                   "the actuator limits");
      } else {
        ds.Warning("", "monte-carlo", n, "the prediction is not checked by simulation");
      }
    }
  }
  if (problem.spec.reference.kind == Reference::Kind::kStep) {
    const double hi = problem.spec.reference.step_max;
    const double lo = problem.spec.reference.step_min.value_or(-hi);
    if (hi >= a.trackable_domain.max || lo <= a.trackable_domain.min) {
      ds.Warning("/reference/step", "outside-trackable-domain",
                 fmt::format("the steps {} .. {} leave this controller's trackable domain ({}, {}): in steady state "
                             "the actuator would saturate",
                             HumanNumber(lo), HumanNumber(hi), HumanNumber(a.trackable_domain.min),
                             HumanNumber(a.trackable_domain.max)),
                 "a controller with integral action (C0 = inf) has the largest domain, P0 [lo, hi]");
    }
  }
}

// The design stage finds its sampled solutions on a grid refined by
// bisection; a sign change across a discontinuity (a stability boundary of
// the sampled loop) is not a root. The residual of section 1 at the reported
// (mu_u, sigma_u) tells them apart.
void JudgeDesignedLoop(const Problem& problem, const design::DesignResult& d, Diagnostics& ds) {
  if (!d.quasilinear) return;
  const Saturation& sat = problem.spec.saturation;
  for (const design::SampledQuasilinearSolution& s : d.quasilinear->solutions) {
    if (!(std::isfinite(s.sigma_u) && s.sigma_u > 0.0 && std::isfinite(s.mu_u))) continue;
    const double residual = std::abs(s.N - qlc::LinearizeSaturation(sat.min, sat.max, s.mu_u, s.sigma_u).N);
    if (residual <= 1e-6) continue;
    ds.Warning("/controller", "unconverged-solution",
               fmt::format("the design stage's sampled quasilinear solution N = {:.6g} has |N - F_N| = {:.3g}: it "
                           "is not a converged root (a sign change across a stability boundary of the sampled "
                           "loop, or a bracket that did not close)",
                           s.N, residual),
               "treat that solution as a bound, not a prediction; the principal solution is the design's");
  }
}

Diagnostic NumericalDiagnostic(const NumericalError& e, const std::string& pointer) {
  Diagnostic d;
  d.code = "analysis";
  d.pointer = pointer;
  d.message = e.what();
  d.hint = e.hint();
  return d;
}

Diagnostic InfeasibleDiagnostic(const StepExistenceVerdict& v) {
  const bool max_side = v.existence.violated != "min";
  Diagnostic d;
  d.code = "infeasible";
  d.pointer = max_side ? "/reference/step/max" : "/reference/step/min";
  d.message = fmt::format(
      "no controller can track a step of {}: the largest {} step is {} (r0* <= hi P0 / (1 - e_ss*), "
      "qlc-theory.md section 3)",
      HumanNumber(max_side ? v.required_max : v.required_min), max_side ? "positive" : "negative",
      HumanNumber(max_side ? v.existence.max_step : v.existence.min_step));
  d.hint = "the steady state needs an input beyond the actuator limits: reduce the step or widen the actuator limits";
  return d;
}

void Render(const AnalyzeFlags& f, const AnalyzedLoop& loop, CommandIo& io) {
  if (f.quiet) {
    Diagnostics errors;
    for (const Diagnostic& d : loop.diagnostics.items())
      if (d.severity == Severity::kError) errors.Add(d);
    PrintDiagnostics(f.path, errors, io.err);
  } else {
    PrintDiagnostics(f.path, loop.diagnostics, io.err);
  }
  if (f.json) {
    io.out << WriteJson(AnalysisJson(loop));
  } else {
    PrintAnalysisText(f.path, loop, f.verbose, io.out);
  }
}

int RunAnalyze(const std::vector<std::string>& args, CommandIo& io) {
  const std::optional<AnalyzeFlags> flags = ParseFlags(args, io);
  if (!flags) return kExitInvalid;
  const AnalyzeFlags& f = *flags;
  LoadedProblem loaded;
  try {
    loaded = LoadProblem(f.path);
  } catch (const NumericalError& e) {
    io.err << fmt::format("{}: error: {}\n", TerminalText(f.path), e.what());
    if (!e.hint().empty()) io.err << fmt::format("{}: note: {}\n", TerminalText(f.path), e.hint());
    return kExitInfeasible;
  }
  if (!loaded.problem) {
    PrintDiagnostics(f.path, loaded.diagnostics, io.err);
    if (f.json) io.out << WriteJson(InvalidSpecJson(loaded.diagnostics));
    return loaded.exit_code;
  }
  const Problem& problem = *loaded.problem;
  const Spec& spec = problem.spec;
  AnalyzedLoop loop;
  loop.problem = &problem;
  loop.diagnostics = loaded.diagnostics;
  loop.monte_carlo_options = f.monte_carlo_options;
  bool failed = false;
  bool design_explained = false;

  const std::optional<ReferenceClass> rc = ChooseReference(spec, loop.diagnostics);
  // The quasilinear analysis is of random signals; the load steps are
  // simulated by `qlcc compile`, which judges specs.disturbance.
  for (const LoadStep& load : spec.load_steps)
    loop.diagnostics.Warning(load.pointer, "load-step-not-analysed",
                             "the quasilinear analysis takes the random signals only: this load step is verified "
                             "by qlcc compile, not here",
                             "run qlcc compile for its peak deviation and recovery");
  if (spec.noise)
    loop.diagnostics.Warning("/noise", "noise-not-analysed",
                             "the continuous-time analysis here does not take the sensor noise: qlcc compile "
                             "predicts and simulates it on the sampled loop",
                             "run qlcc compile for the predicted and simulated sigma_u and N under the noise");
  if (spec.reference.kind == Reference::Kind::kStep) loop.existence = StepVerdict(problem);
  if (!rc) {
    loop.reference_class.source = "step";
    loop.reference_class.statement = "a step reference without a time spec: no reference class";
    Render(f, loop, io);
    return kExitInfeasible;
  }
  loop.reference_class = *rc;

  try {
    if (spec.controller.architecture == Architecture::kFixed || spec.controller.architecture == Architecture::kTf) {
      qlc::AnalysisOptions options;
      options.free_gain = spec.controller.architecture == Architecture::kTf;
      options.monte_carlo = f.monte_carlo;
      options.monte_carlo_options = f.monte_carlo_options;
      const std::optional<PerformanceSpecs> step_specs =
          rc->source == "step" ? std::optional<PerformanceSpecs>(spec.specs) : std::nullopt;
      loop.analysis = WithProgress(f.monte_carlo ? "Monte Carlo of the saturated loop" : "analysing",
                                   !f.quiet, [&] {
                                     return qlc::AnalyzeLoop(problem.plant_tf, *spec.controller.tf,
                                                             spec.saturation, rc->signal, spec.disturbance,
                                                             step_specs, options);
                                   });
      JudgeAnalysis(problem, *loop.analysis, f, loop.diagnostics);
    } else {
      loop.design = WithProgress("designing the controller", !f.quiet,
                                 [&] { return design::DesignController(problem); });
      loop.diagnostics.Append(loop.design->diagnostics);
      // The design stage's own errors (e.g. its existence check) say why it stopped.
      design_explained = loop.design->diagnostics.HasErrors();
      JudgeDesignedLoop(problem, *loop.design, loop.diagnostics);
      if (!loop.design->quasilinear && !design_explained) {
        loop.diagnostics.Error("/controller", "no-design",
                               "the design stage produced no loop to analyse" +
                                   (loop.design->reason.empty() ? std::string() : ": " + loop.design->reason),
                               "run qlcc check for the existence verdict, or qlcc compile for the full report");
      }
    }
  } catch (const NumericalError& e) {
    // What the engine throws is about the loop: the controller (unstable for
    // every N, improper) or the plant (not strictly proper).
    const std::string what = e.what();
    loop.diagnostics.Add(NumericalDiagnostic(
        e, what.find("unstable for every N") != std::string::npos ? "/controller/tf" : ""));
    loop.analysis.reset();
    loop.design.reset();
    failed = true;
  }
  if (loop.existence && !loop.existence->existence.exists && !design_explained)
    loop.diagnostics.Add(InfeasibleDiagnostic(*loop.existence));
  if (!failed) failed = loop.diagnostics.HasErrors();
  if (!failed && !loop.analysis && !loop.design) failed = true;
  Render(f, loop, io);
  return failed ? kExitInfeasible : kExitOk;
}

const bool kAnalyzeRegistered = RegisterCommand({
    "analyze",
    "quasilinear analysis of the loop: solutions, stability in N, Monte Carlo, loci",
    kAnalyzeHelp,
    20,
    &RunAnalyze,
});

}  // namespace

}  // namespace qlcc::cli
