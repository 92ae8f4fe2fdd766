#pragma once
// Adjoint bandwidth (qlc-theory.md section 4): the bandwidth Omega_a of the
// random reference r = sigma_r F_Omega w that stands in for step references
// with given transient specs.
//
// A prototype F_d(s) = wn^2 / (s^2 + 2 zeta wn s + wn^2) is picked whose step
// response meets the specs, then
//
//   Omega_a = sqrt(2) wn exp(-(sigma/wd) atan(wd/sigma)),  sigma = zeta wn, wd = wn sqrt(1 - zeta^2)
//
// (zeta = 1: Omega_a = sqrt(2) wn / e), which equates the largest slope of the
// step response of F_d, wn exp(-(sigma/wd) atan(wd/sigma)), with the standard
// deviation of the slope of the random reference, ||s F_Omega||_2 = Omega/sqrt(2).
//
// Choice of the prototype (documented here because the report relies on it):
//  - zeta from the overshoot, OS = exp(-zeta pi / sqrt(1 - zeta^2)), i.e. the
//    least damping allowed; without an overshoot spec, options.default_zeta.
//  - wn: each time spec gives the smallest wn that meets it, from the 2 %
//    settling rule ts = 4/(zeta wn) and from the exact 10-90 % rise time of
//    the step response (tr = tau(zeta)/wn, tau computed by bisection on the
//    closed-form step response, no approximation). Both must hold, so the
//    binding one is the larger wn. Taking the smallest wn that meets every
//    spec asks the least bandwidth (hence the least actuator effort).
// Throws NumericalError for an overshoot outside [0, 100) %, a non-positive
// time, or when no time spec (settling or rise) is given.
#include <optional>
#include <string>

namespace qlcc::qlc {

struct AdjointBandwidthOptions {
  // Damping used when no overshoot is specified (about 4.3 % overshoot).
  double default_zeta = 0.70710678118654752;
};

struct AdjointBandwidth {
  double omega_a = 0.0;  // rad/s
  double zeta = 0.0;
  double wn = 0.0;  // rad/s
  double wn_settling = 0.0;  // 0 when no settling spec
  double wn_rise = 0.0;      // 0 when no rise-time spec
  std::string binding;       // "settling_time" or "rise_time"
};

// From the step specs (overshoot in percent, 2 % settling time and 10-90 %
// rise time in seconds).
AdjointBandwidth ComputeAdjointBandwidth(std::optional<double> overshoot_pct,
                                         std::optional<double> settling_time_s,
                                         std::optional<double> rise_time_s,
                                         const AdjointBandwidthOptions& options = {});

// Omega_a of a given prototype, 0 < zeta <= 1, wn > 0.
double AdjointBandwidthOf(double zeta, double wn);

// zeta with OS = exp(-zeta pi / sqrt(1 - zeta^2)), overshoot in percent.
double DampingFromOvershoot(double overshoot_pct);

// Exact 10-90 % rise time of the step response of F_d with wn = 1.
double NormalizedRiseTime(double zeta);

// Step response of F_d at time t (closed form), 0 < zeta <= 1.
double SecondOrderStep(double zeta, double wn, double t);

}  // namespace qlcc::qlc
