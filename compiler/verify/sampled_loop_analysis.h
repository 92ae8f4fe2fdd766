#pragma once
// Discrete-time re-check of a design: the linear (unsaturated, v = u) loop
// of the plant sampled by zero-order hold at the controller's sample time T
// and the discrete controller.
//
// Plant: xp_{k+1} = Ad xp_k + Bd v_k, y_k = Cd xp_k  (lti::DiscretizeZoh; with
// a computation delay, its lti::WithOneSampleInputDelay).
// Controller from y to u with its own v = u fed back (r = 0):
//   K(z) = Cc (zI - Ac - Bv Cc)^-1 (By + Bv Dy) + Dy.
// Closed loop (r = 0): [xp; x]_{k+1} = [[Ad + Bd Dy Cd, Bd Cc],
//                                       [(By + Bv Dy) Cd, Ac + Bv Cc]] [xp; x]_k.
// Loop broken at the plant input (the wire from the actuator to the plant is
// cut; the controller still sees its own command, as an observer driven by v
// does): L(z) = -K(z) P(z), closed loop 1 + L = 0.
// Margins from L(e^{j w T}) on a logarithmic grid of w up to the Nyquist
// frequency pi/T, crossings refined by bisection, minima by golden section:
//   phase margin  = min over gain crossovers (|L| = 1) of 180 deg + arg L, wrapped to (-180, 180]
//   delay margin  = min over gain crossovers w_c of the added delay tau whose
//                   phase lag w_c tau first brings arg L to -180 deg:
//                   PM / w_c (PM in rad), or (PM + 2 pi) / w_c when PM < 0 (seconds;
//                   also in samples tau / T); only for a stable loop. A delay
//                   acts here as the phase lag of e^{-j w tau} on L: exact for
//                   whole samples, an approximation between them
//   gain margin   = min over phase crossovers (L real negative) with |L| < 1 of -20 log10 |L| (> 0 dB)
//   lower gain margin = max over phase crossovers with |L| > 1 of -20 log10 |L| (< 0 dB; a
//                   conditionally stable loop, e.g. an unstable plant, loses stability when the
//                   gain drops by that much)
//   modulus margin = min |1 + L| = 1 / max |S| (distance of the Nyquist curve from -1)
//   disk margin   = alpha = min 2 |1 + L| / |1 - L| = 1 / max |(S - T) / 2|: the
//                   balanced disk margin, the largest alpha such that the loop
//                   stays stable for every complex factor f = (1 + d/2) / (1 - d/2)
//                   on the loop with |d| < alpha; it guarantees gain factors
//                   alone in [(2 - alpha) / (2 + alpha), (2 + alpha) / (2 - alpha)]
//                   (the upper one infinite when alpha >= 2), or phase changes
//                   alone up to 2 atan(alpha / 2), combined changes only inside
//                   that disk; never more than the classical margins
// with S = 1 / (1 + L) and T = L / (1 + L) the sensitivity and complementary
// sensitivity at the plant input. A margin with no crossing is +inf (or -inf
// for the lower gain margin). The Nyquist frequency itself counts as a phase
// crossover when L(-1) < 0. Every crossover is listed, not only the one that
// sets the margin.
#include <complex>
#include <vector>

#include <Eigen/Dense>

#include "compiler/controller/discrete_controller.h"
#include "compiler/lti/state_space.h"

namespace qlcc::verify {

struct SampledLoopOptions {
  int frequency_points = 4000;
  double lowest_frequency_fraction = 1e-5;  // grid from this fraction of pi/T up to pi/T
  double stability_tolerance = 0.0;         // stable when max |pole| < 1 - tolerance
  // 1: the command acts one sample late (lti::WithOneSampleInputDelay on the
  // sampled plant; L(z) gains the factor z^-1).
  int computation_delay = 0;
  // Points of the frequency response kept for the plots (a subset of the grid).
  int response_points = 400;
};

// One crossing of |L| = 1.
struct GainCrossover {
  double w_rad_s = 0.0;
  double phase_margin_deg = 0.0;  // 180 deg + arg L, wrapped to (-180, 180]
  double delay_margin_s = 0.0;    // the delay that closes this margin (NaN when unstable)
};

// One crossing of the negative real axis by L.
struct PhaseCrossover {
  double w_rad_s = 0.0;
  double gain_margin_db = 0.0;  // -20 log10 |L|: > 0 an upper margin, < 0 a lower one
};

struct SampledLoopAnalysis {
  Eigen::VectorXcd closed_loop_poles;  // in z
  double max_pole_modulus = 0.0;
  bool stable = false;
  double phase_margin_deg = 0.0;
  double gain_crossover_rad_s = 0.0;  // where the phase margin is (NaN when none)
  double gain_margin_db = 0.0;
  double phase_crossover_rad_s = 0.0;  // where the gain margin is (NaN when none)
  double lower_gain_margin_db = 0.0;
  double lower_phase_crossover_rad_s = 0.0;  // where the lower gain margin is (NaN when none)
  double delay_margin_s = 0.0;               // +inf without a gain crossover, NaN when unstable
  double delay_margin_rad_s = 0.0;           // the crossover that sets it (NaN when none)
  double modulus_margin = 0.0;
  double modulus_margin_rad_s = 0.0;  // where |1 + L| is least
  // The balanced disk margin and what it guarantees (NaN when unstable).
  double disk_margin = 0.0;
  double disk_margin_rad_s = 0.0;
  double disk_gain_margin_lower_db = 0.0;        // 20 log10 (2 - alpha) / (2 + alpha), -inf when alpha >= 2
  double disk_gain_margin_upper_db = 0.0;        // 20 log10 (2 + alpha) / (2 - alpha), +inf when alpha >= 2
  double disk_phase_margin_deg = 0.0;            // 2 atan(alpha / 2)
  std::vector<GainCrossover> gain_crossovers;    // increasing w
  std::vector<PhaseCrossover> phase_crossovers;  // increasing w
  double nyquist_rad_s = 0.0;
  // L(e^{j w T}) on a logarithmic grid up to the Nyquist frequency, for the
  // Bode and Nyquist plots (options.response_points of them).
  std::vector<double> response_w_rad_s;
  std::vector<std::complex<double>> response_loop;
};

// Throws NumericalError if the plant is not SISO or not strictly proper, or
// the controller's sample time is not positive.
SampledLoopAnalysis AnalyzeSampledLoop(const lti::StateSpace& plant,
                                       const DiscreteController& controller,
                                       const SampledLoopOptions& options = {});

// L(e^{j w T}) of the loop above (for plots and tests).
std::complex<double> SampledLoopGain(const lti::StateSpace& plant,
                                     const DiscreteController& controller, double w);

}  // namespace qlcc::verify
