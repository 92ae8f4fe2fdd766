#pragma once
// What `qlcc analyze` prints: the readable summary and the --json object of
// one analysed loop. The numbers come from
// qlc::AnalyzeLoop (a fixed or free-gain controller) or from the design stage
// (servo / ADRC); this file only lays them out, it computes nothing but the
// stochastic-linearization figures the design stage does not report
// (m, asymmetry, residual of its sampled solutions).
//
// JSON layout (keys in this order; infinities as "inf"/"-inf", NaN as null):
//   { "valid": true, "name", "architecture", "loop": {...},
//     "reference_class": { "source": "random"|"step"|"none", "sigma_r", "mean",
//                          "bandwidth", "statement" },
//     <every key of qlc::ToJson(Analysis)>: quasilinear { solutions [{N, mu_u,
//       sigma_u, m, asymmetry, sigma_e, residual, ...}], stability }, saturation,
//       reference, disturbance, dc_gains, trackable_domain, adjoint_bandwidth,
//       root_locus, monte_carlo { figures, samples, seed, ..., options }, notes,
//     "existence": {...}                       (step reference only)
//     "design": {...}                          (servo / adrc only)
//     "diagnostics": [...] }
#include <optional>
#include <ostream>
#include <string>

#include "compiler/cli/json_output.h"
#include "compiler/design/design_controller.h"
#include "compiler/qlc/analysis.h"
#include "compiler/qlc/trackable_domain.h"
#include "compiler/spec/diagnostic.h"
#include "compiler/spec/problem.h"

namespace qlcc::cli {

// The random reference the loop is analysed with, and where it came from.
struct ReferenceClass {
  std::string source;  // "random" (the spec's), "step" (adjoint class), "none" (disturbance only)
  std::optional<RandomSignal> signal;
  std::string statement;  // one sentence for people, e.g. "step 0.001 analysed as ..."
};

struct StepExistenceVerdict {
  double required_max = 0.0, required_min = 0.0, steady_state_error = 0.0;
  qlc::Existence existence;
};

struct AnalyzedLoop {
  const Problem* problem = nullptr;
  ReferenceClass reference_class;
  std::optional<qlc::Analysis> analysis;      // fixed / tf architectures
  std::optional<design::DesignResult> design; // servo / adrc architectures
  std::optional<StepExistenceVerdict> existence;  // step reference
  qlc::MonteCarloOptions monte_carlo_options;
  Diagnostics diagnostics;
};

// The --json object (see the layout above).
OutputJson AnalysisJson(const AnalyzedLoop& loop);
// {"valid": false, "diagnostics": [...]} for a spec that could not be loaded.
OutputJson InvalidSpecJson(const Diagnostics& diagnostics);
OutputJson DiagnosticListJson(const Diagnostics& diagnostics);

// The readable summary; `verbose` adds every root-locus point, the Monte
// Carlo confidence intervals and the solver details.
void PrintAnalysisText(const std::string& path, const AnalyzedLoop& loop, bool verbose,
                       std::ostream& out);

}  // namespace qlcc::cli
