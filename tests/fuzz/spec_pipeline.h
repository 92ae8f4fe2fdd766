#pragma once
// The pipeline a spec's bytes go through under the fuzzer: parse and
// validate, lower, analyze (existence, trackable domain, the quasilinear gain
// equations of a fixed controller), and the whole compile as qlcc compile
// runs it (driver::RunCompilePipeline: design, verification, code, report). Shared by the libFuzzer target
// (spec_fuzzer.cc) and by the regression replay run by ctest
// (replay_corpus.cc), so a crash the fuzzer found stays a test.
//
// What counts as a bug (the harness aborts, the fuzzer reports a crash):
//  - any exception other than qlcc::NumericalError escaping a stage (the CLI
//    turns those into exit 3, "internal error");
//  - a failed stage that returns no diagnostic, or a value with errors;
//  - a sanitizer report or a failed assertion inside a stage.
// A NumericalError is a legitimate outcome (the CLI's exit 1).
//
// Bounds, so that one input is bounded in time without hiding a crash: the
// compile (a design search over simulated loops) runs only for plants of
// order <= max_design_order, and the Monte Carlo runs (analysis and compile)
// are short. Every stage still sees every input that reaches it.
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace qlcc::fuzz {

struct SpecPipelineOptions {
  int max_design_order = 12;        // plant order above which design is skipped
  int max_analysis_order = 40;      // plant order above which AnalyzeLoop is skipped
  double monte_carlo_horizon = 50;  // time constants (the CLI's default is 20000)
  double monte_carlo_burn_in = 5;   // time constants
  double monte_carlo_step_fraction = 0.02;  // of the fastest time constant
  double monte_carlo_fraction = 0.02;       // of the compile's Monte Carlo run
  bool design = true;
  // The tf and fixed architectures' design simulates the loop on a grid of
  // gains: seconds in Release, minutes in the instrumented fuzzer build.
  // The fuzzer skips it (their seeds are replayed by ctest instead).
  bool design_tf = true;
};

// Which stages the input reached (for the replay's summary).
struct SpecPipelineOutcome {
  bool parsed = false;
  bool lowered = false;
  bool analyzed = false;
  bool designed = false;
  bool numerical_error = false;
};

// Aborts (after printing what broke) on a bug; returns normally otherwise.
SpecPipelineOutcome RunSpecPipeline(std::string_view bytes, const SpecPipelineOptions& options = {});

}  // namespace qlcc::fuzz
