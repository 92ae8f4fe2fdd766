#pragma once
// The pre-filter of the two-degree-of-freedom step-tracking design
// (qlc-theory.md section 4):
//
//   F_d(s) = wn^2 / (s^2 + 2 zeta wn s + wn^2),     r_f = F_d r,  e = r_f - y
//
// The loop tracks the filtered reference r_f, so the step response is F_d's
// delayed by the loop's own lag. F_d is therefore chosen so that its OWN
// exact step response meets a fraction `spec_fraction` of each transient spec
// (the rest is left for the loop):
//   zeta  from the overshoot OS_d = spec_fraction x OS* by
//         OS = exp(-zeta pi / sqrt(1 - zeta^2)) (no spec: default_zeta);
//   wn    the smallest wn with exact 2 % settling time <= spec_fraction x ts*
//         and exact 10-90 % rise time <= spec_fraction x tr*; both scale as
//         1/wn, the normalized times are computed from the closed-form step
//         response (no 4/(zeta wn) rule of thumb: that rule overstates the
//         settling time of an underdamped prototype and would make F_d
//         needlessly slow, or, for zeta near 1, too fast).
// The same prototype defines the adjoint bandwidth Omega_a (qlc/adjoint_bandwidth.h)
// and the admissible region of the S-poles (tf_gain_design.h): damping >= zeta,
// real part <= -zeta wn.
#include <optional>
#include <string>

#include "compiler/lti/transfer_function.h"
#include "compiler/spec/spec.h"

namespace qlcc::design {

struct PrefilterOptions {
  // Fraction of each transient spec the prototype itself may use; the
  // remainder is the loop's share (lag behind r_f, sampling).
  double spec_fraction = 0.8;
  // Damping without an overshoot spec (about 4.3 % overshoot).
  double default_zeta = 0.70710678118654752;
};

struct Prefilter {
  double zeta = 0.0;
  double wn = 0.0;                 // rad/s
  lti::TransferFunction tf;        // F_d(s), unit DC gain
  double omega_a = 0.0;            // adjoint bandwidth of F_d (rad/s)
  // The prototype's own exact step figures.
  double overshoot_pct = 0.0;
  double settling_time_s = 0.0;    // 2 %
  double rise_time_s = 0.0;        // 10-90 %
  std::string binding;             // "settling_time" or "rise_time"
};

// Throws NumericalError when no settling or rise time is given, a time is not
// positive, the overshoot lies outside [0, 100) % or spec_fraction is outside (0, 1].
Prefilter DesignPrefilter(const PerformanceSpecs& specs, const PrefilterOptions& options = {});

// The prototype with given zeta in (0, 1] and wn > 0 (figures filled in).
Prefilter PrefilterOf(double zeta, double wn);

// Exact 2 % (band) settling time of the step response with wn = 1: the last
// time |y(t) - 1| = band, found by scanning back from the envelope bound
// exp(-zeta t) / sqrt(1 - zeta^2) = band and refining by bisection.
double NormalizedSettlingTime(double zeta, double band = 0.02);

}  // namespace qlcc::design
