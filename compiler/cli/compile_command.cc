// `qlcc compile SPEC -o DIR`: the whole pipeline, as a straight line
// (architecture.md, "Pipeline"; style.md, "wabt and Halide"):
//
//   parse + validate + lower        exit 2 with every diagnostic
//   existence                       exit 1: the verdict and the largest trackable step
//   design (+ its verification)     design::DesignController
//   analysis beside the design      the loop without saturation (the prediction),
//                                   Monte Carlo of the random reference class,
//                                   the nonlinear model when the spec has one,
//                                   the seed's baselines for the seed's maglev
//   codegen                         C99 with the quantized loop re-verified on the
//                                   verification's own plant simulator
//   report                          report.json, report.md, SVG plots
//   write                           DIR replaced atomically (output_folder.h)
//
// Diagnostics are collected and rendered once, on stderr. A failed design
// writes no C and puts its report into DIR.failed/, leaving an earlier good
// DIR untouched; --force (or implementation.force) emits the C anyway, its
// header saying so. An internal error (any other exception) exits 3 and
// writes nothing: every file is written by the last step.
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "compiler/cli/command.h"
#include "compiler/cli/output_folder.h"
#include "compiler/cli/progress_line.h"
#include "compiler/cli/report_assembly.h"
#include "compiler/cli/sampled_monte_carlo.h"
#include "compiler/cli/simulator_loop_runner.h"
#include "compiler/cli/spec_loading.h"
#include "compiler/codegen/generate_code.h"
#include "compiler/design/design_controller.h"
#include "compiler/design/seed_comparison.h"
#include "compiler/lti/discretize.h"
#include "compiler/lti/numerical_error.h"
#include "compiler/qlc/monte_carlo.h"
#include "compiler/report/theory_page.h"
#include "compiler/report/write_report.h"
#include "compiler/spec/nonlinear_plant.h"
#include "compiler/verify/largest_passing_step.h"
#include "compiler/verify/nonlinear_plant_simulator.h"
#include "compiler/verify/verify_design.h"

