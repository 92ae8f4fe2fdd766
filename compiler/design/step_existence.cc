#include "compiler/design/step_existence.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include <fmt/format.h>

#include "compiler/lti/non_finite.h"
#include "compiler/qlc/load_hold.h"
#include "compiler/qlc/trackable_domain.h"
#include "compiler/verify/verify_design.h"

namespace qlcc::design {
namespace {

std::vector<double> DeclaredSteps(const Reference& reference) {
  if (reference.kind != Reference::Kind::kStep) return {};
  return verify::StepsToVerify(reference);
}

}  // namespace

StepExistence CheckStepExistence(const Problem& problem) {
  StepExistence ex;
  const Saturation& sat = problem.spec.saturation;
  const lti::DcGain& dc = problem.plant_dc;
  ex.steps = DeclaredSteps(problem.spec.reference);
  ex.plant_dc_gain = qlc::DcGainValue(dc);
  // The exact-tracking domain (e_ss = 0, integral action, C0 = inf): P0 [lo, hi]
  // (qlc/trackable_domain.h).
  lti::DcGain integral_action;
  integral_action.infinite = true;
  integral_action.value = 1.0;
  integral_action.integrators = 1;
  const qlc::TrackableDomain domain = qlc::ComputeTrackableDomain(dc, integral_action, sat);
  ex.exact_tracking_max = domain.max;
  ex.exact_tracking_min = domain.min;
  for (double r0 : ex.steps) {
    ex.steady_state_inputs.push_back(dc.infinite ? 0.0 : (dc.value == 0.0 ? r0 * kInf : r0 / dc.value));
  }
  if (ex.steps.empty()) return ex;
  // The verdict is section 3's existence condition itself, the one function
  // the analysis uses too (qlc::CheckControllerExistence): with the allowed
  // steady-state error e_ss* a controller without integral action may leave
  // the error e_ss* r0, so steps up to hi P0 / (1 - e_ss*) exist, beyond the
  // exact-tracking domain hi P0.
  const std::optional<double>& spec_error = problem.spec.specs.steady_state_error;
  const bool error_given = spec_error && *spec_error >= 0.0 && *spec_error < 1.0;
  qlc::ExistenceOptions eo;
  eo.steady_state_error = error_given ? *spec_error : 0.0;
  const double step_max = *std::max_element(ex.steps.begin(), ex.steps.end());
  const double step_min = *std::min_element(ex.steps.begin(), ex.steps.end());
  const qlc::Existence e = qlc::CheckControllerExistence(dc, sat, std::max(step_max, 0.0),
                                                         std::min(step_min, 0.0), eo);
  ex.steady_state_error = eo.steady_state_error;
  ex.largest_positive_step = e.max_step;
  ex.largest_negative_step = e.min_step;
  ex.exists = e.exists;
  if (!ex.exists) {
    const bool max_fails = e.violated != "min";
    const double r0 = max_fails ? step_max : step_min;
    const size_t i = static_cast<size_t>(
        std::find(ex.steps.begin(), ex.steps.end(), r0) - ex.steps.begin());
    const double u_min = ex.steady_state_inputs[i] * (1.0 - eo.steady_state_error);
    ex.reason =
        error_given
            ? fmt::format("the step {:.6g} needs at least the steady-state input {:.6g} (= r0 (1 - e_ss*) / P0 "
                          "with the allowed steady-state error e_ss* = {:.6g}, P0 = {:.6g}), outside the "
                          "limits [{:.6g}, {:.6g}]: the largest trackable steps are {:.6g} and {:.6g} (= P0 "
                          "[lo, hi] / (1 - e_ss*), qlc-theory.md section 3)",
                          r0, u_min, eo.steady_state_error, ex.plant_dc_gain, sat.min, sat.max, e.max_step,
                          e.min_step)
            : fmt::format("the step {:.6g} needs the steady-state input {:.6g} (= r0 / P0, P0 = {:.6g}), "
                          "outside the limits [{:.6g}, {:.6g}]: the largest trackable steps are {:.6g} and "
                          "{:.6g} (= P0 [lo, hi], qlc-theory.md section 3)",
                          r0, u_min, ex.plant_dc_gain, sat.min, sat.max, e.max_step, e.min_step);
    return ex;
  }
  // The bound is the linear model's: on a plant given as equations it would
  // be a claim about its linearization only.
  if (!problem.spec.specs.disturbance.recovery_time_s || problem.spec.plant.kind == PlantSpec::Kind::kNonlinear)
    return ex;
  const double band = verify::RecoveryBand(problem.spec.reference);
  for (const LoadStep& load : problem.spec.load_steps) {
    for (double level : verify::LoadStepLevels(problem.spec.reference)) {
      const qlc::LoadHold hold = qlc::CheckLoadHold(dc, sat, level, load.size, band);
      if (hold.exists) continue;
      ex.exists = false;
      ex.pointer = load.pointer + "/size";
      ex.reason = fmt::format(
          "holding y within {:.6g} of the level {:.6g} against the load step {:.6g} needs a mean input in "
          "[{:.6g}, {:.6g}] (= (level -+ band) / P0 - d, P0 = {:.6g}), outside the limits [{:.6g}, {:.6g}]: the "
          "loop cannot recover as specs.disturbance.recovery_time_s requires (qlc-theory.md section 3 with the "
          "load at the plant input)",
          band, level, load.size, hold.needed_min, hold.needed_max, ex.plant_dc_gain, sat.min, sat.max);
      ex.hint = "reduce the load step, or widen the actuator limits";
      return ex;
    }
  }
  return ex;
}

}  // namespace qlcc::design
