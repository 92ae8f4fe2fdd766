#include "compiler/verify/step_metrics.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

#include "compiler/lti/non_finite.h"

namespace qlcc::verify {

namespace {

// First time yn reaches `level` (from below, yn starting under it): linear
// interpolation between the bracketing samples.
double FirstCrossing(const std::vector<double>& t, const std::vector<double>& yn, double level) {
  for (std::size_t i = 0; i < yn.size(); ++i) {
    if (yn[i] >= level) {
      if (i == 0) return t[0];
      const double f = (level - yn[i - 1]) / (yn[i] - yn[i - 1]);
      return t[i - 1] + f * (t[i] - t[i - 1]);
    }
  }
  return kInf;
}

}  // namespace

StepResponseMetrics ComputeStepResponseMetrics(const std::vector<double>& t,
                                               const std::vector<double>& y, double y0,
                                               double step, const StepMetricsOptions& options) {
  assert(t.size() == y.size() && t.size() >= 2 && step != 0.0);
  const std::size_t n = t.size();
  std::vector<double> yn(n);
  for (std::size_t i = 0; i < n; ++i) yn[i] = (y[i] - y0) / step;

  StepResponseMetrics m;
  const double t_window = t.back() - options.final_window * (t.back() - t.front());
  double sum = 0.0;
  int count = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (t[i] >= t_window) {
      sum += yn[i];
      ++count;
    }
  }
  m.final_value = sum / std::max(count, 1);
  m.steady_state_error = std::abs(1.0 - m.final_value);

  const auto peak = std::max_element(yn.begin(), yn.end());
  m.peak_value = *peak;
  m.peak_time_s = t[static_cast<std::size_t>(peak - yn.begin())];
  const double scale = std::abs(m.final_value);
  if (!(scale > 0.0)) {
    // No response at all: nothing is relative to a zero final value.
    m.overshoot_pct = kInf;
    m.settling_time_s = kInf;
    m.rise_time_s = kInf;
    return m;
  }
  m.overshoot_pct = 100.0 * std::max(0.0, m.peak_value - m.final_value) / scale;

  const double band = options.settling_band * scale;
  std::size_t last_out = n;  // n: never outside the band
  for (std::size_t i = n; i-- > 0;) {
    if (std::abs(yn[i] - m.final_value) > band) {
      last_out = i;
      break;
    }
  }
  if (last_out == n) {
    m.settled = true;
    m.settling_time_s = t[0];
  } else if (last_out == n - 1) {
    m.settled = false;
    m.settling_time_s = kInf;
  } else {
    m.settled = true;
    const double d0 = yn[last_out] - m.final_value, d1 = yn[last_out + 1] - m.final_value;
    const double level = d0 > 0.0 ? band : -band;
    const double f = (d0 - level) / (d0 - d1);
    m.settling_time_s = t[last_out] + f * (t[last_out + 1] - t[last_out]);
  }

  if (m.final_value > 0.0) {
    const double t_low = FirstCrossing(t, yn, options.rise_low * m.final_value);
    const double t_high = FirstCrossing(t, yn, options.rise_high * m.final_value);
    m.rise_time_s = std::isfinite(t_high) ? t_high - t_low : kInf;
  } else {
    m.rise_time_s = kInf;  // moved away from the target
  }
  return m;
}

EffortMetrics ComputeEffortMetrics(const std::vector<double>& u, const Saturation& limits) {
  EffortMetrics e;
  if (u.empty()) return e;
  e.min_u = *std::min_element(u.begin(), u.end());
  e.max_u = *std::max_element(u.begin(), u.end());
  e.max_abs_u = std::max(std::abs(e.min_u), std::abs(e.max_u));
  std::size_t out = 0;
  for (double x : u)
    if (x < limits.min || x > limits.max) ++out;
  e.saturated_fraction = static_cast<double>(out) / static_cast<double>(u.size());
  double usage = 0.0;
  if (limits.max > 0.0) usage = std::max(usage, e.max_u / limits.max);
  if (limits.min < 0.0) usage = std::max(usage, e.min_u / limits.min);
  e.limit_usage = usage;
  return e;
}

}  // namespace qlcc::verify
