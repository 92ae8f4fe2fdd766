#include "compiler/qlc/trackable_domain.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "compiler/lti/non_finite.h"
#include "compiler/lti/numerical_error.h"

namespace qlcc::qlc {

namespace {
// x + 0.0 turns -0 into +0 (P0 = 0 gives 0 * lo = -0), so that bounds print as 0.
double NoNegativeZero(double x) { return x + 0.0; }
}  // namespace

double DcGainValue(const lti::DcGain& g) {
  if (!g.infinite) return g.value;
  return g.value < 0 ? -kInf : kInf;
}

TrackableDomain ComputeTrackableDomain(const lti::DcGain& plant_dc,
                                       const lti::DcGain& controller_dc,
                                       const Saturation& saturation) {
  const double p0 = DcGainValue(plant_dc);
  const double c0 = DcGainValue(controller_dc);
  // 1/C0: 0 for an integrating controller; a DC zero (C0 = 0) blocks the
  // error in steady state, so u_ss = 0 for every r0 (1/C0 = inf).
  const double inv_c0 = std::isinf(c0) ? 0.0 : (c0 == 0.0 ? kInf : 1.0 / c0);
  TrackableDomain d;
  if (std::isinf(p0) || std::isinf(inv_c0)) {
    // u_ss = r0 / inf = 0 for every r0: the limits never bind in steady state.
    d.steady_gain = kInf;
    d.min = -kInf;
    d.max = kInf;
    return d;
  }
  d.steady_gain = inv_c0 + p0;
  const double a = d.steady_gain * saturation.min;
  const double b = d.steady_gain * saturation.max;
  // g = 0 (1/C0 = -P0): u_ss is unbounded for any r0 != 0, the domain is {0}.
  d.min = NoNegativeZero(std::min(a, b));
  d.max = NoNegativeZero(std::max(a, b));
  return d;
}

Existence CheckControllerExistence(const lti::DcGain& plant_dc, const Saturation& saturation,
                                   double step_max, double step_min,
                                   const ExistenceOptions& options) {
  const double e = options.steady_state_error;
  if (!(e >= 0.0 && e < 1.0)) {
    throw NumericalError(fmt::format("steady-state error {} is outside [0, 1)", e),
                         "give specs.steady_state_error as a fraction of the step, e.g. 0.01");
  }
  Existence x;
  const double p0 = DcGainValue(plant_dc);
  if (std::isinf(p0)) {
    // An integrating plant holds any output with v = 0 in steady state.
    x.reachable_min = -kInf;
    x.reachable_max = kInf;
  } else {
    x.reachable_min = NoNegativeZero(std::min(p0 * saturation.min, p0 * saturation.max));
    x.reachable_max = NoNegativeZero(std::max(p0 * saturation.min, p0 * saturation.max));
  }
  // |r0 - y| <= e |r0| with y reachable: for r0 > 0 this needs
  // r0 (1 - e) <= reachable_max, for r0 < 0 it needs r0 (1 - e) >= reachable_min.
  x.max_step = x.reachable_max / (1.0 - e);
  x.min_step = x.reachable_min / (1.0 - e);
  const bool max_ok = step_max <= x.max_step;
  const bool min_ok = step_min >= x.min_step;
  x.exists = max_ok && min_ok;
  x.violated = x.exists ? "" : (!max_ok && !min_ok ? "both" : (!max_ok ? "max" : "min"));
  return x;
}

}  // namespace qlcc::qlc