namespace qlcc::cli {

namespace {

namespace fs = std::filesystem;

const char* kCompileHelp = R"(usage: qlcc compile SPEC -o DIR [--force] [--quiet | --verbose]

Design a controller for the spec SPEC, verify it by simulating the saturated
loop, and write standalone C99 and an audit report into the folder DIR.

The pipeline: validate the spec; check that a controller can exist (the
steady-state input of every declared step inside the actuator limits,
qlc-theory.md section 3); design the servo or ADRC controller by quasilinear
control; simulate the saturated sampled loop (and the nonlinear model, when
the plant is given by equations) against every spec; emit the C in the
spec's numeric type (fixed point re-verified in closed loop); write the report.

DIR receives, on success:
  <prefix>.h, <prefix>.c    the controller (init/step/reset on a caller-owned state)
  qlcc_fixed.h              the fixed-point runtime (numeric q15, q31)
  CMakeLists.txt, README.md the library target, the API and the scaling
  codegen-model.json        what the C was rendered from
  report.json, report.md    every number the design relied on, predicted
                            against simulated (schema dsl-spec/report.schema.json)
  qlc-theory.md             the theory page report.md's formula links point to
  *.svg                     step response, control effort, histogram of u;
                            for a tf design the S-root and tracking-error loci

DIR is replaced as a whole, atomically, and only on success. When the design
fails (no controller exists, a spec is missed in simulation, the quantized
loop fails), no C is written: the report, with the reason at the top, goes
to DIR.failed/ and an earlier good DIR is left untouched.

options:
  -o, --output DIR  the output folder (created; replaced only if it is empty or
                    an earlier qlcc output, i.e. holds report.json)
  --force           emit C even when the design fails verification (also:
                    "implementation": {"force": true}); the first line of every
                    C file says so, and the exit status is still 1
  -q, --quiet       print nothing but errors
  -v, --verbose     also print each stage's time and every simulated check
  -h, --help        this text

exit status: 0 the design meets every spec and DIR was written; 1 the spec is
valid but no controller exists, the design fails verification or the
quantized loop fails (see DIR.failed/report.md); 2 invalid spec, usage or
output folder; 3 internal error (nothing written).

examples:
  qlcc compile examples/maglev/maglev.json -o out/maglev
  qlcc compile examples/maglev/maglev-seed.json -o out/seed    # exit 1: out/seed.failed/
)";

struct CompileArgs {
  std::string spec_path;
  std::string output;
  bool force = false;
  bool quiet = false;
  bool verbose = false;
};

// Returns "" or the usage error.
std::string ParseArgs(const std::vector<std::string>& args, CompileArgs* a) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& s = args[i];
    if (s == "-o" || s == "--output") {
      if (i + 1 >= args.size()) return fmt::format("option '{}' needs a folder, e.g. -o out/maglev", s);
      if (!a->output.empty()) return "more than one output folder given";
      a->output = args[++i];
    } else if (s.rfind("--output=", 0) == 0) {
      if (!a->output.empty()) return "more than one output folder given";
      a->output = s.substr(9);
    } else if (s.size() > 2 && s.rfind("-o", 0) == 0 && s[2] != '-') {
      if (!a->output.empty()) return "more than one output folder given";
      a->output = s.substr(2);
    } else if (s == "--force") {
      a->force = true;
    } else if (s == "-q" || s == "--quiet") {
      a->quiet = true;
    } else if (s == "-v" || s == "--verbose") {
      a->verbose = true;
    } else if (!s.empty() && s[0] == '-' && s != "-") {
      return fmt::format("unknown option '{}'", s);
    } else if (a->spec_path.empty()) {
      a->spec_path = s;
    } else {
      return fmt::format("more than one spec given ('{}' and '{}'); compile one spec at a time", a->spec_path, s);
    }
  }
  if (a->spec_path.empty()) return "no spec given";
  if (a->output.empty()) return "no output folder given (-o DIR)";
  if (a->quiet && a->verbose) return "--quiet and --verbose contradict each other";
  return "";
}

const char* ArchitectureLabel(Architecture a) {
  switch (a) {
    case Architecture::kServo: return "servo";
    case Architecture::kAdrc: return "ADRC";
    case Architecture::kTf: return "tf (gain by the S-root locus)";
    case Architecture::kFixed: return "fixed-controller";
  }
  return "servo";
}

std::string Human(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (std::isnan(v)) return "nan";
  return fmt::format("{:.6g}", v);
}

// The spec's bytes as canonical JSON (sorted keys, no whitespace): the hash
// in the generated files' banner depends on the content, not the layout.
std::string CanonicalSpecText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  const nlohmann::json j = nlohmann::json::parse(text.str(), nullptr, /*allow_exceptions=*/false);
  return j.is_discarded() ? text.str() : j.dump();
}

class StageClock {
 public:
  StageClock(bool verbose, std::ostream& err, ProgressLine& progress)
      : verbose_(verbose), err_(err), progress_(progress) {}
  void Start(const std::string& stage) {
    Stop();
    stage_ = stage;
    start_ = std::chrono::steady_clock::now();
    progress_.Stage(stage);
  }
  void Stop() {
    if (!stage_.empty() && verbose_) {
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
      lines_ += fmt::format("qlcc compile: {:<13} {:.3f} s\n", stage_, s);
    }
    stage_.clear();
  }
  // Printed after the progress line is gone.
  void Flush() {
    Stop();
    err_ << lines_;
    lines_.clear();
  }

 private:
  bool verbose_;
  std::ostream& err_;
  ProgressLine& progress_;
  std::string stage_, lines_;
  std::chrono::steady_clock::time_point start_;
};

