#pragma once
// The report document of `qlcc compile` (dsl-spec/report.schema.json),
// assembled from each stage's own value and ToJson, and the arrays of the
// plots (report/plot_data.h). Pure: no file is touched here; the report
// stage (report/write_report.h) turns the document into report.json,
// report.md and the SVGs, and completes the verdict and the
// predicted-against-simulated comparison.
//
// Sections and where they come from:
//   spec          the spec as understood (ParseSpec + Lower), with the spec's
//                 file name only (no machine path: the report is byte-identical
//                 wherever it is compiled)
//   plant         Problem: transfer function, poles, zeros, P0, stability
//   existence     qlc/trackable_domain.h through design::CheckStepExistence
//   adjoint_bandwidth, quasilinear, design
//                 design::ToJson (design_controller.h); quasilinear adds the
//                 Monte Carlo of the sampled saturated loop (sampled_monte_carlo.h)
//   design.predicted
//                 the step figures of the same sampled loop WITHOUT the
//                 saturation (N = 1): what the quasilinear-inactive design
//                 claims, set against the simulated saturated loop
//   verification  verify::ToJson of the saturated loop (for a nonlinear plant:
//                 of the nonlinear model, with the linear model's run and the
//                 largest passing steps beside it), plus the peak use of the
//                 limits against the required effort margin
//   quasilinear.root_locus (tf)
//                 the design's termination gain, with the termination and
//                 truncation points and K0 of tf_locus_plots.h, and the
//                 reference class of the tracking-error locus
//   baselines     design::CompareWithSeed, for the seed's maglev plant only
//   codegen       codegen::CodegenResult::ReportJson, files with their sizes
//   failure       the stage that stopped the pipeline and why, when it did
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "compiler/cli/tf_locus_plots.h"
#include "compiler/codegen/generate_code.h"
#include "compiler/design/design_controller.h"
#include "compiler/design/seed_comparison.h"
#include "compiler/qlc/monte_carlo.h"
#include "compiler/report/plot_data.h"
#include "compiler/spec/problem.h"
#include "compiler/verify/largest_passing_step.h"
#include "compiler/verify/verify_design.h"

namespace qlcc::cli {

// Verification on the nonlinear model of a spec's plant.nonlinear.
struct NonlinearCheck {
  std::optional<verify::Verification> verification;  // at the declared steps
  std::string error;                                 // a run that diverged (then no verification)
  std::optional<verify::StepLimits> largest_steps;   // the largest steps that still pass
};

struct PipelineFailure {
  std::string stage;    // one of the schema's: spec, existence, analysis, design, verification, codegen
  std::string message;
  std::string hint;
};

struct CompileRun {
  std::string spec_file;  // as shown in the report: the file name only
  const Problem* problem = nullptr;
  std::optional<design::DesignResult> design;
  std::optional<verify::Verification> predicted;  // the loop without saturation
  std::optional<NonlinearCheck> nonlinear;
  std::optional<qlc::MonteCarloResult> monte_carlo;
  std::string monte_carlo_note;  // why there is none
  std::optional<std::vector<design::ComparisonRow>> baselines;
  // The S-root and tracking-error loci of a `tf` design (tf_locus_plots.h),
  // for the plots and quasilinear.root_locus; also for a failed design, whose
  // locus says why no K works.
  std::optional<TfLocusPlots> tf_loci;
  std::optional<codegen::CodegenResult> codegen;
  bool code_emitted = false;
  bool forced = false;
  std::optional<PipelineFailure> failure;
};

// True for the seed's maglev plant (qlc-theory.md section 8), in metres
// (scale 1) or millimetres (scale 1000): G_P = -3473.12 scale / (s^3 +
// 212.615 s^2 - 980 s - 208362.7), coefficients within 1e-6 relative.
// The seed's baseline controllers are defined for this plant only.
bool IsSeedMaglevPlant(const Problem& problem, double* output_scale);

nlohmann::json SpecEcho(const Spec& spec, const std::string& spec_file);
nlohmann::json AssembleReportDocument(const CompileRun& run);
report::PlotData AssemblePlotData(const CompileRun& run);

}  // namespace qlcc::cli
