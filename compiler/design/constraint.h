#pragma once
// The constraints a design search meets or stops at, named once. A speed
// search (speed_search.h) stops at one of them; the tf gain design
// (tf_gain_design.h) intersects the sets of K where each holds.
#include <string>

namespace qlcc::design {

enum class Constraint {
  kStability,         // the sampled (and, for tf, the continuous linear) loop is stable
  kQuasilinearGain,   // the principal quasilinear gain N >= n_min (intent inactive)
  kEffort,            // the simulated u inside the limits with the effort margin
  kAdmissibleRegion,  // tf: every S-pole in the region of the transient specs
  kTruncation,        // tf: the amplitude truncation indicator below its level
  kSteadyStateError,  // tf: the static error and every step's steady-state input
  kSampleRate,        // the fastest pole the sample time allows
  kSimulatedSpecs,    // a spec missed in the simulated saturated loop
  kRandomInputs,      // the predicted sigma_u / sigma_y of the random inputs within specs.noise / sigma_y
  kNumerical,         // a numerical failure at that speed
};

// "stability", "quasilinear_gain", "effort", "admissible_region",
// "truncation", "steady_state_error", "sample_rate", "simulated",
// "random_inputs", "numerical".
const char* ConstraintKeyword(Constraint constraint);

// The constraint in words: its keyword, and for the simulated specs and
// numerical failures the detail ("simulated overshoot_pct", "numerical: ...").
std::string DescribeConstraint(Constraint constraint, const std::string& detail);

}  // namespace qlcc::design
