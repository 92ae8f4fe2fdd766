#pragma once
// Search of the fastest admissible speed of a design family: one
// speed parameter s (a multiple of the closed-loop poles, or ADRC's wc), an
// evaluation that says whether the design at s is admissible (the simulated
// loop meets the specs, its effort inside the limits, stable) and, when it is
// not, whether s was too fast or too slow.
//
//   1. from s0, step by factors of 2 (down when too fast, up when too slow)
//      to the first admissible s; when one step crosses from too slow to too
//      fast, the gap between them is bisected for an admissible s;
//   2. double s while admissible, to the first inadmissible one (or s_max);
//   3. bisect (geometric mean) between the last admissible and the first
//      inadmissible s until they differ by rel_tol.
// The result is the last admissible s and the constraint that stopped it
// ("limiting"): the violation at the first inadmissible speed above it, or
// the sample rate when s_max itself is admissible.
#include <functional>
#include <string>

#include "compiler/design/constraint.h"

namespace qlcc::design {

struct SpeedCandidate {
  bool admissible = false;
  bool too_fast = true;   // when not admissible: true = slow down, false = speed up
  Constraint violated = Constraint::kStability;  // when not admissible
  std::string detail;     // the missed specs or the numerical failure
  std::string Describe() const { return DescribeConstraint(violated, detail); }
};

struct SpeedSearchOptions {
  double initial = 1.0;
  double min = 1.0 / 64.0;
  double max = 64.0;
  double rel_tol = 2e-3;
};

struct SpeedSearchResult {
  bool found = false;
  double speed = 0.0;
  SpeedCandidate limiting;  // the violation above `speed` (or below the range)
  int evaluations = 0;
  // Without an admissible speed: the fastest evaluated one that was too slow
  // (inside every too-fast constraint, missing a time spec), else the slowest
  // evaluated; the design reported as the best found.
  double closest = 0.0;
};

SpeedSearchResult SearchFastestSpeed(const std::function<SpeedCandidate(double)>& evaluate,
                                     const SpeedSearchOptions& options = {});

}  // namespace qlcc::design
