#include "compiler/qlc/adjoint_bandwidth.h"

#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "compiler/lti/numerical_error.h"

namespace qlcc::qlc {
namespace {

void CheckPrototype(double zeta, double wn) {
  if (!(zeta > 0.0 && zeta <= 1.0) || !(wn > 0.0) || !std::isfinite(wn)) {
    throw NumericalError(
        fmt::format("adjoint bandwidth: need 0 < zeta <= 1 and wn > 0, got zeta {}, wn {}", zeta, wn));
  }
}

// First time the step response reaches `level` (0 < level < 1). The response
// rises monotonically until its first peak at pi/wd (or forever for zeta = 1).
double FirstCrossing(double zeta, double level) {
  double lo = 0.0;
  double hi = zeta < 1.0 ? std::numbers::pi / std::sqrt(1.0 - zeta * zeta) : 1.0;
  while (SecondOrderStep(zeta, 1.0, hi) < level) hi *= 2.0;  // only for zeta near 1
  for (int i = 0; i < 200 && hi - lo > 1e-15 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (SecondOrderStep(zeta, 1.0, mid) < level ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

double SecondOrderStep(double zeta, double wn, double t) {
  CheckPrototype(zeta, wn);
  const double sigma = zeta * wn;
  if (zeta == 1.0) return 1.0 - (1.0 + wn * t) * std::exp(-wn * t);
  const double wd = wn * std::sqrt(1.0 - zeta * zeta);
  return 1.0 - std::exp(-sigma * t) * (std::cos(wd * t) + sigma / wd * std::sin(wd * t));
}

double AdjointBandwidthOf(double zeta, double wn) {
  CheckPrototype(zeta, wn);
  if (zeta == 1.0) return std::numbers::sqrt2 * wn * std::exp(-1.0);
  const double sigma = zeta * wn;
  const double wd = wn * std::sqrt(1.0 - zeta * zeta);
  return std::numbers::sqrt2 * wn * std::exp(-(sigma / wd) * std::atan(wd / sigma));
}

double DampingFromOvershoot(double overshoot_pct) {
  if (!(overshoot_pct >= 0.0 && overshoot_pct < 100.0)) {
    throw NumericalError(
        fmt::format("adjoint bandwidth: overshoot must lie in [0, 100) %, got {} %", overshoot_pct),
        "give the overshoot in percent");
  }
  if (overshoot_pct == 0.0) return 1.0;
  const double l = std::log(overshoot_pct / 100.0);
  return -l / std::sqrt(std::numbers::pi * std::numbers::pi + l * l);
}

double NormalizedRiseTime(double zeta) {
  CheckPrototype(zeta, 1.0);
  return FirstCrossing(zeta, 0.9) - FirstCrossing(zeta, 0.1);
}

AdjointBandwidth ComputeAdjointBandwidth(std::optional<double> overshoot_pct,
                                         std::optional<double> settling_time_s,
                                         std::optional<double> rise_time_s,
                                         const AdjointBandwidthOptions& options) {
  AdjointBandwidth r;
  r.zeta = overshoot_pct ? DampingFromOvershoot(*overshoot_pct) : options.default_zeta;
  CheckPrototype(r.zeta, 1.0);
  if (!settling_time_s && !rise_time_s) {
    throw NumericalError("adjoint bandwidth: no settling time or rise time is specified",
                         "give specs.settling_time_s or specs.rise_time_s");
  }
  auto check_time = [](double t, const char* what) {
    if (!(t > 0.0) || !std::isfinite(t)) {
      throw NumericalError(fmt::format("adjoint bandwidth: the {} must be positive, got {}", what, t));
    }
  };
  if (settling_time_s) {
    check_time(*settling_time_s, "settling time");
    r.wn_settling = 4.0 / (r.zeta * *settling_time_s);
  }
  if (rise_time_s) {
    check_time(*rise_time_s, "rise time");
    r.wn_rise = NormalizedRiseTime(r.zeta) / *rise_time_s;
  }
  if (r.wn_settling >= r.wn_rise) {
    r.wn = r.wn_settling;
    r.binding = "settling_time";
  } else {
    r.wn = r.wn_rise;
    r.binding = "rise_time";
  }
  r.omega_a = AdjointBandwidthOf(r.zeta, r.wn);
  return r;
}

}  // namespace qlcc::qlc
