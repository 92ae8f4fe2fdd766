#include "compiler/design/pole_selection.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <stdexcept>

#include "compiler/qlc/adjoint_bandwidth.h"

namespace qlcc::design {

DominantPair DominantPairFromSpecs(const PerformanceSpecs& specs,
                                   const PoleSelectionOptions& options) {
  DominantPair pair;
  if (!specs.settling_time_s && !specs.rise_time_s) {
    pair.zeta = specs.overshoot_pct
                    ? qlc::DampingFromOvershoot(*specs.overshoot_pct *
                                                options.overshoot_design_fraction)
                    : options.default_zeta;
    pair.wn = options.default_wn;
    pair.wn_from = "default";
    return pair;
  }
  // The qlc engine's prototype choice (adjoint_bandwidth.h), asked for the
  // tightened overshoot so the realised loop keeps a margin.
  std::optional<double> overshoot;
  if (specs.overshoot_pct) overshoot = *specs.overshoot_pct * options.overshoot_design_fraction;
  qlc::AdjointBandwidthOptions ab_options;
  ab_options.default_zeta = options.default_zeta;
  const qlc::AdjointBandwidth ab =
      qlc::ComputeAdjointBandwidth(overshoot, specs.settling_time_s, specs.rise_time_s, ab_options);
  pair.zeta = ab.zeta;
  pair.wn = ab.wn;
  pair.wn_from = ab.binding;
  return pair;
}

Eigen::VectorXcd SelectClosedLoopPoles(const DominantPair& pair, double scale, int count,
                                       const PoleSelectionOptions& options) {
  if (count < 1) throw std::invalid_argument("SelectClosedLoopPoles: count must be >= 1");
  Eigen::VectorXcd poles(count);
  const double wn = pair.wn * scale;
  int next = 0;
  if (count == 1) {
    poles(0) = {-pair.zeta * wn, 0.0};
    return poles;
  }
  const double re = -pair.zeta * wn;
  const double im = wn * std::sqrt(std::max(0.0, 1.0 - pair.zeta * pair.zeta));
  if (im > 0.0) {
    poles(0) = {re, im};
    poles(1) = {re, -im};
  } else {
    // Critically damped or over-damped prototype: two distinct real poles.
    poles(0) = {re, 0.0};
    poles(1) = {1.05 * re, 0.0};
  }
  next = 2;
  for (int i = 0; next < count; ++i, ++next) {
    poles(next) = {-options.far_pole_ratio * (1.0 + 0.1 * i) * wn, 0.0};
  }
  return poles;
}

Eigen::VectorXcd MapPolesToDiscrete(const Eigen::Ref<const Eigen::VectorXcd>& s_poles,
                                    double sample_time) {
  Eigen::VectorXcd z(s_poles.size());
  for (Eigen::Index i = 0; i < s_poles.size(); ++i) z(i) = std::exp(s_poles(i) * sample_time);
  return z;
}

}  // namespace qlcc::design
