#pragma once
// Whether any controller can hold the output near a level against a constant
// load at the plant input (the existence test of qlc-theory.md section 3
// with the load d added to the actuator's output).
//
// With v = sat(u) in [lo, hi] and a constant load d, every equilibrium of
// y = G_P (v + d) has y = P0 (v + d); so does the time average of any bounded
// motion (the average of x' = A x + B (v + d) tends to 0, so the average
// of x tends to -A^-1 B (mean v + d)). Holding |y - L| <= band therefore
// needs a mean input v in [lo, hi] with |P0 (v + d) - L| <= band:
//
//     [(L - band) / P0 - d, (L + band) / P0 - d]  (ordered)  meets  [lo, hi].
//
// A free integrator in the plant (P0 infinite) needs v = -d in [lo, hi]; a
// plant with P0 = 0 holds y = 0 whatever v, so needs |L| <= band.
//
// The argument needs a linear plant whose realization is observable (bounded
// y and v then bound the state) and, for a finite P0, no pole at 0. It is a
// necessary condition: a load it does not exclude may still be impossible to
// hold (an unstable plant pushed during the first samples, before the
// controller sees the load).
#include "compiler/lti/transfer_function.h"
#include "compiler/spec/spec.h"

namespace qlcc::qlc {

struct LoadHold {
  bool exists = true;
  // The mean inputs that hold the output within the band, ordered (both
  // -d for a free integrator; -inf, +inf when P0 = 0 and the level is held).
  double needed_min = 0.0;
  double needed_max = 0.0;
};

LoadHold CheckLoadHold(const lti::DcGain& plant_dc, const Saturation& saturation, double level, double load,
                       double band);

}  // namespace qlcc::qlc
