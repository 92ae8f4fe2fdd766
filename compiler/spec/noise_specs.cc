#include "compiler/spec/spec.h"

namespace qlcc {

std::optional<double> SigmaULimit(const NoiseSpecs& specs, const Saturation& saturation) {
  if (specs.sigma_u) return specs.sigma_u;
  if (specs.sigma_u_pct) return *specs.sigma_u_pct / 100.0 * 0.5 * (saturation.max - saturation.min);
  return std::nullopt;
}

}  // namespace qlcc
