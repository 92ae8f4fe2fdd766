#pragma once
// Stability of a continuous system from its poles, with the tolerances its
// computed poles need: a pole within 1e-9 of the largest modulus (at least 1)
// of the imaginary axis is on it (an integrator computed as 1e-17), and two
// poles on the axis within 1e-6 of it are one repeated pole (a repeated root
// is accurate only to about sqrt(eps)), which grows without bound.
#include <complex>
#include <vector>

namespace qlcc::lti {

struct PoleStability {
  int right_half_plane = 0;  // Re > 0
  int on_axis = 0;
  bool repeated_on_axis = false;
  // Every pole with Re < 0.
  bool asymptotically_stable() const { return right_half_plane == 0 && on_axis == 0; }
  // A pole with Re > 0, or a repeated one on the axis.
  bool unstable() const { return right_half_plane > 0 || repeated_on_axis; }
};

PoleStability ClassifyPoles(const std::vector<std::complex<double>>& poles);

}  // namespace qlcc::lti
