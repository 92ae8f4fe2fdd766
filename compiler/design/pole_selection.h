#pragma once
// Closed-loop pole selection from step-response specs (qlc-theory.md section 4).
//
// The dominant pair is the second-order prototype F_d(s) = wn^2/(s^2 + 2 zeta wn s + wn^2)
// chosen by the qlc engine (qlc/adjoint_bandwidth.h: zeta from the overshoot,
// wn the smallest that meets the 2 % settling and the exact 10-90 % rise time),
// asked for `overshoot_design_fraction` of the overshoot spec. The remaining
// closed-loop poles are real, at `far_pole_ratio` (1, 1.1, 1.2, ...) times wn,
// distinct so that the single-input pole placement stays well conditioned.
// Every pole is multiplied by one speed parameter `scale`: the design searches
// scale for the fastest loop that keeps the effort inside the limits.
#include <string>

#include <Eigen/Dense>

#include "compiler/spec/spec.h"

namespace qlcc::design {

struct PoleSelectionOptions {
  // The prototype is designed for this fraction of the overshoot spec, so
  // that the extra poles and the sampling leave margin.
  double overshoot_design_fraction = 0.8;
  // Damping used when no overshoot is specified.
  double default_zeta = 0.70710678118654752;
  // Extra (non-dominant) poles at far_pole_ratio * wn, then * 1.1, 1.2, ...
  double far_pole_ratio = 3.0;
  // Natural frequency used when no transient spec is given (rad/s).
  double default_wn = 1.0;
};

struct DominantPair {
  double zeta = 0.0;
  double wn = 0.0;  // rad/s, at scale 1
  // Which spec fixed wn: "settling_time", "rise_time" or "default".
  std::string wn_from = "default";
};

// Throws NumericalError (from the qlc engine) for a non-positive time or an
// overshoot outside [0, 100) %.
DominantPair DominantPairFromSpecs(const PerformanceSpecs& specs,
                                   const PoleSelectionOptions& options = {});

// `count` continuous-time poles (count >= 1): the pair (-zeta wn +- i wn
// sqrt(1 - zeta^2)) * scale first (one real pole -zeta wn scale when count = 1),
// then the extra real poles. Conjugates adjacent, positive imaginary part first.
Eigen::VectorXcd SelectClosedLoopPoles(const DominantPair& pair, double scale, int count,
                                       const PoleSelectionOptions& options = {});

// z = exp(s T), elementwise.
Eigen::VectorXcd MapPolesToDiscrete(const Eigen::Ref<const Eigen::VectorXcd>& s_poles,
                                    double sample_time);

}  // namespace qlcc::design
