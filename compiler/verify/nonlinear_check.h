#pragma once
// Verification of a controller on the nonlinear equations of a spec's plant
// (plant.nonlinear), and the largest steps of each sign that still pass.
//
// The design keeps its effort margin on the linear model, as the reserve for
// model error; on the nonlinear model, the truth that margin protects
// against, the verdict asks for u inside the limits (margin 0) and every spec.
// The step limits are found by bisection (largest_passing_step.h) up to the
// linear trackable domain, at most kStepSearchSpan times the declared step:
// beyond it the linear analysis says nothing useful.
#include <optional>
#include <string>
#include <vector>

#include "compiler/controller/discrete_controller.h"
#include "compiler/spec/problem.h"
#include "compiler/verify/largest_passing_step.h"
#include "compiler/verify/verify_design.h"

namespace qlcc::verify {

inline constexpr double kStepSearchSpan = 10.0;
// The bisection's bracket: 2 % of the step, within 12 nonlinear runs per sign
// (each run is seconds of adaptive integration for a stiff plant).
inline constexpr LargestStepOptions kStepLimitSearch = {.tolerance = 0.02, .max_evaluations = 12};

struct NonlinearCheck {
  std::optional<Verification> verification;  // at the declared steps
  std::string error;                         // why there is none (a run that diverged)
  std::optional<StepLimits> largest_steps;   // the largest steps that still pass
  bool meets_specs() const { return verification && verification->meets_specs; }
};

// `problem.spec.plant` must be nonlinear (asserted); `steps` the declared
// steps; [exact_tracking_min, exact_tracking_max] the linear exact-tracking
// domain P0 [lo, hi] the step search stays inside.
NonlinearCheck CheckOnNonlinearPlant(const Problem& problem, const DiscreteController& controller,
                                     const std::vector<double>& steps, double exact_tracking_max,
                                     double exact_tracking_min);

}  // namespace qlcc::verify
