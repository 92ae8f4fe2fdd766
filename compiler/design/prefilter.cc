#include "compiler/design/prefilter.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "compiler/lti/numerical_error.h"
#include "compiler/qlc/adjoint_bandwidth.h"

namespace qlcc::design {
namespace {

// |y(t) - 1| of the normalized prototype (wn = 1).
double StepError(double zeta, double t) { return std::abs(qlc::SecondOrderStep(zeta, 1.0, t) - 1.0); }

}  // namespace

double NormalizedSettlingTime(double zeta, double band) {
  if (!(zeta > 0.0 && zeta <= 1.0) || !(band > 0.0 && band < 1.0)) {
    throw NumericalError(fmt::format("settling time: need 0 < zeta <= 1 and 0 < band < 1, got {}, {}",
                                     zeta, band));
  }
  double lo = 0.0, hi = 0.0;
  if (zeta == 1.0) {
    // (1 + t) e^-t decreases monotonically: one crossing.
    hi = 1.0;
    while (StepError(zeta, hi) > band) hi *= 2.0;
  } else {
    const double wd = std::sqrt(1.0 - zeta * zeta);
    // Beyond the envelope bound the error stays inside the band.
    const double t_env = std::max(0.0, std::log(1.0 / (band * wd)) / zeta);
    const double dt = std::min(0.01, 2.0 * std::numbers::pi / wd / 400.0);
    hi = t_env;
    lo = std::max(0.0, hi - dt);
    while (lo > 0.0 && StepError(zeta, lo) <= band) {
      hi = lo;
      lo = std::max(0.0, lo - dt);
    }
    if (StepError(zeta, lo) <= band) return 0.0;  // never left the band (not reached for band < 1)
  }
  for (int i = 0; i < 200 && hi - lo > 1e-14 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (StepError(zeta, mid) > band ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

Prefilter PrefilterOf(double zeta, double wn) {
  Prefilter p;
  p.zeta = zeta;
  p.wn = wn;
  p.tf = lti::MakeTransferFunction(Eigen::VectorXd::Constant(1, wn * wn),
                                   (Eigen::VectorXd(3) << 1.0, 2.0 * zeta * wn, wn * wn).finished());
  p.omega_a = qlc::AdjointBandwidthOf(zeta, wn);
  p.overshoot_pct =
      zeta < 1.0 ? 100.0 * std::exp(-zeta * std::numbers::pi / std::sqrt(1.0 - zeta * zeta)) : 0.0;
  p.settling_time_s = NormalizedSettlingTime(zeta) / wn;
  p.rise_time_s = qlc::NormalizedRiseTime(zeta) / wn;
  return p;
}

Prefilter DesignPrefilter(const PerformanceSpecs& specs, const PrefilterOptions& options) {
  const double f = options.spec_fraction;
  if (!(f > 0.0 && f <= 1.0)) {
    throw NumericalError(fmt::format("pre-filter: spec_fraction must lie in (0, 1], got {}", f));
  }
  if (!specs.settling_time_s && !specs.rise_time_s) {
    throw NumericalError("pre-filter: no settling time or rise time is specified",
                         "give specs.settling_time_s or specs.rise_time_s");
  }
  const double zeta =
      specs.overshoot_pct ? qlc::DampingFromOvershoot(f * *specs.overshoot_pct) : options.default_zeta;
  double wn_settling = 0.0, wn_rise = 0.0;
  if (specs.settling_time_s) {
    if (!(*specs.settling_time_s > 0.0)) throw NumericalError("pre-filter: the settling time must be positive");
    wn_settling = NormalizedSettlingTime(zeta) / (f * *specs.settling_time_s);
  }
  if (specs.rise_time_s) {
    if (!(*specs.rise_time_s > 0.0)) throw NumericalError("pre-filter: the rise time must be positive");
    wn_rise = qlc::NormalizedRiseTime(zeta) / (f * *specs.rise_time_s);
  }
  Prefilter p = PrefilterOf(zeta, std::max(wn_settling, wn_rise));
  p.binding = wn_settling >= wn_rise ? "settling_time" : "rise_time";
  return p;
}

}  // namespace qlcc::design
