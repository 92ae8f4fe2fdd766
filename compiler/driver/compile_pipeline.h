#pragma once
// `qlcc compile` as one function with no I/O: a lowered problem in, the
// typed results of every stage and the files of the output folder out
// (in memory; the command line writes them). The command line, the tests,
// the fuzzer and the benchmarks all call this; nobody re-implements it.
//
//   spec checks      what compile needs beyond a valid spec (an implementation
//                    block, a usable C prefix)                     -> stage spec
//   existence        qlc-theory.md section 3 (design::CheckStepExistence)
//                                                                  -> stage existence
//   design           design::DesignController, the architecture's search and
//                    the verification of the saturated sampled loop
//                                                                  -> stage design
//   beside it        the prediction (the same loop without the saturation),
//                    the Monte Carlo of the random reference class, the
//                    nonlinear model when the plant is given by equations,
//                    the spec's baselines, the loci of a tf design
//   verdict          every spec met in simulation (and on the nonlinear
//                    model)                                        -> stage verification
//   codegen          the C in the spec's numeric type, its quantized loop
//                    re-verified on the verification's plant simulator; the
//                    Cortex-M4 sizes when the cross compiler is there
//                                                                  -> stage codegen
//   report           report.json, report.md, SVG plots, the theory page
//
// A failed stage stops the pipeline with a typed failure (the exit code
// follows from its stage: 2 for the spec, 1 for every other) and no C is
// emitted for a design that failed, unless forced; the report is still
// written, for the folder DIR.failed.
#include <map>
#include <optional>
#include <string>
#include <string_view>

#include "compiler/codegen/target_size.h"
#include "compiler/report/compile_results.h"
#include "compiler/spec/diagnostic.h"
#include "compiler/spec/problem.h"

namespace qlcc::driver {

struct CompileOptions {
  // Emit C even when the design fails verification (--force, or the spec's
  // implementation.force); the first line of every C file says so.
  bool force = false;
  // The spec's file name as the report shows it (no machine path, so the
  // report is byte-identical wherever it is compiled).
  std::string spec_file;
  // The spec's text as read: its canonical form (the parsed JSON with sorted
  // keys and no whitespace) is hashed (FNV-1a 64) into the banner of every
  // emitted file, so the hash follows the content, not the layout.
  std::string spec_text;
  // Compile the emitted C with arm-none-eabi-gcc for the report's Cortex-M4
  // sizes (not measured when the compiler is missing, or when false).
  bool measure_target_size = true;
  codegen::TargetSizeOptions target_size;  // the tools, their time limit
  // The fraction of the Monte Carlo runs' length to simulate (1: the
  // report's; the fuzzer shortens them). Shorter runs give wider confidence
  // intervals, reported as such; the verdict does not read them.
  double monte_carlo_fraction = 1.0;
};

// Told when each stage begins ("design", "analysis", "nonlinear",
// "baselines", "codegen", "target size", "report"), e.g. for a progress line.
class ProgressSink {
 public:
  virtual ~ProgressSink() = default;
  virtual void StageStarted(std::string_view stage) = 0;
};

// Process exit codes of a compile (the command line's contract).
inline constexpr int kCompileMet = 0;
inline constexpr int kCompileFailed = 1;
inline constexpr int kCompileInvalid = 2;

struct CompileRun {
  report::CompileResults results;
  // Every diagnostic to show, errors and warnings, in the order found.
  Diagnostics diagnostics;
  // The design met every spec (also on the nonlinear model) and its C was
  // emitted.
  bool verified = false;
  // File name -> content: the report, and the C when it was emitted. They go
  // into DIR when verified or forced, else into DIR.failed.
  std::map<std::string, std::string> files;
  bool to_output_folder() const { return verified || results.code_emitted; }
  // 0 met, 1 infeasible or failed, 2 the spec cannot be compiled as written.
  int exit_code() const;
};

// `problem` is a lowered spec (ParseSpec, Lower). Throws only for internal
// errors (a bug); numerical failures of the stages are failures in the run.
CompileRun RunCompilePipeline(const Problem& problem, const CompileOptions& options,
                              ProgressSink* progress = nullptr);

}  // namespace qlcc::driver
