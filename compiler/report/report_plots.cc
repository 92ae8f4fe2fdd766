#include "compiler/report/report_plots.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "compiler/report/format_number.h"

namespace qlcc::report {
namespace {

std::string StepLabel(const StepTrajectory& s) {
  if (!s.label.empty()) return s.label;
  return fmt::format("r#d0#u = {}{}", s.r0 > 0 ? "+" : "", FormatNumber(s.r0));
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
  if (d.u_min < d.u_max) {
    f.reference_lines.push_back({ReferenceLine::Orientation::kHorizontal, d.u_max,
                                 "u#dmax#u = " + FormatNumber(d.u_max)});
    f.reference_lines.push_back({ReferenceLine::Orientation::kHorizontal, d.u_min,
                                 "u#dmin#u = " + FormatNumber(d.u_min)});
  }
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
  if (!d.open_loop_poles.empty())
    f.series.push_back(Points("open-loop poles", d.open_loop_poles, Marker::kCross, 4));
  if (!d.open_loop_zeros.empty())
    f.series.push_back(Points("open-loop zeros", d.open_loop_zeros, Marker::kCircle, 4));
  if (!d.termination_points.empty())
    f.series.push_back(Points("termination (K#de#u#u*)", d.termination_points, Marker::kSquare, 1));
  if (!d.truncation_points.empty())
    f.series.push_back(Points("truncation (I#d0#u = " + FormatNumber(qlc::kTruncationLevel) + ")", d.truncation_points, Marker::kTriangle, 2));
  if (!d.design_points.empty())
    f.series.push_back(Points("design poles", d.design_points, Marker::kDiamond, 3));
  // The view: what the locus is about (S-branches, poles, zeros, marked
  // points, the region's corner and the imaginary axis); the classical
  // branches run on to infinity and are clipped.
  std::vector<std::complex<double>> key;
  for (const auto& b : d.s_branches) key.insert(key.end(), b.begin(), b.end());
  for (const auto* v : {&d.open_loop_poles, &d.open_loop_zeros, &d.termination_points, &d.truncation_points,
                        &d.design_points})
    key.insert(key.end(), v->begin(), v->end());
  std::optional<std::complex<double>> corner;
  if (d.admissible_region) {
    const AdmissibleRegionData& a = *d.admissible_region;
    if (!(a.max_real_part < 0 && a.min_damping > 0 && a.min_damping < 1 && std::isfinite(a.max_real_part)))
      throw PlotError(fmt::format("admissible region Re s <= {}, damping >= {}: needs Re < 0, damping in (0, 1)",
                                  a.max_real_part, a.min_damping));
    const double slope = std::sqrt(1 - a.min_damping * a.min_damping) / a.min_damping;  // |Im| / |Re| on the cone
    corner = std::complex<double>(a.max_real_part, -a.max_real_part * slope);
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
  f.y_label = fmt::format("probability density (1/{})", input_unit);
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
  if (d.u_min < d.u_max) {
    f.reference_lines.push_back({ReferenceLine::Orientation::kVertical, d.u_max,
                                 "u#dmax#u = " + FormatNumber(d.u_max)});
    f.reference_lines.push_back({ReferenceLine::Orientation::kVertical, d.u_min,
                                 "u#dmin#u = " + FormatNumber(d.u_min)});
  }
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
  return plots;
}

}  // namespace qlcc::report
