#include "compiler/verify/largest_passing_step.h"

#include <cmath>
#include <stdexcept>

#include "compiler/lti/numerical_error.h"

namespace qlcc::verify {

LargestStepResult FindLargestPassingStep(const std::function<bool(double step)>& passes, double smallest,
                                         double largest, const LargestStepOptions& options) {
  if (!(std::isfinite(smallest) && std::isfinite(largest)) || smallest == 0.0 ||
      (smallest > 0) != (largest > 0) || !(std::abs(smallest) < std::abs(largest)))
    throw std::invalid_argument("FindLargestPassingStep: need 0 < |smallest| < |largest| with the same sign");
  const double sign = largest > 0 ? 1.0 : -1.0;
  LargestStepResult result;
  result.smallest_failing = sign * std::numeric_limits<double>::infinity();
  const auto run = [&](double step) {
    ++result.evaluations;
    try {
      return passes(step);
    } catch (const NumericalError& e) {
      result.last_error = e.what();
      return false;
    }
  };
  if (run(largest)) {
    result.largest_passing = largest;
    result.largest_passes = result.converged = true;
    return result;
  }
  result.smallest_failing = largest;
  if (!run(smallest)) {
    result.smallest_failing = smallest;
    result.smallest_fails = result.converged = true;
    return result;
  }
  // Bisection on the magnitude between a passing lo and a failing hi.
  double lo = std::abs(smallest), hi = std::abs(largest);
  while (hi - lo > options.tolerance * lo + options.absolute_tolerance) {
    if (result.evaluations >= options.max_evaluations) break;
    const double mid = 0.5 * (lo + hi);
    (run(sign * mid) ? lo : hi) = mid;
  }
  result.converged = hi - lo <= options.tolerance * lo + options.absolute_tolerance;
  result.largest_passing = sign * lo;
  result.smallest_failing = sign * hi;
  return result;
}

StepLimits FindStepLimits(const std::function<bool(double step)>& passes, double largest_positive,
                          double largest_negative, const LargestStepOptions& options) {
  StepLimits limits;
  limits.positive = FindLargestPassingStep(passes, 1e-3 * largest_positive, largest_positive, options);
  limits.negative = FindLargestPassingStep(passes, 1e-3 * largest_negative, largest_negative, options);
  return limits;
}

}  // namespace qlcc::verify
