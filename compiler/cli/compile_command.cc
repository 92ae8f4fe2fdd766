// `qlcc compile SPEC -o DIR`: the arguments, the spec read from its file,
// the pipeline (driver::RunCompilePipeline, where every stage lives), the
// output folder and what is printed. Diagnostics are rendered once, on
// stderr. A failed design writes no C and puts its report into DIR.failed/,
// leaving an earlier good DIR untouched; --force (or implementation.force)
// emits the C anyway, its header saying so. An internal error (any other
// exception) exits 3 and writes nothing: every file is written by the last
// step.
#include <filesystem>

#include <fmt/format.h>

#include "compiler/cli/command.h"
#include "compiler/cli/compile_summary.h"
#include "compiler/cli/output_folder.h"
#include "compiler/cli/progress_line.h"
#include "compiler/cli/scratch_folder.h"
#include "compiler/cli/spec_loading.h"
#include "compiler/cli/stage_clock.h"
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
  .qlcc-output              the manifest: the name of every file qlcc wrote
                            here (only a folder it describes is replaced)

DIR is replaced as a whole, atomically, and only on success. When the design
fails (no controller exists, a spec is missed in simulation, the quantized
loop fails), no C is written: the report, with the reason at the top, goes
to DIR.failed/ and an earlier good DIR is left untouched.

options:
  -o, --output DIR  the output folder (created; replaced only if it is empty or
                    an earlier qlcc output: it holds the manifest .qlcc-output
                    and nothing that the manifest does not list)
  --force           emit C even when the design fails verification (also:
                    "implementation": {"force": true}); the first line of every
                    C file says so, and the exit status is still 1
  -q, --quiet       print nothing but errors
  -v, --verbose     also print each stage's time and every simulated check
  -h, --help        this text

exit status: 0 the design meets every spec and DIR was written; 1 the spec is
valid but no controller exists, the design fails verification or the
quantized loop fails (see DIR.failed/report.md); 2 invalid spec, usage or
output folder; 3 internal error, or a failed write (a full disk): nothing
written, an earlier DIR unchanged. On SIGINT, SIGTERM or SIGHUP the
temporary files are removed and DIR is unchanged.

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
      if (i + 1 >= args.size()) return fmt::format("option '{}' needs a folder, e.g. -o out/maglev", TerminalText(s));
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
      return fmt::format("unknown option '{}'", TerminalText(s));
    } else if (a->spec_path.empty()) {
      a->spec_path = s;
    } else {
      return fmt::format("more than one spec given ('{}' and '{}'); compile one spec at a time",
                         TerminalText(a->spec_path), TerminalText(s));
    }
  }
  if (a->spec_path.empty()) return "no spec given";
  if (a->output.empty()) return "no output folder given (-o DIR)";
  if (a->quiet && a->verbose) return "--quiet and --verbose contradict each other";
  return "";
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
  const OutputFolderPaths folders = ResolveOutputFolder(a.output);
  if (!folders.error.empty()) {
    io.err << "qlcc compile: error: " << TerminalText(folders.error) << "\n"
           << "qlcc compile: note: give a folder of its own, e.g. -o out/maglev\n";
    return kExitInvalid;
  }
  const fs::path& dir = folders.dir;
  const fs::path& failed_dir = folders.failed;

  ProgressLine progress("qlcc compile", !a.quiet);
  StageClock clock(a.verbose, progress);

  // Leftovers of a killed run go first (only those whose process is gone).
  for (const std::string& stale : CleanStaleFolders(dir)) {
    if (a.verbose) io.err << "qlcc compile: removed the stale " << TerminalText(stale) << " of a killed run\n";
  }
  for (const fs::path& target : {dir, failed_dir}) {
    std::string why = CheckOutsideOutput(path, target);
    if (!why.empty()) {
      clock.Flush(io.err);
      io.err << fmt::format("qlcc compile: error: will not read the spec {}: {}\n", TerminalText(path),
                            TerminalText(why))
             << "qlcc compile: note: keep the spec outside the output folder, or choose another one with -o\n";
      return kExitInvalid;
    }
    why = CheckReplaceable(target);
    if (!why.empty()) {
      clock.Flush(io.err);
      io.err << fmt::format("qlcc compile: error: will not write {}: {}\n", TerminalText(target.string()),
                            TerminalText(why))
             << "qlcc compile: note: choose another output folder with -o, or remove that one\n";
      return kExitInvalid;
    }
  }
  // The size measurement's temporary files live here, removed on a signal.
  const ScratchFolder scratch;
  if (!scratch.error().empty()) {
    clock.Flush(io.err);
    io.err << fmt::format("qlcc compile: error: cannot make a temporary folder: {}\n", TerminalText(scratch.error()))
           << "qlcc compile: note: set TMPDIR to a writable folder, or unset it to use /tmp\n";
    return kExitInvalid;
  }

  clock.StageStarted("spec");
  const LoadedProblem loaded = LoadProblem(path);
  if (!loaded.problem) {
    clock.Flush(io.err);
    PrintDiagnostics(path, loaded.diagnostics, io.err);
    return loaded.exit_code;
  }
  driver::CompileOptions options;
  options.force = a.force;
  options.spec_file = fs::path(path).filename().string();
  options.spec_text = loaded.text;
  options.target_size.scratch_parent = scratch.path().string();
  options.target_size.spawned = &KillOnSignal;
  options.target_size.reaped = &ForgetProcessGroup;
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
    io.err << "qlcc compile: error: " << TerminalText(written.error) << "\n";
    if (!written.hint.empty()) io.err << "qlcc compile: note: " << TerminalText(written.hint) << "\n";
    return written.path_unusable ? kExitInvalid : kExitInternal;
  }
  const std::string shown = TerminalText(target.string());
  const report::CompileResults& r = run.results;
  if (!run.verified) {
    if (r.code_emitted) {
      io.err << fmt::format("qlcc compile: warning: the design fails verification; C emitted anyway into {}/ "
                            "(forced; the first line of every C file says so)\n",
                            shown);
    } else {
      io.err << fmt::format("qlcc compile: {} failed; no C written. The report is in {}/report.md",
                            r.failure ? report::PipelineStageName(r.failure->stage) : "design", shown);
      if (fs::exists(dir / kManifestName))
        io.err << fmt::format("; the earlier output {}/ is unchanged", TerminalText(dir.string()));
      io.err << "\n";
    }
    if (!a.quiet) PrintMissedSpecs(TerminalText(path), run, a.verbose, io.out);
    return kExitInfeasible;
  }
  if (!a.quiet)
    PrintSuccess(TerminalText(path), run, shown, a.verbose, removed_failed, TerminalText(failed_dir.string()), io.out);
  return kExitOk;
}

const bool kCompileRegistered = RegisterCommand({
    "compile",
    "design, verify and emit C99 plus an audit report into a folder",
    kCompileHelp,
    30,
    &RunCompile,
});

}  // namespace

}  // namespace qlcc::cli
