#include "compiler/lti/pole_stability.h"

#include <algorithm>
#include <cmath>

namespace qlcc::lti {

PoleStability ClassifyPoles(const std::vector<std::complex<double>>& poles) {
  double scale = 1.0;
  for (const auto& p : poles) scale = std::max(scale, std::abs(p));
  const double tol = 1e-9 * scale;
  PoleStability s;
  std::vector<std::complex<double>> on_axis;
  for (const auto& p : poles) {
    if (p.real() > tol) {
      ++s.right_half_plane;
    } else if (p.real() >= -tol) {
      ++s.on_axis;
      on_axis.push_back(p);
    }
  }
  for (std::size_t a = 0; a < on_axis.size(); ++a)
    for (std::size_t b = a + 1; b < on_axis.size(); ++b)
      if (std::abs(on_axis[a] - on_axis[b]) <= 1e-6 * scale) s.repeated_on_axis = true;
  return s;
}

}  // namespace qlcc::lti
