#include "compiler/verify/hold_analysis.h"

#include <algorithm>
#include <cmath>

namespace qlcc::verify {
namespace {

double PeakToPeak(const std::vector<double>& t, const std::vector<double>& x, double from, double to) {
  double lo = INFINITY, hi = -INFINITY;
  for (std::size_t i = 0; i < t.size() && i < x.size(); ++i) {
    if (t[i] < from || t[i] > to) continue;
    lo = std::min(lo, x[i]);
    hi = std::max(hi, x[i]);
  }
  return hi >= lo ? hi - lo : 0.0;
}

}  // namespace

HoldFigures AnalyzeHold(const std::vector<double>& t, const std::vector<double>& u, const std::vector<double>& t_fine,
                        const std::vector<double>& y_fine, double t_begin, double command_resolution,
                        const Saturation& limits, double y_tolerance) {
  HoldFigures h;
  if (t.empty()) return h;
  h.end_s = t_fine.empty() ? t.back() : t_fine.back();
  h.start_s = t_begin + 0.5 * (h.end_s - t_begin);
  const double third_quarter = h.start_s + 0.5 * (h.end_s - h.start_s);
  h.peak_to_peak_u = PeakToPeak(t, u, h.start_s, h.end_s);
  h.peak_to_peak_y = PeakToPeak(t_fine, y_fine, h.start_s, h.end_s);
  const double early = PeakToPeak(t, u, h.start_s, third_quarter);
  const double late = PeakToPeak(t, u, third_quarter, h.end_s);
  h.dither_u = 2.0 * command_resolution + 1e-9 * (limits.max - limits.min);
  h.limit_cycle = late > h.dither_u && late > 0.5 * early;
  h.y_tolerance = y_tolerance;
  h.u_tolerance = h.dither_u + 0.01 * (limits.max - limits.min);
  const double late_y = PeakToPeak(t_fine, y_fine, third_quarter, h.end_s);
  h.met = late_y <= h.y_tolerance &&
          (!h.limit_cycle || (h.peak_to_peak_y <= h.y_tolerance && h.peak_to_peak_u <= h.u_tolerance));

  // Upward crossings of the mean, with a hysteresis of half the tolerance.
  double sum = 0.0;
  int count = 0;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] >= h.start_s) sum += u[i], ++count;
  const double mean = count ? sum / count : 0.0;
  const double band = 0.5 * h.dither_u;
  bool below = false;
  double first = 0.0, last = 0.0;
  int crossings = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] < h.start_s) continue;
    if (u[i] < mean - band) below = true;
    if (below && u[i] > mean + band) {
      below = false;
      if (crossings == 0) first = t[i];
      last = t[i];
      ++crossings;
    }
  }
  if (crossings >= 2) h.period_s = (last - first) / (crossings - 1);
  return h;
}

}  // namespace qlcc::verify
