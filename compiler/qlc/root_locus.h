#pragma once
// S-root locus of a controller with a free gain, K G_C(s) (qlc-theory.md
// section 5). For each K the quasilinear gain equations give N(K) (every
// solution); the S-poles are the roots of den_C den_P + K_e num_C num_P with
// the effective gain K_e = K N(K), a subset of the classical root locus.
//
//  - Termination gain (symmetric, zero mean): K_e* = lim K N(K) solves
//      K_e* = sqrt(2/pi) alpha / S(K_e*),  S(g) = sigma_r ||F_Omega G_C / (1 + g G_C G_P)||_2
//    (K erf(c/K) -> sqrt(2/pi) alpha / S as K -> inf); no positive solution
//    means K_e* = inf and the locus reaches the zeros.
//  - Truncation point: K0 = min{K : I0(K) = 0.4}, I0(K) = sigma_r / (|1/(K C0) + P0| alpha),
//    and the S-poles there.
//  - Tracking-error locus: mu_e(K) = mu_u(K) / (K C0) at every solution.
//  - Gain calibration: the K that puts the effective gain at K_e (or an
//    S-pole at a chosen point of the classical locus): K erf(c/K) = K_e with
//    c = alpha / (sqrt(2) S(K_e)), N = K_e / K.
// The realization is built once; S is evaluated by Lyapunov equations.
#include <complex>
#include <optional>
#include <vector>

#include <Eigen/Dense>

#include "compiler/qlc/quasilinear_gain.h"
#include "compiler/qlc/quasilinear_loop.h"

namespace qlcc::qlc {

// The amplitude truncation indicator I0 below which truncation is small
// (qlc-theory.md section 5): the level of the truncation point K0, of the
// tf design's truncation constraint and of the reports' reading of I0.
inline constexpr double kTruncationLevel = 0.4;

struct RootLocusOptions {
  int gains = 200;          // log-spaced K
  double gain_min = 0.0;    // 0: 1e-3 times the gain where the locus is stable first (or 1e-3)
  double gain_max = 0.0;    // 0: 1e3 times gain_min's decade span (gain_min * 1e6)
  double truncation_level = kTruncationLevel;
  // Termination search over effective gains up to this factor times gain_max.
  double effective_gain_span = 1e3;
  QuasilinearGainOptions gain = {.grid_points = 24};
};

struct RootLocusPoint {
  double K = 0.0;
  std::vector<double> N;                  // every solution, increasing
  std::vector<double> effective_gain;     // K N
  std::vector<Eigen::VectorXcd> poles;    // S-poles per solution
  std::vector<double> mu_e;               // tracking-error mean per solution
};

struct Truncation {
  double K0 = 0.0;
  double I0 = 0.0;
  std::vector<double> N;
  std::vector<Eigen::VectorXcd> poles;
};

struct RootLocus {
  std::vector<RootLocusPoint> points;
  double termination_gain = 0.0;          // K_e*, +inf when none
  std::vector<double> termination_gains;  // every positive root, increasing
  std::optional<Truncation> truncation;   // none when I0 never reaches the level
};

// Throws NumericalError without a reference, for bad limits, or when the
// loop is unstable for every gain.
RootLocus ComputeRootLocus(const lti::TransferFunction& plant, const lti::TransferFunction& controller,
                           const Saturation& saturation, const RandomSignal& reference,
                           const RootLocusOptions& options = {});

struct GainCalibration {
  double K = 0.0;
  double N = 0.0;
  double effective_gain = 0.0;
};
// K with K N(K) = effective_gain on the symmetric zero-mean locus. Throws
// NumericalError when effective_gain is beyond the termination gain or the
// loop is unstable there.
GainCalibration CalibrateGain(const QuasilinearLoop& loop, const Saturation& saturation, double effective_gain);
// Same for an S-pole at s (a point of the classical root locus: K_e =
// -den(s)/num(s) must be real and positive).
GainCalibration CalibrateGainForPole(const QuasilinearLoop& loop, const Saturation& saturation,
                                     std::complex<double> pole);

// K_e* and every root (see above), on a loop built with the controller G_C.
std::vector<double> TerminationGains(const QuasilinearLoop& loop, const Saturation& saturation,
                                     double effective_gain_max);

}  // namespace qlcc::qlc
