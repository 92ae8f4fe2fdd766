#include "compiler/report/report_plots.h"

#include <algorithm>
#include <limits>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "compiler/report/format_number.h"
#include "compiler/report/unit_text.h"

namespace qlcc::report {
namespace {

std::string StepLabel(const StepTrajectory& s) {
  if (!s.label.empty()) return s.label;
  return fmt::format("r#d0#u = {}{}{}", s.r0 > 0 ? "+" : "", FormatNumber(s.r0), s.unit);
}

PlotSeries Series(std::string label, std::vector<double> x, std::vector<double> y,
                  std::size_t max_points) {
  PlotSeries s;
  s.label = std::move(label);
  DecimateSeries(x, y, max_points);
  s.x = std::move(x);
  s.y = std::move(y);
  return s;
}

PlotSeries Points(std::string label, const std::vector<std::complex<double>>& z, Marker marker,
                  int color) {
  PlotSeries s;
  s.label = std::move(label);
  for (const auto& p : z) {
    s.x.push_back(p.real());
    s.y.push_back(p.imag());
  }
  s.line = false;
  s.marker = marker;
  s.color = color;
  return s;
}

// The actuator limits as dashed, labelled lines (u_max first), when given,
// `unit` after each value.
void AddLimitLines(Figure& f, ReferenceLine::Orientation orientation, double u_min, double u_max,
                   const std::string& unit) {
  if (!(u_min < u_max)) return;
  f.reference_lines.push_back({orientation, u_max, "u#dmax#u = " + FormatNumber(u_max) + unit});
  f.reference_lines.push_back({orientation, u_min, "u#dmin#u = " + FormatNumber(u_min) + unit});
}

// One curve of `signal` per comparison run, in the run's colour; the design
// (the first run) wider and drawn last, on top of the others.
void AddComparisonCurves(Figure& f, const ComparisonPlotData& d, const char* name,
                         std::vector<double> ComparisonTrajectory::*signal, std::size_t max_points) {
  for (std::size_t j = 1; j <= d.runs.size(); ++j) {
    const std::size_t i = j % d.runs.size();
    const ComparisonTrajectory& run = d.runs[i];
    const std::vector<double>& values = run.*signal;
    if (values.size() != run.t.size())
      throw PlotError(fmt::format("comparison '{}': t and {} differ in length", run.label, name));
    PlotSeries s = Series(std::string(name) + ", " + run.label, run.t, values, max_points);
    s.color = static_cast<int>(i % 8);
    s.width = i == 0 ? 2.5 : 1.5;
    f.series.push_back(std::move(s));
  }
}

void CheckSameSize(const StepTrajectory& s, const std::vector<double>& v, const char* what) {
  if (v.size() != s.t.size())
    throw PlotError(fmt::format("step '{}': {} has {} samples but t has {}", StepLabel(s), what,
                                v.size(), s.t.size()));
}

}  // namespace

Figure StepResponseFigure(const StepPlotData& d, const std::string& output_unit,
                          const ReportPlotOptions& options) {
  Figure f;
  f.title = "Step response of the saturated loop (simulated)";
  f.x_label = "time t (s)";
  f.y_label = fmt::format("output y ({})", output_unit);
  for (std::size_t i = 0; i < d.steps.size(); ++i) {
    const StepTrajectory& s = d.steps[i];
    CheckSameSize(s, s.y, "y");
    PlotSeries y = Series("y, " + StepLabel(s), s.t, s.y, options.max_points_per_series);
    y.color = static_cast<int>(i % 2);
    f.series.push_back(std::move(y));
    if (!s.r.empty()) {
      CheckSameSize(s, s.r, "r");
      PlotSeries r = Series("r, " + StepLabel(s), s.t, s.r, options.max_points_per_series);
      r.style = LineStyle::kDashed;
      r.width = 1.0;
      r.color = 8;  // grey
      f.series.push_back(std::move(r));
    }
  }
  // The spec envelope of each step: dashed in the limit colour's place
  // among the series (colour 3), labelled once.
  const StepEnvelope& e = d.envelope;
  for (std::size_t i = 0; i < d.steps.size(); ++i) {
    const StepTrajectory& s = d.steps[i];
    if (s.t.empty() || s.r0 == 0.0) continue;
    const double t0 = s.t.front(), t1 = s.t.back();
    if (e.overshoot_pct) {
      PlotSeries o;
      o.label = i == 0 ? "overshoot limit " + FormatNumber(*e.overshoot_pct) + " %" : "";
      o.x = {t0, t1};
      o.y = {s.r0 * (1.0 + *e.overshoot_pct / 100.0), s.r0 * (1.0 + *e.overshoot_pct / 100.0)};
      o.style = LineStyle::kDashed;
      o.width = 1.0;
      o.color = 3;
      f.series.push_back(std::move(o));
    }
    if (e.settling_time_s && *e.settling_time_s < t1) {
      for (double side : {1.0, -1.0}) {
        PlotSeries b;
        b.label = i == 0 && side > 0
                      ? fmt::format("settling band {} % about r0 after {} s", FormatNumber(100.0 * e.settling_band),
                                    FormatNumber(*e.settling_time_s))
                      : "";
        b.x = {*e.settling_time_s, *e.settling_time_s, t1};
        const double edge = s.r0 * (1.0 + side * e.settling_band);
        // From the settling time on: a short tick up to the band's edge, then the edge.
        b.y = {s.r0 * (1.0 + side * 3.0 * e.settling_band), edge, edge};
        b.style = LineStyle::kDotted;
        b.width = 1.0;
        b.color = 5;
        f.series.push_back(std::move(b));
      }
    }
  }
  return f;
}

Figure ControlEffortFigure(const StepPlotData& d, const std::string& input_unit,
                           const ReportPlotOptions& options) {
  Figure f;
  f.title = "Control effort: commanded u and applied v = sat(u)";
  f.x_label = "time t (s)";
  f.y_label = fmt::format("actuator input ({})", input_unit);
  for (std::size_t i = 0; i < d.steps.size(); ++i) {
    const StepTrajectory& s = d.steps[i];
    CheckSameSize(s, s.u, "u");
    // v = sat(u) wide and pale underneath, u thin on top: where they differ
    // the actuator saturates.
    if (!s.v.empty()) {
      CheckSameSize(s, s.v, "v");
      PlotSeries v = Series("v = sat(u), " + StepLabel(s), s.t, s.v, options.max_points_per_series);
      v.color = i % 2 == 0 ? 9 : 10;
      v.width = 5.0;
      f.series.push_back(std::move(v));
    }
    PlotSeries u = Series("u, " + StepLabel(s), s.t, s.u, options.max_points_per_series);
    u.color = static_cast<int>(i % 2);
    f.series.push_back(std::move(u));
  }
  AddLimitLines(f, ReferenceLine::Orientation::kHorizontal, d.u_min, d.u_max, d.u_unit);
  return f;
}

Figure SRootLocusFigure(const RootLocusPlotData& d) {
  Figure f;
  f.title = "S-root locus (roots of 1 + K#de#u G#dC#u G#dP#u = 0, K#de#u = K N(K))";
  f.x_label = "Re(s) (rad/s)";
  f.y_label = "Im(s) (rad/s)";
  f.equal_aspect = true;
  bool first = true;
  for (const auto& branch : d.classical_branches) {
    if (branch.empty()) continue;
    PlotSeries s = Points(first ? "classical root locus" : "", branch, Marker::kNone, 8);
    s.line = true;
    s.style = LineStyle::kDotted;
    s.width = 1.0;
    f.series.push_back(std::move(s));
    first = false;
  }
  first = true;
  for (const auto& branch : d.s_branches) {
    if (branch.empty()) continue;
    PlotSeries s = Points(first ? "S-root locus" : "", branch, Marker::kNone, 0);
    s.line = true;
    s.width = 2.5;
    f.series.push_back(std::move(s));
    first = false;
  }
  // The admissible region's corner -zeta wn +- j wn sqrt(1 - zeta^2).
  std::optional<std::complex<double>> corner;
  if (d.admissible_region) {
    const AdmissibleRegionData& a = *d.admissible_region;
    if (!(a.max_real_part < 0 && a.min_damping > 0 && a.min_damping < 1 && std::isfinite(a.max_real_part)))
      throw PlotError(fmt::format("admissible region Re s <= {}, damping >= {}: needs Re < 0, damping in (0, 1)",
                                  a.max_real_part, a.min_damping));
    const double slope = std::sqrt(1 - a.min_damping * a.min_damping) / a.min_damping;  // |Im| / |Re| on the cone
    corner = std::complex<double>(a.max_real_part, -a.max_real_part * slope);
  }
  // The region that matters and what lies beyond it: the dominant design
  // poles (those within kFarFactor of the slowest; the termination points,
  // else the truncation points, when there are none) and the region's
  // corner, out to the farthest of them; a point more than kFarFactor times
  // farther from the origin (a fast controller pole, the closed-loop root
  // beside it, a termination far up the imaginary axis) leaves the view, its
  // branch clipped at the edge, and its series' legend entry names it.
  constexpr double kFarFactor = 10.0;
  const std::vector<std::complex<double>>& anchors = !d.design_points.empty()        ? d.design_points
                                                     : !d.termination_points.empty() ? d.termination_points
                                                                                     : d.truncation_points;
  double slowest = std::numeric_limits<double>::infinity();
  for (const auto& z : anchors)
    if (std::isfinite(std::abs(z)) && std::abs(z) > 0.0) slowest = std::min(slowest, std::abs(z));
  double dominant = corner ? std::abs(*corner) : 0.0;
  for (const auto& z : anchors)
    if (std::abs(z) <= kFarFactor * slowest) dominant = std::max(dominant, std::abs(z));
  const double cut = dominant > 0.0 ? kFarFactor * dominant : std::numeric_limits<double>::infinity();
  auto far = [&](std::complex<double> z) { return std::isfinite(std::abs(z)) && std::abs(z) > cut; };
  auto labelled = [&](std::string what, const std::vector<std::complex<double>>& points) {
    std::vector<std::string> names;
    int count = 0;
    for (const auto& z : points) {
      if (!far(z)) continue;
      ++count;
      const bool real = std::abs(z.imag()) <= 1e-9 * std::abs(z);
      if (!real && z.imag() < 0.0) continue;  // a pair is named once
      names.push_back(real ? FormatNumber(z.real())
                           : FormatNumber(z.real()) + " #[0x00B1] " + FormatNumber(std::abs(z.imag())) + "j");
    }
    if (count == 0) return what;
    std::string listed;
    for (std::size_t i = 0; i < std::min<std::size_t>(names.size(), 2); ++i) listed += (i ? ", " : "") + names[i];
    if (names.size() > 2) listed += fmt::format(" and {} more", names.size() - 2);
    return what + fmt::format(" ({} beyond the view: {})", count, listed);
  };
  // Each point set drawn with the points in view; one wholly beyond it is
  // named under the x axis instead (a series needs a point).
  std::string beyond_all;
  auto add = [&](const std::string& what, const std::vector<std::complex<double>>& points, Marker marker, int color) {
    std::vector<std::complex<double>> near;
    for (const auto& z : points)
      if (!far(z)) near.push_back(z);
    if (!near.empty()) {
      f.series.push_back(Points(labelled(what, points), near, marker, color));
    } else if (!points.empty()) {
      beyond_all += "; " + labelled(what, points);
    }
  };
  add("open-loop poles", d.open_loop_poles, Marker::kCross, 4);
  add("open-loop zeros", d.open_loop_zeros, Marker::kCircle, 4);
  add("termination (K#de#u#u*#d)", d.termination_points, Marker::kSquare, 1);
  add("truncation (I#d0#u = " + FormatNumber(qlc::kTruncationLevel) + ")", d.truncation_points, Marker::kTriangle, 2);
  add("design poles", d.design_points, Marker::kDiamond, 3);
  f.x_label += beyond_all;
  // The view: what the locus is about (S-branches, poles, zeros, marked
  // points, the region's corner and the imaginary axis, without what lies
  // beyond kFarFactor); the classical branches run on to infinity and are
  // clipped.
  std::vector<std::complex<double>> key;
  for (const auto& b : d.s_branches)
    for (const auto& z : b)
      if (!far(z)) key.push_back(z);
  for (const auto* v : {&d.open_loop_poles, &d.open_loop_zeros, &d.termination_points, &d.truncation_points,
                        &d.design_points})
    for (const auto& z : *v)
      if (!far(z)) key.push_back(z);
  if (corner) {
    key.push_back(*corner);
    key.push_back(std::conj(*corner));
  }
  double x0 = 0.0, x1 = 0.0, y0 = 0.0, y1 = 0.0;  // the imaginary axis is always in view
  for (const auto& z : key) {
    if (!std::isfinite(z.real()) || !std::isfinite(z.imag())) continue;
    x0 = std::min(x0, z.real());
    x1 = std::max(x1, z.real());
    y0 = std::min(y0, z.imag());
    y1 = std::max(y1, z.imag());
  }
  const double pad = 0.08 * std::max({x1 - x0, y1 - y0, 1e-6});
  f.x_range = std::pair{x0 - pad, x1 + pad};
  f.y_range = std::pair{y0 - pad, y1 + pad};
  if (corner) {
    // The boundary: the damping cone's upper ray from far left to the corner,
    // down the line Re s = -zeta wn, the lower ray back out. Far enough left
    // to leave any view (the window only grows for the equal aspect, by at
    // most the other span).
    const AdmissibleRegionData& a = *d.admissible_region;
    const double far = std::min(x0 - pad, a.max_real_part) - 4.0 * std::max(x1 - x0, y1 - y0) - 4.0 * pad;
    const double slope = corner->imag() / -corner->real();
    PlotSeries b;
    b.label = fmt::format("admissible region (Re s #[0x2264] {}, #gz #[0x2265] {})", FormatNumber(a.max_real_part),
                          FormatNumber(a.min_damping));
    b.x = {far, corner->real(), corner->real(), far};
    b.y = {-far * slope, corner->imag(), -corner->imag(), far * slope};
    b.style = LineStyle::kDashed;
    b.width = 1.5;
    b.color = 5;
    f.series.push_back(std::move(b));
  }
  return f;
}

Figure TrackingErrorLocusFigure(const TrackingErrorLocusPlotData& d, const std::string& input_unit,
                                const std::string& output_unit) {
  (void)input_unit;
  if (d.gain.size() != d.mu_e.size())
    throw PlotError(fmt::format("tracking-error locus: {} gains but {} errors", d.gain.size(),
                                d.mu_e.size()));
  Figure f;
  f.title = "Tracking-error locus #gm#de#u(K) = #gm#du#u(K) / (K C#d0#u)";
  f.x_label = "controller gain K on G#dC#u (dimensionless)";
  f.y_label = fmt::format("mean tracking error #gm#de#u ({})", output_unit);
  f.log_x = true;
  PlotSeries s;
  s.label = "#gm#de#u(K)";
  s.width = 2.0;
  s.color = 0;
  for (std::size_t i = 0; i < d.gain.size(); ++i) {
    if (std::isfinite(d.gain[i]) && d.gain[i] > 0 && std::isfinite(d.mu_e[i])) {
      s.x.push_back(d.gain[i]);
      s.y.push_back(d.mu_e[i]);
    }
  }
  if (s.x.empty()) throw PlotError("tracking-error locus has no finite point");
  f.series.push_back(std::move(s));
  auto vline = [&](const std::optional<double>& k, const char* name) {
    if (k && std::isfinite(*k) && *k > 0)
      f.reference_lines.push_back(
          {ReferenceLine::Orientation::kVertical, *k, fmt::format("{} = {}", name, FormatNumber(*k))});
  };
  vline(d.design_gain, "K (design)");
  vline(d.truncation_gain, "K#d0#u");
  vline(d.termination_gain, "K*");
  if (d.permissible_error && std::isfinite(*d.permissible_error) && *d.permissible_error > 0) {
    const std::string e = FormatNumber(*d.permissible_error);
    f.reference_lines.push_back({ReferenceLine::Orientation::kHorizontal, *d.permissible_error,
                                 "|#gm#de#u| = " + e + " (steady-state spec)"});
    f.reference_lines.push_back({ReferenceLine::Orientation::kHorizontal, -*d.permissible_error, ""});
  }
  if (d.reference_mean || d.reference_sigma) {
    std::string cls;
    if (d.reference_mean) cls += "#gm#dr#u = " + FormatNumber(*d.reference_mean);
    if (d.reference_sigma) cls += std::string(cls.empty() ? "" : ", ") + "#gs#dr#u = " + FormatNumber(*d.reference_sigma);
    f.series.front().label += " at " + cls;
  }
  return f;
}

Figure UHistogramFigure(const HistogramPlotData& d, const std::string& input_unit, const std::string& title) {
  if (d.edges.size() != d.counts.size() + 1 || d.counts.empty())
    throw PlotError(fmt::format("histogram: {} edges for {} bins", d.edges.size(), d.counts.size()));
  Figure f;
  f.title = title;
  f.x_label = fmt::format("controller output u ({})", input_unit);
  f.y_label = "probability density (" + UnitQuotient("1", input_unit) + ")";
  double total = 0.0;
  for (std::int64_t c : d.counts) total += static_cast<double>(c);
  if (total <= 0.0) throw PlotError("histogram has no samples");
  PlotSeries bars;
  bars.label = "simulated (histogram)";
  bars.color = 0;
  bars.width = 1.5;
  bars.x.push_back(d.edges.front());
  bars.y.push_back(0.0);
  for (std::size_t i = 0; i < d.counts.size(); ++i) {
    double width = d.edges[i + 1] - d.edges[i];
    if (!(width > 0)) throw PlotError("histogram edges must increase");
    double density = static_cast<double>(d.counts[i]) / (total * width);
    bars.x.insert(bars.x.end(), {d.edges[i], d.edges[i + 1]});
    bars.y.insert(bars.y.end(), {density, density});
  }
  bars.x.push_back(d.edges.back());
  bars.y.push_back(0.0);
  f.series.push_back(std::move(bars));
  if (d.predicted_sigma_u > 0 && std::isfinite(d.predicted_sigma_u)) {
    PlotSeries g;
    g.label = fmt::format("predicted N(#gm#du#u = {}, #gs#du#u = {})", FormatNumber(d.predicted_mu_u),
                          FormatNumber(d.predicted_sigma_u));
    g.color = 1;
    g.width = 2.0;
    const double lo = std::min(d.edges.front(), d.predicted_mu_u - 4 * d.predicted_sigma_u);
    const double hi = std::max(d.edges.back(), d.predicted_mu_u + 4 * d.predicted_sigma_u);
    const int n = 241;
    for (int i = 0; i < n; ++i) {
      double u = lo + (hi - lo) * i / (n - 1);
      double z = (u - d.predicted_mu_u) / d.predicted_sigma_u;
      g.x.push_back(u);
      g.y.push_back(std::exp(-0.5 * z * z) / (d.predicted_sigma_u * std::sqrt(2 * std::numbers::pi)));
    }
    f.series.push_back(std::move(g));
  }
  AddLimitLines(f, ReferenceLine::Orientation::kVertical, d.u_min, d.u_max, d.u_unit);
  return f;
}

namespace {

void CheckLoopResponse(const LoopResponsePlotData& d) {
  if (d.w.size() != d.L.size() || d.w.size() < 2)
    throw PlotError(fmt::format("loop response: {} frequencies and {} values", d.w.size(), d.L.size()));
  for (const std::complex<double>& l : d.L)
    if (!std::isfinite(l.real()) || !std::isfinite(l.imag()) || std::abs(1.0 + l) == 0.0)
      throw PlotError("loop response: L is not finite, or 1 + L = 0, at a frequency of the plot");
}

// In dB, floored at -400 dB (an exact zero of L or T would be -inf).
double Db(std::complex<double> x) { return std::max(-400.0, 20.0 * std::log10(std::abs(x))); }

// Phase in degrees along w, continued without 360-degree jumps.
std::vector<double> UnwrappedDegrees(const std::vector<std::complex<double>>& values) {
  std::vector<double> out;
  double previous = 0.0;
  for (std::size_t i = 0; i < values.size(); ++i) {
    double deg = std::arg(values[i]) * 180.0 / std::numbers::pi;
    if (i > 0) deg += 360.0 * std::round((previous - deg) / 360.0);
    out.push_back(deg);
    previous = deg;
  }
  return out;
}

// S and T from L at each frequency.
struct Sensitivities {
  std::vector<std::complex<double>> S, T;
};
Sensitivities SensitivitiesOf(const LoopResponsePlotData& d) {
  Sensitivities s;
  for (const std::complex<double>& l : d.L) {
    s.S.push_back(1.0 / (1.0 + l));
    s.T.push_back(l / (1.0 + l));
  }
  return s;
}

PlotSeries Curve(std::string label, const std::vector<double>& x, std::vector<double> y, int color) {
  PlotSeries s;
  s.label = std::move(label);
  s.x = x;
  s.y = std::move(y);
  s.color = color;
  return s;
}

template <typename F>
std::vector<double> Map(const std::vector<std::complex<double>>& v, F f) {
  std::vector<double> out;
  out.reserve(v.size());
  for (const std::complex<double>& x : v) out.push_back(f(x));
  return out;
}

}  // namespace

Figure LoopMagnitudeFigure(const LoopResponsePlotData& d) {
  CheckLoopResponse(d);
  const Sensitivities st = SensitivitiesOf(d);
  Figure f;
  f.title = "Bode magnitude of the sampled loop at the plant input";
  f.x_label = "frequency #gw (rad/s)";
  f.y_label = "magnitude (dB)";
  f.log_x = true;
  f.series.push_back(Curve("loop L", d.w, Map(d.L, Db), 0));
  f.series.push_back(Curve("sensitivity S = 1/(1 + L)", d.w, Map(st.S, Db), 1));
  f.series.push_back(Curve("complementary sensitivity T = L/(1 + L)", d.w, Map(st.T, Db), 2));
  // The view: the sensitivities and the loop near 0 dB; a loop gain of
  // +-200 dB at the ends would flatten everything else.
  double lo = 0.0, hi = 0.0;
  for (const auto* v : {&st.S, &st.T})
    for (const std::complex<double>& x : *v) {
      lo = std::min(lo, Db(x));
      hi = std::max(hi, Db(x));
    }
  lo = std::max(lo, -80.0);
  hi = std::max(hi, 20.0);
  f.y_range = std::pair{lo - 0.05 * (hi - lo), hi + 0.05 * (hi - lo)};
  f.reference_lines.push_back({ReferenceLine::Orientation::kHorizontal, 0.0, "0 dB"});
  if (std::isfinite(d.gain_crossover_rad_s))
    f.reference_lines.push_back({ReferenceLine::Orientation::kVertical, d.gain_crossover_rad_s,
                                 "#gw#dc#u = " + FormatNumber(d.gain_crossover_rad_s)});
  return f;
}

Figure LoopPhaseFigure(const LoopResponsePlotData& d) {
  CheckLoopResponse(d);
  const Sensitivities st = SensitivitiesOf(d);
  Figure f;
  f.title = "Bode phase of the sampled loop at the plant input";
  f.x_label = "frequency #gw (rad/s)";
  f.y_label = "phase (deg)";
  f.log_x = true;
  const std::vector<double> phase_l = UnwrappedDegrees(d.L);
  f.series.push_back(Curve("loop L", d.w, phase_l, 0));
  f.series.push_back(Curve("sensitivity S", d.w, UnwrappedDegrees(st.S), 1));
  f.series.push_back(Curve("complementary sensitivity T", d.w, UnwrappedDegrees(st.T), 2));
  // The odd multiples of 180 deg the loop's phase passes: where |L| is read
  // for a gain margin.
  const auto [lo, hi] = std::minmax_element(phase_l.begin(), phase_l.end());
  for (int k = static_cast<int>(std::ceil((*lo - 180.0) / 360.0)); 360.0 * k + 180.0 <= *hi; ++k)
    f.reference_lines.push_back(
        {ReferenceLine::Orientation::kHorizontal, 360.0 * k + 180.0, FormatNumber(360.0 * k + 180.0) + " deg"});
  if (std::isfinite(d.phase_crossover_rad_s))
    f.reference_lines.push_back({ReferenceLine::Orientation::kVertical, d.phase_crossover_rad_s,
                                 "#gw#d180#u = " + FormatNumber(d.phase_crossover_rad_s)});
  return f;
}

Figure NyquistFigure(const LoopResponsePlotData& d) {
  CheckLoopResponse(d);
  Figure f;
  f.title = "Nyquist curve of the sampled loop L(e#uj#gwT#d)";
  f.x_label = "Re L";
  f.y_label = "Im L";
  f.equal_aspect = true;
  PlotSeries positive =
      Points("L, #gw from " + FormatNumber(d.w.front()) + " to the Nyquist frequency", d.L, Marker::kNone, 0);
  positive.line = true;
  positive.width = 2.0;
  f.series.push_back(std::move(positive));
  std::vector<std::complex<double>> mirror;
  for (const std::complex<double>& l : d.L) mirror.push_back(std::conj(l));
  PlotSeries negative = Points("negative #gw (mirror image)", mirror, Marker::kNone, 0);
  negative.line = true;
  negative.style = LineStyle::kDashed;
  negative.width = 1.0;
  f.series.push_back(std::move(negative));
  auto circle = [](std::complex<double> centre, double radius) {
    std::vector<std::complex<double>> c;
    for (int i = 0; i <= 180; ++i) c.push_back(centre + std::polar(radius, 2.0 * std::numbers::pi * i / 180));
    return c;
  };
  PlotSeries unit = Points("unit circle", circle(0.0, 1.0), Marker::kNone, 8);
  unit.line = true;
  unit.style = LineStyle::kDotted;
  unit.width = 1.0;
  f.series.push_back(std::move(unit));
  if (d.stable && std::isfinite(d.modulus_margin) && d.modulus_margin > 0.0) {
    PlotSeries disk = Points("min |1 + L| = " + FormatNumber(d.modulus_margin) + " about -1",
                             circle(-1.0, d.modulus_margin), Marker::kNone, 3);
    disk.line = true;
    disk.style = LineStyle::kDashed;
    disk.width = 1.0;
    f.series.push_back(std::move(disk));
  }
  f.series.push_back(Points("critical point -1", {std::complex<double>(-1.0, 0.0)}, Marker::kCross, 4));
  // The critical region: -1, the origin and the unit circle with room
  // around them, widened to the curve's nearest approach when that is far.
  const double reach = std::max(2.5, 1.5 * (1.0 + (std::isfinite(d.modulus_margin) ? d.modulus_margin : 0.0)));
  f.x_range = std::pair{-1.0 - reach, -1.0 + reach};
  f.y_range = std::pair{-reach, reach};
  return f;
}

Figure ComparisonResponseFigure(const ComparisonPlotData& d, const std::string& output_unit,
                                const ReportPlotOptions& options) {
  Figure f;
  f.title = "The step and the random load together, every controller (simulated)";
  f.x_label = "time t (s)";
  f.y_label = fmt::format("output y ({})", output_unit);
  AddComparisonCurves(f, d, "y", &ComparisonTrajectory::y, options.max_points_per_series);
  if (!d.runs.empty()) {
    if (d.runs.front().r.size() != d.runs.front().t.size())
      throw PlotError(fmt::format("comparison '{}': t and r differ in length", d.runs.front().label));
    // The view: the step with its own size of room on either side; a
    // baseline that wanders further leaves the window (its rms is in the table).
    const double step = d.runs.front().r.empty() ? 0.0 : d.runs.front().r.back();
    if (step != 0.0) f.y_range = std::pair{std::min(0.0, step) - std::abs(step), std::max(0.0, step) + std::abs(step)};
    PlotSeries r = Series("r", d.runs.front().t, d.runs.front().r, options.max_points_per_series);
    r.style = LineStyle::kDashed;
    r.width = 1.0;
    r.color = 8;
    f.series.push_back(std::move(r));
  }
  return f;
}

Figure ComparisonEffortFigure(const ComparisonPlotData& d, const std::string& input_unit,
                              const ReportPlotOptions& options) {
  Figure f;
  f.title = "Commanded u under the step and the random load, every controller";
  f.x_label = "time t (s)";
  f.y_label = fmt::format("controller output u ({})", input_unit);
  AddComparisonCurves(f, d, "u", &ComparisonTrajectory::u, options.max_points_per_series);
  if (d.u_min < d.u_max) {
    const double span = d.u_max - d.u_min;
    f.y_range = std::pair{d.u_min - span, d.u_max + span};
  }
  AddLimitLines(f, ReferenceLine::Orientation::kHorizontal, d.u_min, d.u_max, d.u_unit);
  return f;
}

std::vector<NamedPlot> ReportPlots(const PlotData& data, const ReportPlotOptions& options) {
  std::vector<NamedPlot> plots;
  if (data.step && !data.step->steps.empty()) {
    plots.push_back({"step_response.svg", "Step response (both step signs), saturated loop",
                     StepResponseFigure(*data.step, data.output_unit, options)});
    plots.push_back({"control_effort.svg", "Control effort with the actuator limits",
                     ControlEffortFigure(*data.step, data.input_unit, options)});
  }
  if (data.load_step && !data.load_step->steps.empty()) {
    Figure y = StepResponseFigure(*data.load_step, data.output_unit, options);
    y.title = "Load step response of the saturated loop (simulated)";
    y.x_label = "time after the load step (s)";
    y.y_label = fmt::format("y - level ({})", data.output_unit);
    // One colour per run: there are more than the two signs of a step.
    for (std::size_t i = 0; i < y.series.size(); ++i) y.series[i].color = static_cast<int>(i % 8);
    plots.push_back({"load_step_response.svg", "Load step response: the deviation from the level held", std::move(y)});
    Figure u = ControlEffortFigure(*data.load_step, data.input_unit, options);
    u.title = "Control effort after the load step: commanded u and applied v = sat(u)";
    u.x_label = "time after the load step (s)";
    // Each run's v (wide, underneath) and u in the run's colour.
    for (std::size_t i = 0; i < u.series.size(); ++i) u.series[i].color = static_cast<int>((i / 2) % 8);
    plots.push_back(
        {"load_step_effort.svg", "Control effort after the load step, with the actuator limits", std::move(u)});
  }
  if (data.root_locus) {
    const RootLocusPlotData& r = *data.root_locus;
    if (!r.s_branches.empty() || !r.classical_branches.empty())
      plots.push_back({"s_root_locus.svg", "S-root locus with termination and truncation points",
                       SRootLocusFigure(r)});
  }
  if (data.tracking_error_locus && !data.tracking_error_locus->gain.empty())
    plots.push_back({"tracking_error_locus.svg", "Tracking-error locus",
                     TrackingErrorLocusFigure(*data.tracking_error_locus, data.input_unit,
                                              data.output_unit)});
  if (data.u_histogram && !data.u_histogram->counts.empty())
    plots.push_back({"u_histogram.svg", "Monte Carlo histogram of u against the predicted Gaussian",
                     UHistogramFigure(*data.u_histogram, data.input_unit)});
  if (data.random_u_histogram && !data.random_u_histogram->counts.empty())
    plots.push_back({"random_u_histogram.svg",
                     "Histogram of u under the sensor noise and the random load at rest, against the predicted "
                     "Gaussian",
                     UHistogramFigure(*data.random_u_histogram, data.input_unit,
                                      "Random inputs at rest: distribution of u against the quasilinear Gaussian")});
  if (data.comparison && !data.comparison->runs.empty()) {
    plots.push_back({"comparison_response.svg", "The step and the random load together: y of every controller",
                     ComparisonResponseFigure(*data.comparison, data.output_unit, options)});
    plots.push_back({"comparison_effort.svg",
                     "The step and the random load together: the commanded u of every controller, with the limits",
                     ComparisonEffortFigure(*data.comparison, data.input_unit, options)});
  }
  if (data.loop_response && !data.loop_response->w.empty()) {
    plots.push_back({"loop_bode_magnitude.svg",
                     "Bode magnitude of the loop L, of S and of T (sampled loop, plant input)",
                     LoopMagnitudeFigure(*data.loop_response)});
    plots.push_back(
        {"loop_bode_phase.svg", "Bode phase of the loop L, of S and of T", LoopPhaseFigure(*data.loop_response)});
    plots.push_back({"nyquist.svg", "Nyquist curve of the loop, zoomed on the critical point -1",
                     NyquistFigure(*data.loop_response)});
  }
  return plots;
}

}  // namespace qlcc::report
