#pragma once
// The baselines of a spec ("baselines", spec.h BaselineSpec): each controller
// measured by the same simulation as the design (compiler/verify: the
// saturated sampled loop, both step signs, worst case reported), long enough
// for a slow controller zero to settle, with the saturation measured, not
// judged (require_unsaturated off):
//
//   tf            u = G_C (r - y), discretized by Tustin (the usual emulation
//                 of a continuous controller; ZOH of a proper controller would
//                 add half a sample of delay), no anti-windup, the integrator
//                 (if any) holding the rest input at rest;
//   adrc          linear ADRC with the given b0, wc (default: the specs' wn),
//                 wo = ratio wc, chosen without looking at the effort;
//   architecture  qlcc's own design with that architecture (the main design
//                 itself when it is the spec's architecture).
// Every table ends with "qlcc PID" (the pid architecture's design) unless
// the spec lists a pid row itself.
// A loop that diverges is reported with stable = false and the figures absent.
// With a random load, each row is also run in the comparison of
// random_load_comparison.h.
#include <string>
#include <vector>

#include "compiler/design/design_controller.h"
#include "compiler/design/random_load_comparison.h"
#include "compiler/spec/problem.h"

namespace qlcc::design {

struct BaselineRow {
  std::string name;
  std::string note;      // the spec's note, then discretization, why it fails, ...
  bool stable = true;
  double overshoot_pct = 0.0, settling_time_s = 0.0, rise_time_s = 0.0;
  double steady_state_error = 0.0, max_abs_u = 0.0, saturated_fraction = 0.0;
  bool meets_specs = false;
  // With a random load beside the step reference: the same controller in
  // the comparison run of random_load_comparison.h (absent when no loop
  // could be built).
  std::optional<RandomLoadRun> random_load;
};

// A baseline's run: at least kBaselineMinDuration seconds and
// kBaselineSettlingMultiple times the settling-time spec.
inline constexpr double kBaselineMinDuration = 5.0;
inline constexpr double kBaselineSettlingMultiple = 20.0;

// problem: with a step reference and a sample time. `main` is the design of
// the spec's own architecture, reused for an "architecture" row that asks for
// it (the design is deterministic, so designing again would give the same).
std::vector<BaselineRow> MeasureBaselines(const Problem& problem, const DesignResult& main);

}  // namespace qlcc::design
