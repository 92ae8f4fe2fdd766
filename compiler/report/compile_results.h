#pragma once
// The typed results of one `qlcc compile`, as the pipeline (driver/) produces
// them and the report (report_document.h) shows them: every stage's own
// value, nothing rendered yet. Defined here, where they are read, so that the
// report depends only on earlier stages.
#include <optional>
#include <string>
#include <vector>

#include "compiler/codegen/generate_code.h"
#include "compiler/codegen/word_length_diagnosis.h"
#include "compiler/design/baselines.h"
#include "compiler/design/design_controller.h"
#include "compiler/design/random_input_gain.h"
#include "compiler/design/tf_loci.h"
#include "compiler/qlc/monte_carlo.h"
#include "compiler/spec/diagnostic.h"
#include "compiler/spec/problem.h"
#include "compiler/verify/nonlinear_check.h"
#include "compiler/verify/recovery_limits.h"
#include "compiler/verify/verify_design.h"

namespace qlcc::report {

// The stage that stopped a compile (report.json failure.stage).
enum class PipelineStage { kSpec, kExistence, kDesign, kVerification, kCodegen };
// "spec", "existence", "design", "verification", "codegen".
const char* PipelineStageName(PipelineStage stage);

struct PipelineFailure {
  PipelineStage stage = PipelineStage::kDesign;
  Diagnostic diagnostic;  // pointer, code, message and hint of the failure
};

// report.json verdict.kind: the spec is met by the emitted design; a bound
// proves that no controller exists (qlc-theory.md section 3); or qlcc's
// design found none that meets every spec (the best one is reported).
enum class VerdictKind { kMet, kProvenInfeasible, kNotFound };
// "met", "proven_infeasible", "not_found".
const char* VerdictKindName(VerdictKind kind);

struct CompileResults {
  std::string spec_file;  // as the report shows it: the file name only
  const Problem* problem = nullptr;
  std::optional<design::DesignResult> design;
  // The verified loop with the saturation removed: the linear prediction the
  // simulated saturated loop is set against.
  std::optional<verify::Verification> predicted;
  // The same loop with the saturation replaced by its equivalent gain
  // v = N u, N = quasilinear_gain of the design's quasilinear solution for
  // its reference class: the quasilinear prediction of the step runs.
  std::optional<verify::Verification> quasilinear_predicted;
  double quasilinear_gain = 1.0;
  std::optional<verify::NonlinearCheck> nonlinear;
  std::optional<qlc::MonteCarloResult> monte_carlo;
  std::string monte_carlo_note;  // why there is none
  // With sensor noise or a random load: the quasilinear prediction of the
  // design's loop at each level of the random runs
  // (design/random_input_gain.h), set against the shipped loop's runs.
  std::vector<design::RandomInputPrediction> random_predictions;
  std::optional<std::vector<design::BaselineRow>> baselines;
  // The design's float64 update in the baselines' comparison under the
  // random load (design/random_load_comparison.h), beside their rows.
  std::optional<design::RandomLoadRun> design_random_load;
  // The S-root and tracking-error loci of a `tf` design, also of a failed one
  // (its locus says why no K works).
  std::optional<design::TfLoci> tf_loci;
  std::optional<codegen::CodegenResult> codegen;
  // The loop the C runs: its arithmetic, the step ladder, the transition,
  // the bumpless start, the holds (driver's VerifyShipped); or why it could
  // not be simulated to the end.
  std::optional<verify::Verification> shipped;
  std::string shipped_error;
  // With plant.uncertainty: the shipped loop on each other plant of the gain
  // range (the same runs, no trajectories).
  std::vector<verify::PlantVerification> shipped_uncertain;
  // The same verification of the float64 update, when the C is not float64.
  std::optional<verify::Verification> shipped_reference;
  // A fixed-point loop that failed where the float64 update passes: the
  // signal that lacks resolution, and the first wider type that meets.
  std::optional<codegen::WordLengthDiagnosis> word_length;
  // For a plant that is not asymptotically stable: the upsets the shipped
  // loop recovers from.
  std::optional<verify::RecoveryLimits> recovery;
  std::string numeric_that_meets;
  bool code_emitted = false;
  bool forced = false;
  std::optional<PipelineFailure> failure;

  // The verification the verdict reads: the shipped loop's when it ran,
  // else on the nonlinear model when the plant is given by equations and
  // that run exists, else the linear one.
  const verify::Verification* verdict_verification() const;
  bool meets_specs() const;
  VerdictKind verdict_kind() const;
};

}  // namespace qlcc::report