// The loop of a verified controller with the saturation removed: its step
// figures are the linear model's prediction.
std::optional<verify::Verification> PredictUnsaturated(const Problem& problem,
                                                       const design::DesignResult& d) {
  design::DiscreteController linear = *d.controller;
  linear.limits.min = -std::numeric_limits<double>::infinity();
  linear.limits.max = std::numeric_limits<double>::infinity();
  verify::VerifyOptions o = verify::VerifyOptionsForController(problem.spec.controller);
  o.require_unsaturated = false;
  o.keep_trajectories = false;
  if (d.verification) o.duration_s = d.verification->duration_s;
  try {
    return verify::VerifyDesign(problem.plant_ss, linear, d.existence.steps, problem.spec.specs, o);
  } catch (const NumericalError&) {
    return std::nullopt;
  }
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

// Verification on the nonlinear equations, and the largest steps that still pass.
NonlinearCheck CheckNonlinear(const Problem& problem, const design::DesignResult& d) {
  NonlinearCheck nl;
  const LinearizationResult lin = LinearizeNonlinearPlant(*problem.spec.plant.nonlinear);
  if (!lin.linearization) {
    nl.error = "the nonlinear plant could not be linearized again";
    return nl;
  }
  const Linearization& model = *lin.linearization;
  // The effort margin is the design's reserve for model error (it is chosen
  // on the linear model); on the nonlinear model, the truth the margin
  // protects against, the verdict asks for u inside the limits (margin 0)
  // and every spec.
  verify::VerifyOptions options = verify::VerifyOptionsForController(problem.spec.controller);
  options.effort_margin = 0.0;
  try {
    verify::NonlinearPlantSimulator sim(model);
    nl.verification =
        verify::VerifyDesign(sim, problem.plant_ss, *d.controller, d.existence.steps, problem.spec.specs, options);
  } catch (const NumericalError& e) {
    nl.error = e.what();
  }
  // Bisection on each sign up to the trackable domain (at most 10 x the
  // declared step: beyond, the linear analysis says nothing useful).
  verify::VerifyOptions fast = options;
  fast.keep_trajectories = false;
  const auto passes = [&](double step) {
    verify::NonlinearPlantSimulator sim(model);
    return verify::VerifyDesign(sim, problem.plant_ss, *d.controller, {step}, problem.spec.specs, fast)
        .meets_specs;
  };
  const double declared = problem.spec.reference.step_max;
  const double hi = std::min(d.existence.largest_positive_step, 10.0 * declared);
  const double lo = std::max(d.existence.largest_negative_step,
                             -10.0 * std::abs(problem.spec.reference.step_min.value_or(-declared)));
  if (hi > 0.0 && lo < 0.0 && std::isfinite(hi) && std::isfinite(lo)) {
    nl.largest_steps = verify::FindStepLimits(passes, hi, lo, {.tolerance = 0.02, .max_evaluations = 12});
  }
  return nl;
}

codegen::DiscretePlant ZohPlant(const Problem& problem, double T) {
  const lti::DiscreteStateSpace zoh = lti::DiscretizeZoh(problem.plant_ss, T);
  return {zoh.A, zoh.B.col(0), zoh.C.row(0)};
}

PlantFactory MakePlantFactory(const Problem& problem) {
  if (problem.spec.plant.kind == PlantSpec::Kind::kNonlinear) {
    const LinearizationResult lin = LinearizeNonlinearPlant(*problem.spec.plant.nonlinear);
    if (lin.linearization) {
      auto model = std::make_shared<Linearization>(*lin.linearization);
      return [model] { return std::make_unique<verify::NonlinearPlantSimulator>(*model); };
    }
  }
  const lti::StateSpace plant = problem.plant_ss;
  return [plant] { return std::make_unique<verify::LinearPlantSimulator>(plant); };
}

// One line per verified step for the summary.
void PrintVerification(const verify::Verification& v, const Spec& spec, bool verbose, std::ostream& out) {
  for (const verify::StepRun& r : v.runs) {
    out << fmt::format("  step {:+g}: overshoot {} %, settling {} s, rise {} s, steady-state error {}, "
                       "u in [{}, {}] (limit usage {}){}\n",
                       r.step, Human(r.response.overshoot_pct), Human(r.response.settling_time_s),
                       Human(r.response.rise_time_s), Human(r.response.steady_state_error), Human(r.effort.min_u),
                       Human(r.effort.max_u), Human(r.effort.limit_usage),
                       r.meets_specs ? "" : "  -- misses a spec");
    if (verbose) {
      for (const verify::SpecCheck& c : r.checks)
        out << fmt::format("    {:<20} {:>12} vs limit {:<12} {}\n", c.metric, Human(c.value), Human(c.limit),
                           c.pass ? "met" : "MISSED");
    }
  }
  (void)spec;
}

std::string FileList(const OutputFiles& files) {
  std::string s;
  for (const auto& [name, text] : files) s += (s.empty() ? "" : " ") + name;
  return s;
}

int RunCompile(const std::vector<std::string>& args, CommandIo& io) {
  CompileArgs a;
  if (const std::string usage = ParseArgs(args, &a); !usage.empty()) {
    io.err << "qlcc compile: error: " << usage << "\n"
           << "qlcc compile: note: usage: qlcc compile SPEC -o DIR, e.g. qlcc compile "
              "examples/maglev/maglev.json -o out/maglev (see qlcc compile --help)\n";
    return kExitInvalid;
  }
  const std::string& path = a.spec_path;
  const fs::path dir = fs::path(a.output).lexically_normal();
  const fs::path failed_dir = dir.parent_path() / (dir.filename().string() + ".failed");

  ProgressLine progress("qlcc compile", !a.quiet);
  StageClock clock(a.verbose, io.err, progress);
  auto finish = [&] {
    progress.Finish();
    clock.Flush();
  };

  // Leftovers of a killed run go first (only those whose process is gone).
  for (const std::string& stale : CleanStaleFolders(dir)) {
    if (a.verbose) io.err << "qlcc compile: removed the stale " << stale << " of a killed run\n";
  }
  for (const fs::path& target : {dir, failed_dir}) {
    if (const std::string why = CheckReplaceable(target); !why.empty()) {
      finish();
      io.err << fmt::format("qlcc compile: error: will not write {}: {}\n", target.string(), why)
             << "qlcc compile: note: choose another output folder with -o, or remove that one\n";
      return kExitInvalid;
    }
  }

  // Parse, validate, lower.
  clock.Start("spec");
  LoadedProblem loaded = LoadProblem(path);
  if (!loaded.problem) {
    finish();
    PrintDiagnostics(path, loaded.diagnostics, io.err);
    return loaded.exit_code;
  }
  const Problem& problem = *loaded.problem;
  const Spec& spec = problem.spec;
  Diagnostics diagnostics = loaded.diagnostics;
  // What compile needs beyond a valid spec.
  if (!spec.implementation) {
    diagnostics.Error("", "compile-needs-implementation",
                      "qlcc compile needs an \"implementation\" block (sample time, numeric type, C prefix)",
                      "add \"implementation\": {\"sample_time_s\": 0.0002, \"numeric\": \"float64\", "
                      "\"prefix\": \"ctl\"}; `qlcc check` and `qlcc analyze` work without it");
  } else if (const std::string why = codegen::CheckPrefix(spec.implementation->prefix); !why.empty()) {
    diagnostics.Error("/implementation/prefix", "codegen-prefix",
                      fmt::format("prefix '{}' cannot be used: {}", spec.implementation->prefix, why),
                      "use a short C identifier of letters, digits and '_', starting with a letter");
  }
  if (diagnostics.HasErrors()) {
    finish();
    PrintDiagnostics(path, diagnostics, io.err);
    return kExitInvalid;
  }
  const bool force = a.force || spec.implementation->force;

  CompileRun run;
  run.spec_file = fs::path(path).filename().string();
  run.problem = &problem;

  // Existence, design and its verification.
  clock.Start("design");
  run.design = design::DesignController(problem);
  design::DesignResult& d = *run.design;
  // Errors of the design that are about the spec (a missing sample time or
  // time spec, an architecture not implemented) are usage errors: exit 2.
  for (const Diagnostic& dg : d.diagnostics.items()) {
    if (dg.severity == Severity::kError &&
        (dg.code == "design-needs-steps" || dg.code == "missing" || dg.code == "not-implemented")) {
      finish();
      diagnostics.Append(d.diagnostics);
      PrintDiagnostics(path, diagnostics, io.err);
      return kExitInvalid;
    }
  }
  for (const Diagnostic& dg : d.diagnostics.items())
    if (dg.severity != Severity::kError) diagnostics.Add(dg);

  bool verified = false;
  if (!d.existence.exists) {
    run.failure = PipelineFailure{
        "existence",
        fmt::format("no controller can track the declared steps: {}", d.existence.reason),
        fmt::format("the steady state needs an input beyond the actuator limits: keep the steps within "
                    "({}, {}) or widen actuator.saturation",
                    Human(d.existence.largest_negative_step), Human(d.existence.largest_positive_step))};
    Diagnostic dg;
    dg.code = "infeasible";
    dg.pointer = "/reference/step";
    dg.message = fmt::format("no controller exists: largest trackable step {} (= hi P0 = {} x {}), most "
                             "negative {} (qlc-theory.md section 3)",
                             Human(d.existence.largest_positive_step), Human(spec.saturation.max),
                             Human(d.existence.plant_dc_gain), Human(d.existence.largest_negative_step));
    // With a steady-state error allowance the verdict's bound is wider than
    // the exact-tracking step: say both, so the figure is not understated.
    if (d.existence.existence_bound && spec.specs.steady_state_error)
      dg.message += fmt::format("; with the steady-state error allowance e_ss* = {} a controller exists up to "
                                "r0* <= hi P0 / (1 - e_ss*) = {}",
                                Human(*spec.specs.steady_state_error), Human(*d.existence.existence_bound));
    dg.hint = run.failure->hint;
    diagnostics.Add(dg);
  } else if (!d.controller) {
    run.failure = PipelineFailure{"design", d.reason.empty() ? "no design was produced" : d.reason,
                                  "relax the specs (a slower settling time) or widen the actuator limits"};
    for (const Diagnostic& dg : d.diagnostics.items())
      if (dg.severity == Severity::kError) diagnostics.Add(dg);
  } else {
    verified = d.feasible;
    // The analysis beside the design: prediction, Monte Carlo, nonlinear model.
    clock.Start("analysis");
    run.predicted = PredictUnsaturated(problem, d);
    try {
      if (d.tf) {
        // The loop the tf analysis predicts: u = K G_C (r - y), continuous.
        lti::TransferFunction controller = *spec.controller.tf;
        controller.num *= d.tf->K;
        qlc::MonteCarloOptions mo;
        mo.horizon_time_constants = 2000.0;  // bounded: seconds, not minutes
        if (d.tf->solutions.empty()) throw NumericalError("no quasilinear solution at the chosen gain");
        run.monte_carlo = qlc::SimulateSaturatedLoop(problem.plant_tf, controller, spec.saturation,
                                                     d.reference_class, std::nullopt, mo);
      } else {
        run.monte_carlo = SimulateSampledSaturatedLoop(problem.plant_ss, *d.controller, d.reference_class,
                                                       LoopTimeConstant(d));
      }
    } catch (const NumericalError& e) {
      run.monte_carlo_note = std::string("not run: ") + e.what();
    }
    if (spec.plant.kind == PlantSpec::Kind::kNonlinear) {
      clock.Start("nonlinear");
      run.nonlinear = CheckNonlinear(problem, d);
      if (!run.nonlinear->verification || !run.nonlinear->verification->meets_specs) verified = false;
    }
    double scale = 1.0;
    if (verified && IsSeedMaglevPlant(problem, &scale)) {
      clock.Start("baselines");
      design::SeedComparisonOptions so;
      so.gain_scale = scale == 1000.0 ? 1e-3 : 1.0;
      so.seed_b0 = scale == 1000.0 ? 1000.0 : 1.0;
      try {
        run.baselines = design::CompareWithSeed(problem, so);
      } catch (const NumericalError&) {
        // The comparison is context, not part of the verdict.
      }
    }
    if (!verified) {
      std::string why = d.reason;
      if (why.empty() && d.verification && !d.verification->failures.empty()) {
        for (const std::string& f : d.verification->failures) why += (why.empty() ? "" : "; ") + f;
      }
      if (run.nonlinear && (!run.nonlinear->verification || !run.nonlinear->verification->meets_specs)) {
        std::string nl = run.nonlinear->error;
        if (nl.empty() && run.nonlinear->verification)
          for (const std::string& f : run.nonlinear->verification->failures) nl += (nl.empty() ? "" : "; ") + f;
        why += (why.empty() ? "" : "; ") + std::string("on the nonlinear model: ") + nl;
      }
      run.failure = PipelineFailure{"verification",
                                    "the simulated saturated loop misses the specs: " + why,
                                    "relax the specs (a slower settling time, more overshoot) or widen the "
                                    "actuator limits; --force emits the C anyway"};
      diagnostics.Error("/specs", "verification-failed", run.failure->message, run.failure->hint);
    }
    // Code generation (fail closed: only a verified design, unless forced).
    if (verified || force) {
      clock.Start("codegen");
      codegen::CodegenInput input;
      input.controller = *d.controller;
      input.spec = spec;
      input.spec_text = CanonicalSpecText(path);
      input.plant = ZohPlant(problem, d.controller->sample_time);
      input.runner = MakeSimulatorLoopRunner(MakePlantFactory(problem), d.controller->sample_time,
                                             codegen::DefaultLoopScenarios(spec.reference, codegen::CodegenOptions{}.loop_steps));
      input.forced = !verified;
      run.forced = !verified;
      run.codegen = codegen::GenerateCode(input);
      if (run.codegen->diagnostics.HasErrors()) {
        std::string message;
        std::string hint;
        for (const Diagnostic& dg : run.codegen->diagnostics.items()) {
          if (dg.severity != Severity::kError) continue;
          message += (message.empty() ? "" : "; ") + dg.message;
          if (hint.empty()) hint = dg.hint;
        }
        if (!run.failure) run.failure = PipelineFailure{"codegen", message, hint};
        diagnostics.Append(run.codegen->diagnostics);
        verified = false;
        run.forced = false;
      } else {
        run.code_emitted = true;
        // The report's Cortex-M4 sizes: the emitted C compiled by
        // arm-none-eabi-gcc when it is on PATH ("not measured" otherwise).
        clock.Start("target size");
        run.codegen->target_size = codegen::MeasureCortexM4Size(run.codegen->files, spec.implementation->prefix);
      }
    }
  }

  // The report. A `tf` design (also a failed one) gets its S-root and
  // tracking-error loci drawn.
  clock.Start("report");
  if (run.design && run.design->tf && run.design->tf->gain_designed && spec.controller.tf)
    run.tf_loci = BuildTfLocusPlots(problem, *spec.controller.tf, *run.design->tf);
  report::ReportOptions ro;
  // The page report.md's formula links point to, beside it in DIR (and in
  // DIR.failed): embedded in the binary, never read from the source tree.
  ro.theory_page = std::string(report::TheoryPage());
  const report::ReportFiles report_files =
      report::WriteReport(AssembleReportDocument(run), AssemblePlotData(run), ro);
  OutputFiles files(report_files.begin(), report_files.end());
  if (run.code_emitted)
    for (const auto& [name, text] : run.codegen->files) files[name] = text;

  clock.Start("write");
  const bool to_dir = verified || run.code_emitted;  // success, or forced C
  const fs::path target = to_dir ? dir : failed_dir;
  const FolderWrite written = ReplaceFolder(target, files);
  bool removed_failed = false;
  if (written.ok && verified) removed_failed = RemoveOutputFolder(failed_dir);
  finish();

  PrintDiagnostics(path, diagnostics, io.err);
  if (!written.ok) {
    io.err << "qlcc compile: error: " << written.error << "\n";
    if (!written.hint.empty()) io.err << "qlcc compile: note: " << written.hint << "\n";
    return kExitInvalid;
  }
  const std::string shown = target.string();
  if (!verified) {
    if (run.code_emitted) {
      io.err << fmt::format("qlcc compile: warning: the design fails verification; C emitted anyway into {}/ "
                            "(forced; the first line of every C file says so)\n",
                            shown);
    } else {
      io.err << fmt::format("qlcc compile: {} failed; no C written. The report is in {}/report.md",
                            run.failure ? run.failure->stage : std::string("design"), shown);
      if (fs::exists(dir / "report.json")) io.err << fmt::format("; the earlier output {}/ is unchanged", dir.string());
      io.err << "\n";
    }
    if (!a.quiet && d.verification) {
      io.out << fmt::format("{}: {} design does not meet the specs (simulated saturated loop):\n", path,
                            ArchitectureLabel(spec.controller.architecture));
      PrintVerification(run.nonlinear && run.nonlinear->verification ? *run.nonlinear->verification : *d.verification,
                        spec, a.verbose, io.out);
    }
    return kExitInfeasible;
  }
  if (!a.quiet) {
    const verify::Verification& v =
        run.nonlinear && run.nonlinear->verification ? *run.nonlinear->verification : *d.verification;
    io.out << fmt::format("{}: {} design meets every spec in simulation of the saturated loop{}\n", path,
                          ArchitectureLabel(spec.controller.architecture),
                          run.nonlinear ? " (nonlinear model)" : "");
    PrintVerification(v, spec, a.verbose, io.out);
    double usage = 0.0;
    for (const auto& r : v.runs) usage = std::max(usage, r.effort.limit_usage);
    if (run.nonlinear) {
      io.out << fmt::format("  peak use of the limits {} on the nonlinear model (inside the limits required; "
                            "the design kept the effort margin {} on the linear model)\n",
                            Human(usage), Human(spec.controller.effort_margin));
    } else {
      io.out << fmt::format("  peak use of the limits {} (effort margin {} required, {} left)\n", Human(usage),
                            Human(spec.controller.effort_margin), Human(1.0 - usage));
    }
    if (run.nonlinear && run.nonlinear->largest_steps) {
      io.out << fmt::format("  nonlinear model: largest passing steps {} and {}\n",
                            Human(run.nonlinear->largest_steps->positive.largest_passing),
                            Human(run.nonlinear->largest_steps->negative.largest_passing));
    }
    const codegen::CodegenResult& c = *run.codegen;
    io.out << fmt::format("  C: {}, state {} bytes{}\n", c.view_model.value("numeric", std::string()), c.state_bytes,
                          c.loop ? fmt::format(", quantized loop re-verified (worst |u - u_float64| = {})",
                                               Human(c.loop->worst_u_deviation))
                                 : std::string());
    io.out << fmt::format("wrote {}/: {}\n", shown, FileList(files));
    if (removed_failed) io.out << fmt::format("removed the outdated {}/\n", failed_dir.string());
  }
  return kExitOk;
}

const bool kRegistered = RegisterCommand({
    "compile",
    "design, verify and emit C99 plus an audit report into a folder",
    kCompileHelp,
    30,
    &RunCompile,
});

}  // namespace

}  // namespace qlcc::cli
