#pragma once
// The ranges of the controller's inputs and output that fixed-point scaling
// starts from (and that the README of the generated code states):
//
//   r in implementation.r_range, default [step_min, step_max] of the reference
//     (step_min defaults to -step_max); for a random reference
//     mean +- 4 sigma (a Gaussian leaves that band with probability 6e-5);
//   y in implementation.y_range, default the r range widened by 50 % on each
//     side (room for overshoot: r_lo - 0.5 w, r_hi + 0.5 w, w = r_hi - r_lo);
//   u in the actuator limits [saturation.min, saturation.max] (v = sat(u)
//     never leaves them; the unsaturated u is saturated in the store).
#include <string>

#include "compiler/spec/spec.h"

namespace qlcc::codegen {

struct Range {
  double lo = 0.0;
  double hi = 0.0;
  double max_abs() const;
};

struct SignalRanges {
  Range r;
  Range y;
  Range u;
  std::string r_source;  // "implementation.r_range" or how the default was made
  std::string y_source;
};

// The largest |value| a fixed-point format must hold for a signal whose
// deviations lie in `deviation`: |offset| + max |deviation| holds those and
// the absolute values offset +- max |deviation| the C takes or returns (the
// box the state bounds are taken over, FixedPointRealization's input box).
double FormatBound(const Range& deviation, double offset);

SignalRanges ResolveSignalRanges(const std::optional<ImplementationSpec>& implementation,
                                 const Reference& reference, const Saturation& limits);

}  // namespace qlcc::codegen
