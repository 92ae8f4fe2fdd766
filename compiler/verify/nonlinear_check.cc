#include "compiler/verify/nonlinear_check.h"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "compiler/lti/numerical_error.h"
#include "compiler/spec/nonlinear_plant.h"
#include "compiler/verify/nonlinear_plant_simulator.h"

namespace qlcc::verify {

NonlinearCheck CheckOnNonlinearPlant(const Problem& problem, const DiscreteController& controller,
                                     const std::vector<double>& steps, double exact_tracking_max,
                                     double exact_tracking_min) {
  assert(problem.spec.plant.nonlinear);
  NonlinearCheck nl;
  const LinearizationResult lin = LinearizeNonlinearPlant(*problem.spec.plant.nonlinear);
  if (!lin.linearization) {
    nl.error = "the nonlinear plant could not be linearized again";
    return nl;
  }
  const Linearization& model = *lin.linearization;
  VerifyOptions options = VerifyOptionsForSpec(problem.spec);
  AddOperatingLevels(problem.spec, false, &options);
  options.effort_margin = 0.0;
  try {
    NonlinearPlantSimulator sim(model);
    nl.verification = VerifyDesign(sim, problem.plant_ss, controller, steps, problem.spec.specs, options);
  } catch (const NumericalError& e) {
    nl.error = e.what();
  }
  VerifyOptions fast = options;
  fast.keep_trajectories = false;
  // The random runs do not depend on the step probed: the verification above has them.
  fast.random_inputs = {};
  fast.random_levels.clear();
  fast.operating_levels.clear();
  const auto passes = [&](double step) {
    NonlinearPlantSimulator sim(model);
    return VerifyDesign(sim, problem.plant_ss, controller, {step}, problem.spec.specs, fast).meets_specs;
  };
  const double declared = problem.spec.reference.step_max;
  const double hi = std::min(exact_tracking_max, kStepSearchSpan * declared);
  const double lo = std::max(exact_tracking_min,
                             -kStepSearchSpan * std::abs(problem.spec.reference.step_min.value_or(-declared)));
  if (hi > 0.0 && lo < 0.0 && std::isfinite(hi) && std::isfinite(lo)) {
    nl.largest_steps = FindStepLimits(passes, hi, lo, kStepLimitSearch);
  }
  return nl;
}

}  // namespace qlcc::verify
