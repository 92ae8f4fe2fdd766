// `qlcc compile SPEC -o DIR`: the arguments, the spec read from its file,
// the pipeline (driver::RunCompilePipeline, where every stage lives), the
// output folder and what is printed. Diagnostics are rendered once, on
// stderr. A failed design writes no C and puts its report into DIR.failed/,
// leaving an earlier good DIR untouched; --force (or implementation.force)
// emits the C anyway, its header saying so. An internal error (any other
// exception) exits 3 and writes nothing: every file is written by the last
// step.
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string_view>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "compiler/cli/command.h"
#include "compiler/cli/output_folder.h"
#include "compiler/cli/progress_line.h"
#include "compiler/cli/spec_loading.h"
#include "compiler/codegen/manifest.h"
#include "compiler/driver/compile_pipeline.h"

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

// The pipeline's stages on the progress line, and their times for --verbose.
class StageClock final : public driver::ProgressSink {
 public:
  StageClock(bool verbose, ProgressLine& progress) : verbose_(verbose), progress_(progress) {}
  void StageStarted(std::string_view stage) override {
    Stop();
    stage_ = stage;
    start_ = std::chrono::steady_clock::now();
    progress_.Stage(stage_);
  }
  void Stop() {
    if (!stage_.empty() && verbose_) {
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
      lines_ += fmt::format("qlcc compile: {:<13} {:.3f} s\n", stage_, s);
    }
    stage_.clear();
  }
  // Printed after the progress line is gone.
  void Flush(std::ostream& err) {
    Stop();
    progress_.Finish();
    err << lines_;
    lines_.clear();
  }

 private:
  bool verbose_;
  ProgressLine& progress_;
  std::string stage_, lines_;
  std::chrono::steady_clock::time_point start_;
};

// One line per verified step for the summary.
void PrintVerification(const verify::Verification& v, bool verbose, std::ostream& out) {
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
}

void PrintSuccess(const std::string& path, const driver::CompileRun& run, const std::string& shown, bool verbose,
                  bool removed_failed, const std::string& failed_dir, std::ostream& out) {
  const report::CompileResults& r = run.results;
  const Spec& spec = r.problem->spec;
  const verify::Verification& v = *r.verdict_verification();
  out << fmt::format("{}: {} design meets every spec in simulation of the saturated loop{}\n", path,
                     ArchitectureLabel(spec.controller.architecture), r.nonlinear ? " (nonlinear model)" : "");
  PrintVerification(v, verbose, out);
  double usage = 0.0;
  for (const auto& s : v.runs) usage = std::max(usage, s.effort.limit_usage);
  if (r.nonlinear) {
    out << fmt::format("  peak use of the limits {} on the nonlinear model (inside the limits required; "
                       "the design kept the effort margin {} on the linear model)\n",
                       Human(usage), Human(spec.controller.effort_margin));
  } else {
    out << fmt::format("  peak use of the limits {} (effort margin {} required, {} left)\n", Human(usage),
                       Human(spec.controller.effort_margin), Human(1.0 - usage));
  }
  if (r.nonlinear && r.nonlinear->largest_steps) {
    out << fmt::format("  nonlinear model: largest passing steps {} and {}\n",
                       Human(r.nonlinear->largest_steps->positive.largest_passing),
                       Human(r.nonlinear->largest_steps->negative.largest_passing));
  }
  const codegen::CodegenResult& c = *r.codegen;
  out << fmt::format("  C: {}, state {} bytes{}\n", codegen::NumericName(spec.implementation->numeric), c.state_bytes,
                     c.loop ? fmt::format(", quantized loop re-verified (worst |u - u_float64| = {})",
                                          Human(c.loop->worst_u_deviation))
                            : std::string());
  std::string files;
  for (const auto& [name, text] : run.files) files += (files.empty() ? "" : " ") + name;
  out << fmt::format("wrote {}/: {}\n", shown, files);
  if (removed_failed) out << fmt::format("removed the outdated {}/\n", failed_dir);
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
  StageClock clock(a.verbose, progress);

  // Leftovers of a killed run go first (only those whose process is gone).
  for (const std::string& stale : CleanStaleFolders(dir)) {
    if (a.verbose) io.err << "qlcc compile: removed the stale " << stale << " of a killed run\n";
  }
  for (const fs::path& target : {dir, failed_dir}) {
    if (const std::string why = CheckReplaceable(target); !why.empty()) {
      clock.Flush(io.err);
      io.err << fmt::format("qlcc compile: error: will not write {}: {}\n", target.string(), why)
             << "qlcc compile: note: choose another output folder with -o, or remove that one\n";
      return kExitInvalid;
    }
  }

  clock.StageStarted("spec");
  LoadedProblem loaded = LoadProblem(path);
  if (!loaded.problem) {
    clock.Flush(io.err);
    PrintDiagnostics(path, loaded.diagnostics, io.err);
    return loaded.exit_code;
  }
  driver::CompileOptions options;
  options.force = a.force;
  options.spec_file = fs::path(path).filename().string();
  options.spec_text = CanonicalSpecText(path);
  const driver::CompileRun run = driver::RunCompilePipeline(*loaded.problem, options, &clock);
  Diagnostics diagnostics = loaded.diagnostics;
  diagnostics.Append(run.diagnostics);
  if (run.exit_code() == driver::kCompileInvalid) {
    clock.Flush(io.err);
    PrintDiagnostics(path, diagnostics, io.err);
    return kExitInvalid;
  }

  clock.StageStarted("write");
  const fs::path target = run.to_output_folder() ? dir : failed_dir;
  const FolderWrite written = ReplaceFolder(target, run.files);
  const bool removed_failed = written.ok && run.verified && RemoveOutputFolder(failed_dir);
  clock.Flush(io.err);

  PrintDiagnostics(path, diagnostics, io.err);
  if (!written.ok) {
    io.err << "qlcc compile: error: " << written.error << "\n";
    if (!written.hint.empty()) io.err << "qlcc compile: note: " << written.hint << "\n";
    return kExitInvalid;
  }
  const std::string shown = target.string();
  const report::CompileResults& r = run.results;
  if (!run.verified) {
    if (r.code_emitted) {
      io.err << fmt::format("qlcc compile: warning: the design fails verification; C emitted anyway into {}/ "
                            "(forced; the first line of every C file says so)\n",
                            shown);
    } else {
      io.err << fmt::format("qlcc compile: {} failed; no C written. The report is in {}/report.md",
                            r.failure ? report::PipelineStageName(r.failure->stage) : "design", shown);
      if (fs::exists(dir / "report.json")) io.err << fmt::format("; the earlier output {}/ is unchanged", dir.string());
      io.err << "\n";
    }
    if (!a.quiet && r.design && r.design->verification) {
      io.out << fmt::format("{}: {} design does not meet the specs (simulated saturated loop):\n", path,
                            ArchitectureLabel(r.problem->spec.controller.architecture));
      PrintVerification(*r.verdict_verification(), a.verbose, io.out);
    }
    return kExitInfeasible;
  }
  if (!a.quiet) PrintSuccess(path, run, shown, a.verbose, removed_failed, failed_dir.string(), io.out);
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
