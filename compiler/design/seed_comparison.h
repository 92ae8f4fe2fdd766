#pragma once
// The honest comparison of the seed's tables 6.1 / 6.2, every row measured by
// the same simulation (compiler/verify: the saturated sampled loop, both step
// signs, worst case reported):
//
//   "seed loop shaping": G_C = -1.086e5 (s + 1.705)(s + 5.15) / (s (s + 7821))
//       (metres; `gain_scale` 1e-3 for a plant in mm), discretized by TUSTIN
//       (the usual emulation of a continuous controller; ZOH of a proper
//       controller would add half a sample of delay), u = G_C (r - y), no
//       anti-windup (as in the seed).
//   "seed ADRC, b0 = 1": the saturation-unaware linear design: linear ADRC
//       with the seed's b0 = 1 (per metre; `seed_b0` = 1000 for mm) instead of
//       the plant's high-frequency gain, wc = the specs' wn, wo = 5 wc, chosen
//       without looking at the effort (the seed's choice; it shows what the
//       wrong b0 does: the seed reports an effort of 6e5).
//   "qlcc servo", "qlcc ADRC": DesignController on the problem.
// A loop that diverges is reported with stable = false and the figures null.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "compiler/spec/problem.h"

namespace qlcc::design {

struct ComparisonRow {
  std::string name;
  std::string note;      // discretization, why it fails, ...
  bool stable = true;
  double overshoot_pct = 0.0, settling_time_s = 0.0, rise_time_s = 0.0;
  double steady_state_error = 0.0, max_abs_u = 0.0, saturated_fraction = 0.0;
  bool meets_specs = false;
};

struct SeedComparisonOptions {
  double gain_scale = 1e-3;  // seed G_C gain per metre -> per mm
  double seed_b0 = 1000.0;   // the seed's b0 = 1 (metres) in mm
};

// problem: the maglev problem (mm), with a step reference and a sample time.
std::vector<ComparisonRow> CompareWithSeed(const Problem& problem,
                                           const SeedComparisonOptions& options = {});

nlohmann::json ToJson(const std::vector<ComparisonRow>& rows);

}  // namespace qlcc::design
