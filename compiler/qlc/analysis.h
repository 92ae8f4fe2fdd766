#pragma once
// The analysis of `qlcc analyze`: everything the quasilinear theory says
// about one loop (plant, controller, saturation, random reference and/or
// disturbance, optional step specs), with the Monte Carlo simulation of the
// real saturated loop beside the prediction (qlc-theory.md section 9).
//
//  - quasilinear: every solution of the gain equations (quasilinear_gain.h)
//    and the stability of the loop against N;
//  - adjoint_bandwidth: from the step specs, when given (adjoint_bandwidth.h);
//  - root_locus: when the controller has a free gain (options.free_gain) and
//    there is a reference (root_locus.h);
//  - trackable_domain: (1/C0 + P0) [lo, hi] (trackable_domain.h);
//  - monte_carlo: SimulateSaturatedLoop (monte_carlo.h), with the relative
//    error of the prediction at each solution.
// Throws what SolveQuasilinearGain throws; a failed Monte Carlo run (e.g. an
// unstable linear loop) is recorded as a note, not thrown.
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "compiler/lti/transfer_function.h"
#include "compiler/qlc/adjoint_bandwidth.h"
#include "compiler/qlc/monte_carlo.h"
#include "compiler/qlc/quasilinear_gain.h"
#include "compiler/qlc/root_locus.h"
#include "compiler/qlc/trackable_domain.h"
#include "compiler/spec/spec.h"

namespace qlcc::qlc {

struct AnalysisOptions {
  QuasilinearGainOptions gain;
  AdjointBandwidthOptions adjoint_bandwidth;
  bool free_gain = false;  // the controller is K G_C with K to choose: compute the S-root locus
  RootLocusOptions root_locus;
  bool monte_carlo = true;  // simulate the saturated loop
  MonteCarloOptions monte_carlo_options;
};

struct PredictionError {
  double sigma_u = 0.0, mu_u = 0.0, sigma_e = 0.0, N = 0.0;  // (simulated - predicted) / |predicted|
};

struct Analysis {
  Saturation saturation;
  std::optional<RandomSignal> reference, disturbance;
  lti::DcGain plant_dc, controller_dc;
  QuasilinearGainResult quasilinear;
  std::optional<AdjointBandwidth> adjoint_bandwidth;
  std::optional<RootLocus> root_locus;
  TrackableDomain trackable_domain;
  std::optional<MonteCarloResult> monte_carlo;
  std::vector<PredictionError> monte_carlo_errors;  // one per quasilinear solution
  std::vector<std::string> notes;
};

Analysis AnalyzeLoop(const lti::TransferFunction& plant, const lti::TransferFunction& controller,
                     const Saturation& saturation, const std::optional<RandomSignal>& reference,
                     const std::optional<RandomSignal>& disturbance,
                     const std::optional<PerformanceSpecs>& step_specs, const AnalysisOptions& options = {});

// Doubles as JSON numbers (nlohmann prints the shortest round-trip form);
// +-inf as the strings "inf" / "-inf", NaN as null.
nlohmann::json ToJson(const Analysis& analysis);

}  // namespace qlcc::qlc
