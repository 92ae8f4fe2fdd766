#pragma once
// The saturation-aware PID (controller.architecture "pid"): a discrete PID
// with a filtered derivative, a set-point weight b on the proportional term
// (the derivative acts on -y alone, so that a step of r gives no derivative
// kick), and back-calculation anti-windup, lowered to the DiscreteController
// every architecture shares (controller/discrete_controller.h):
//
// With kp the signed proportional gain (PidGains::sign times its kp):
//
//   u_k      = kp (b r_k - y_k) + xi_k + d_k
//   d_k      = a d_{k-1} - kd (y_k - y_{k-1})          derivative of -y, filtered
//              a = Tf / (Tf + T), kd = kp Td / (Tf + T), Tf = Td / N
//   xi_{k+1} = xi_k + (kp / Ti) T (r_k - y_k) + (T / Tt) (v_k - u_k)
//
// the derivative by the backward difference (its pole a lies in [0, 1) for
// every Tf > 0), the integral by forward Euler, Tt the tracking time of the
// back-calculation (v = sat(u) the command applied). With the derivative's
// state xd_k = d_k + kd y_k:
//
//   xd_{k+1} = a xd_k + (1 - a) kd y_k
//   u_k      = xi_k + xd_k + kp b r_k - (kp + kd) y_k
//
// Bumpless start at rest at y0 (r = y0, u = u_rest y0 with u_rest the
// plant's rest input per unit output): d = 0, so xd = kd y0, and
// xi = (u_rest - kp (b - 1)) y0.
#include <string>

#include "compiler/controller/discrete_controller.h"
#include "compiler/spec/spec.h"

namespace qlcc::design {

struct PidGains {
  // The direction of the feedback: +1, or -1 where the loop needs the
  // command to oppose the plant's static gain (e.g. a plant with a
  // right-half-plane pole whose stabilizing gain has the other sign). Every
  // term below is multiplied by it.
  double sign = 1.0;
  double kp = 1.0;  // > 0; the proportional gain is sign kp
  double ti = 1.0;  // integral time (s)
  double td = 0.0;  // derivative time (s); 0: a PI
  double b = 1.0;   // set-point weight on the proportional term, in [0, 1]
  double n = 10.0;  // derivative filter: Tf = Td / N
  double tt = 1.0;  // tracking time of the back-calculation (s)
};

// The tracking time a tuning uses: sqrt(Ti Td) for a PID, Ti / 2 for a PI
// (the usual choices between the integral and derivative times), at least
// one sample time.
double PidTrackingTime(double ti, double td, double sample_time);

// The realization above; `rest_u_per_y` the plant's rest input per unit
// output (0 for an integrating plant). Throws std::invalid_argument for a
// non-positive kp, Ti, Tt or sample time, or a negative Td.
DiscreteController RealizePid(const PidGains& gains, double sample_time, const Saturation& limits, double rest_u_per_y);

struct PidDesign {
  PidGains gains;
  DiscreteController controller;
};

}  // namespace qlcc::design
