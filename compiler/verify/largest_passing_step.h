#pragma once
// The largest reference step (each sign) for which a verification still
// passes, by bisection on the step size. Used with the nonlinear plant: the
// linear analysis predicts a trackable step, but the nonlinear loop may fail
// earlier (the maglev's force grows like (i/h)^2, its driver cannot reverse).
//
// Assumes the verdict is monotone in |step| (passes up to a threshold, fails
// beyond); the result brackets the threshold:
//   passes(largest_passing) == true, passes(smallest_failing) == false,
//   |smallest_failing| - |largest_passing| <= tolerance * |largest_passing| + absolute_tolerance
// unless max_evaluations stops it first (then converged == false).
#include <functional>
#include <limits>
#include <string>

namespace qlcc::verify {

struct LargestStepOptions {
  double tolerance = 0.01;          // relative width of the final bracket
  double absolute_tolerance = 0.0;  // absolute width (units of the step)
  int max_evaluations = 40;         // calls of `passes`
};

struct LargestStepResult {
  // Signed like the search direction; 0 when even `smallest` fails.
  double largest_passing = 0.0;
  // The smallest step seen to fail; infinite (signed) when `largest` passes.
  double smallest_failing = std::numeric_limits<double>::infinity();
  bool largest_passes = false;   // the whole range passes
  bool smallest_fails = false;   // no step in the range passes
  bool converged = false;        // the bracket reached the tolerance (or an end passed / failed)
  int evaluations = 0;
  std::string last_error;        // message of the last NumericalError thrown by `passes`, if any
};

// One direction: steps between `smallest` and `largest`, of the same sign
// and |smallest| < |largest|. `passes(step)` runs one verification; a
// NumericalError it throws (a diverging nonlinear run) counts as a failure.
// Throws std::invalid_argument on bad bounds (a caller's bug).
LargestStepResult FindLargestPassingStep(const std::function<bool(double step)>& passes, double smallest,
                                         double largest, const LargestStepOptions& options = {});

struct StepLimits {
  LargestStepResult positive;
  LargestStepResult negative;
};
// Both directions: (0, largest_positive] and [largest_negative, 0), each
// searched from 1e-3 of its bound (largest_negative < 0 < largest_positive).
StepLimits FindStepLimits(const std::function<bool(double step)>& passes, double largest_positive,
                          double largest_negative, const LargestStepOptions& options = {});

}  // namespace qlcc::verify
