#include "tests/fuzz/spec_pipeline.h"

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <optional>
#include <string>

#include "compiler/design/design_controller.h"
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
    Stage("design", outcome, [&] {
      const design::DesignResult result = design::DesignController(problem);
      if (result.feasible && !result.controller) Bug("design", "feasible without a controller");
      if (!result.feasible && result.reason.empty() && !result.diagnostics.HasErrors()) {
        Bug("design", "infeasible without a reason");
      }
      design::ToJson(result).dump();
      outcome.designed = true;
    });
  }
  return outcome;
}

}  // namespace qlcc::fuzz
