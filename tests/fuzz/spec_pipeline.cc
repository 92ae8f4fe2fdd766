#include "tests/fuzz/spec_pipeline.h"

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "compiler/design/design_controller.h"
#include "compiler/driver/compile_pipeline.h"
#include "compiler/lti/numerical_error.h"
#include "compiler/qlc/analysis.h"
#include "compiler/qlc/trackable_domain.h"
#include "compiler/spec/parse_spec.h"
#include "compiler/spec/problem.h"

namespace qlcc::fuzz {

namespace {

[[noreturn]] void Bug(const char* stage, const std::string& what) {
  std::fprintf(stderr, "qlcc fuzz: bug in %s: %s\n", stage, what.c_str());
  std::fflush(stderr);
  std::abort();
}

// Runs one stage; a NumericalError is an answer, anything else escaping is a bug.
template <typename F>
bool Stage(const char* stage, SpecPipelineOutcome& outcome, F&& f) {
  try {
    f();
    return true;
  } catch (const NumericalError& e) {
    if (std::string(e.what()).empty()) Bug(stage, "NumericalError without a message");
    outcome.numerical_error = true;
    return false;
  } catch (const std::exception& e) {
    Bug(stage, std::string("uncaught exception: ") + e.what());
  } catch (...) {
    Bug(stage, "uncaught non-standard exception");
  }
}

}  // namespace

SpecPipelineOutcome RunSpecPipeline(std::string_view bytes, const SpecPipelineOptions& options) {
  SpecPipelineOutcome outcome;
  const std::string text(bytes);

  ParseResult parsed;
  Stage("parse", outcome, [&] { parsed = ParseSpec(text); });
  if (!parsed.spec) {
    if (!parsed.diagnostics.HasErrors()) Bug("parse", "no spec and no error diagnostic");
    return outcome;
  }
  if (parsed.diagnostics.HasErrors()) Bug("parse", "a spec returned together with errors");
  outcome.parsed = true;

  LowerResult lowered;
  if (!Stage("lower", outcome, [&] { lowered = Lower(*parsed.spec); })) return outcome;
  if (!lowered.problem) {
    if (!lowered.diagnostics.HasErrors()) Bug("lower", "no problem and no error diagnostic");
    return outcome;
  }
  outcome.lowered = true;
  const Problem& problem = *lowered.problem;
  const Spec& spec = problem.spec;
  const int order = static_cast<int>(problem.plant_tf.den.size()) - 1;
  if (order < 0) Bug("lower", "plant transfer function with an empty denominator");

  // analyze: what `qlcc check` and `qlcc analyze` compute.
  Stage("analyze", outcome, [&] {
    const lti::DcGain integral{true, 1.0, 0};
    qlc::ComputeTrackableDomain(problem.plant_dc, integral, spec.saturation);
    design::CheckStepExistence(problem);
    const std::optional<RandomSignal> reference =
        spec.reference.kind == Reference::Kind::kRandom ? std::optional(spec.reference.random)
                                                        : std::nullopt;
    if (spec.controller.architecture == Architecture::kFixed && spec.controller.tf &&
        (reference || spec.disturbance) && order <= options.max_analysis_order) {
      qlc::AnalysisOptions analysis_options;
      analysis_options.monte_carlo_options.horizon_time_constants = options.monte_carlo_horizon;
      analysis_options.monte_carlo_options.burn_in_time_constants = options.monte_carlo_burn_in;
      analysis_options.monte_carlo_options.step_fraction = options.monte_carlo_step_fraction;
      analysis_options.monte_carlo_options.batches = 5;
      const std::optional<PerformanceSpecs> step_specs =
          spec.specs.any_transient() ? std::optional(spec.specs) : std::nullopt;
      const qlc::Analysis analysis =
          qlc::AnalyzeLoop(problem.plant_tf, *spec.controller.tf, spec.saturation, reference,
                           spec.disturbance, step_specs, analysis_options);
      qlc::ToJson(analysis).dump();
      outcome.analyzed = true;
    }
  });

  const bool tf_architecture = spec.controller.architecture == Architecture::kTf ||
                               spec.controller.architecture == Architecture::kFixed;
  if (options.design && order <= options.max_design_order && (options.design_tf || !tf_architecture)) {
    Stage("compile", outcome, [&] {
      driver::CompileOptions co;
      co.spec_file = "fuzz.json";
      co.spec_text = text;
      co.measure_target_size = false;
      co.monte_carlo_fraction = options.monte_carlo_fraction;
      const driver::CompileRun run = driver::RunCompilePipeline(problem, co);
      const int code = run.exit_code();
      const report::CompileResults& r = run.results;
      if (code == driver::kCompileMet && (!run.verified || r.failure)) Bug("compile", "met without a verified design");
      if (code != driver::kCompileMet && !r.failure) Bug("compile", "failed without a failure");
      if (r.failure && r.failure->diagnostic.message.empty()) Bug("compile", "a failure without a message");
      if (r.code_emitted && (!r.codegen || r.codegen->files.empty())) Bug("compile", "emitted without C files");
      if (code == driver::kCompileInvalid) {
        if (!run.files.empty()) Bug("compile", "a spec failure that writes files");
        return;
      }
      const auto report = run.files.find("report.json");
      if (report == run.files.end()) Bug("compile", "no report.json");
      if (nlohmann::json::parse(report->second, nullptr, false).is_discarded())
        Bug("compile", "report.json is not JSON");
      if (run.files.find("report.md") == run.files.end()) Bug("compile", "no report.md");
      outcome.designed = true;
    });
  }
  return outcome;
}

}  // namespace qlcc::fuzz
