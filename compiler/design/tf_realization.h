#pragma once
// Realization of a transfer-function controller with a pre-filter (the `tf`
// and `fixed` architectures, tf_gain_design.h) as the DiscreteController
// every architecture is lowered to (discrete_controller.h):
//
//   r_f = F_d r,   e = r_f - y,   u = C(z) e,   v = sat(u)
//
// Discretization, at the sample time T:
//  - the controller C(s) = K G_C(s) by Tustin with prewarping at w_p:
//      s = c (z - 1)/(z + 1),  c = w_p / tan(w_p T / 2)
//    (c = 2/T without prewarping). Why Tustin: the controller is an emulation
//    of a continuous design whose input e is not piecewise constant, so ZOH's
//    assumption does not hold for it; the bilinear map sends the left
//    half-plane onto the unit disc (a stable controller stays stable, an
//    integrator stays at z = 1), and with w_p at the loop's gain crossover
//    the frequency response is exact where the phase margin is decided.
//    In state space, with R = (cI - A)^-1:
//      Ad = R (cI + A),  Bd = sqrt(2c) R B,  Cd = sqrt(2c) C R,  Dd = D + C R B.
//  - the pre-filter F_d(s) by zero-order hold: the reference is a step, i.e.
//    piecewise constant, so ZOH is exact and the sampled r_f equals the
//    prototype's step response at the samples.
// The discrete loop's stability is not implied by either choice: the caller
// checks the sampled closed loop (SampledClosedLoop in sampled_closed_loop.h);
// RealizeTfController reports its poles when given the plant.
//
// Realization. States x = [x_f; x_c], pre-filter (Af, Bf, Cf, Df), controller
// (Ak, Bk, Ck, Dk):
//   u      = [Dk Cf, Ck] x + Dk Df r - Dk y
//   x_f+   = Af x_f + Bf r
//   x_c+   = Bk Cf x_f + Ak x_c + Bk Df r - Bk y + L (v - u)
// The last term is the anti-windup, expressed in the linear form of
// DiscreteController by folding -L u into Ac, Br, By and putting L in Bv.
// When saturated (v != u) the controller state follows Ak - L Ck driven by v;
// in the linear range v = u and the term vanishes. L is used only when the
// controller has an integrator or an unstable pole (an eigenvalue of Ak with
// |z| >= 1 - 1e-9), because only then does the state wind up:
//  - "self-conditioned" (Hanus): L = Bk / Dk, so Ak - L Ck has the
//    controller's zeros as eigenvalues; used when Dk != 0 and those zeros lie
//    inside the circle of radius anti_windup_max_modulus;
//  - otherwise "back-calculation": L places every eigenvalue of Ak - L Ck at
//    exp(-w_aw T), w_aw = the prewarping (crossover) frequency (tracking time
//    constant 1/w_aw, the loop's time scale).
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "compiler/controller/discrete_controller.h"
#include "compiler/lti/discretize.h"
#include "compiler/lti/state_space.h"
#include "compiler/lti/transfer_function.h"
#include "compiler/spec/spec.h"

namespace qlcc::design {

// Tustin with prewarping at w_p (rad/s), 0 < w_p T < pi; w_p = 0 gives plain
// Tustin (c = 2/T). Throws NumericalError for T <= 0, w_p out of range, or an
// eigenvalue of A at s = c (singular cI - A).
lti::DiscreteStateSpace DiscretizeTustinPrewarped(const lti::StateSpace& sys, double sample_time,
                                                  double prewarp_frequency);

struct TfRealizationOptions {
  // Tustin prewarping frequency (rad/s); 0 = plain Tustin.
  double prewarp_frequency = 0.0;
  // Anti-windup for controllers with an integrator / unstable pole.
  bool anti_windup = true;
  // Hanus conditioning only when the discrete controller zeros lie inside
  // this radius (zeros near z = 1 would make the saturated state sluggish).
  double anti_windup_max_modulus = 0.98;
  // Back-calculation eigenvalue frequency (rad/s); 0 = prewarp_frequency, or
  // 1/(10 T) when that is 0 too.
  double anti_windup_frequency = 0.0;
  // The plant's input per unit output at rest, 1 / P(0) (0 when the plant
  // has an integrator): a controller with an integrator starts holding it, so
  // that a start at rest away from the origin is bumpless.
  double rest_u_per_y = 0.0;
};

struct TfRealization {
  DiscreteController controller;
  lti::DiscreteStateSpace controller_z;  // C(z) = K G_C, Tustin (prewarped)
  lti::DiscreteStateSpace prefilter_z;   // F_d(z), ZOH
  double prewarp_frequency = 0.0;
  std::string controller_method;         // "tustin" or "tustin-prewarped"
  std::string prefilter_method = "zoh";
  std::string anti_windup = "none";      // "none", "self-conditioned", "back-calculation"
  Eigen::VectorXd anti_windup_gain;      // L (controller order)
  Eigen::VectorXcd anti_windup_poles_z;  // eig(Ak - L Ck) (empty with "none")
  Eigen::VectorXcd controller_poles_z;   // eig(Ak)
};

// `controller` = K G_C (proper), `prefilter` = F_d (proper, stable, unit DC
// gain expected but not required). Throws NumericalError for an improper
// controller or pre-filter, or a failed anti-windup placement.
TfRealization RealizeTfController(const lti::TransferFunction& controller,
                                  const lti::TransferFunction& prefilter, double sample_time,
                                  const Saturation& limits, const TfRealizationOptions& options = {});

// The gain-crossover frequency of the loop L(jw) = C(jw) P(jw): the largest w
// in [w_min, w_max] with |L(jw)| = 1 (log grid + bisection); 0 when |L| < 1
// everywhere on the grid, w_max when |L| > 1 everywhere.
double GainCrossoverFrequency(const lti::TransferFunction& plant,
                              const lti::TransferFunction& controller, double w_min, double w_max);

// ---------------------------------------------------------------------------
// Cascaded second-order sections, for the code generator:
//
//   H(z) = gain * prod_k (b0 + b1 z^-1 + b2 z^-2) / (1 + a1 z^-1 + a2 z^-2)
//
// Poles are grouped in conjugate pairs (real poles two by two, by decreasing
// modulus), ordered from the pole pair nearest the unit circle; each section
// takes the zero group nearest its poles; the relative degree of H in z
// appears as delay factors z^-1 in the numerators. Every numerator's first
// non-zero coefficient is 1 (the gain carries the scale). The SOS form is the
// LINEAR controller: it has no anti-windup (use the DiscreteController for a
// controller with an integrator).
struct SecondOrderSection {
  double b0 = 1.0, b1 = 0.0, b2 = 0.0;
  double a1 = 0.0, a2 = 0.0;
};

struct SosCascade {
  double gain = 1.0;
  std::vector<SecondOrderSection> sections;  // empty for a constant H
};

// SISO, proper. Throws NumericalError when a pole or zero has no conjugate.
SosCascade ToSecondOrderSections(const lti::DiscreteStateSpace& sys);

// H(z) of a cascade at a complex z (tests and plots).
std::complex<double> EvaluateSos(const SosCascade& sos, std::complex<double> z);

struct TfControllerSections {
  SosCascade controller;  // C(z) from e to u
  SosCascade prefilter;   // F_d(z) from r to r_f
};
TfControllerSections SecondOrderSectionsOf(const TfRealization& realization);

}  // namespace qlcc::design
