#pragma once
// Trackable domain and controller existence for step references
// (qlc-theory.md section 3).
//
// Loop u = G_C (r - y), v = sat(u), y = G_P v, with DC gains P0 = G_P(0) and
// C0 = G_C(0), limits lo < 0 < hi. A constant reference r0 is tracked with
// the actuator unsaturated in steady state when u_ss = r0 / (1/C0 + P0) lies
// in (lo, hi):
//
//     (1/C0 + P0) lo < r0 < (1/C0 + P0) hi          (bounds ordered by sign)
//
// Existence (qlc-theory.md section 3): a controller tracking every step
// up to r0* with relative steady-state error at most e_ss* exists iff
//
//     r0* <= hi P0 / (1 - e_ss*)                      (always when P0 = inf)
//
// Generalised here to both step signs and either sign of P0: the steady
// outputs the saturated actuator can hold are P0 [lo, hi] (ordered); a step
// r0 is within e_ss* of one of them iff r0 lies in that interval widened by
// 1 / (1 - e_ss*). So the positive steps up to max_step = y_hi / (1 - e_ss*)
// and the negative ones down to min_step = y_lo / (1 - e_ss*) are trackable,
// with y_lo = min(P0 lo, P0 hi), y_hi = max(P0 lo, P0 hi).
//
// Infinite gains (free integrators) are IEEE infinities in the results.
#include <string>

#include "compiler/lti/transfer_function.h"
#include "compiler/spec/spec.h"

namespace qlcc::qlc {

// The interval of constant references r0 whose steady-state input stays
// inside the limits. min = -inf, max = +inf when 1/C0 + P0 is infinite.
struct TrackableDomain {
  double min = 0.0;
  double max = 0.0;
  double steady_gain = 0.0;  // 1/C0 + P0, the DC gain from u_ss to r0 (may be +-inf)
};

// `controller_dc` = C0; pass {infinite = true, value = 1} for a controller
// with integral action or for "no controller yet" (then 1/C0 = 0 and the
// domain is P0 [lo, hi]). A controller with C0 = 0 makes 1/C0 infinite.
TrackableDomain ComputeTrackableDomain(const lti::DcGain& plant_dc,
                                       const lti::DcGain& controller_dc,
                                       const Saturation& saturation);

struct ExistenceOptions {
  // Relative steady-state error e_ss* allowed (0 = exact tracking); in [0, 1).
  double steady_state_error = 0.0;
};

struct Existence {
  bool exists = false;
  // Largest positive step and most negative step any controller can track
  // (+inf / -inf when P0 is infinite; 0 when P0 = 0).
  double max_step = 0.0;
  double min_step = 0.0;
  // Steady outputs the actuator can hold: P0 [lo, hi], ordered.
  double reachable_min = 0.0;
  double reachable_max = 0.0;
  // Which requirement fails ("" when exists): "max" (the positive step) or
  // "min" (the negative step) or "both".
  std::string violated;
};

// The verdict for steps up to `step_max` > 0 and down to `step_min` < 0
// (spec: reference.step.min, default -step_max). Throws NumericalError when
// e_ss* is outside [0, 1).
Existence CheckControllerExistence(const lti::DcGain& plant_dc, const Saturation& saturation,
                                   double step_max, double step_min,
                                   const ExistenceOptions& options = {});

// 1/C0 + P0 and friends on extended reals: a DcGain as a double (+-inf when
// infinite).
double DcGainValue(const lti::DcGain& g);

}  // namespace qlcc::qlc
