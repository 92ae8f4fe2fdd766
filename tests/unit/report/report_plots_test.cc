#include "compiler/report/report_plots.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <set>

#include <gtest/gtest.h>

#include "tests/unit/report/sample_report.h"
#include "tests/unit/report/xml_inspect.h"

namespace qlcc::report {
namespace {

using testing::ParseXml;
using testing::PolylinePoints;
using testing::PolylinesOfColor;
using testing::SvgTexts;

bool HasText(const testing::XmlElement& root, const std::string& s) {
  for (const auto& t : SvgTexts(root))
    if (t == s) return true;
  return false;
}

int CountText(const testing::XmlElement& root, const std::string& s) {
  int n = 0;
  for (const auto& t : SvgTexts(root)) n += t == s;
  return n;
}

TEST(ControlEffortFigure, LimitsDashedAndLabelledAboveAndBelowTheData) {
  const auto& sample = testing::GoodSample();
  const std::string svg = RenderSvg(ControlEffortFigure(*sample.plots.step, sample.plots.input_unit));
  auto root = ParseXml(svg);
  EXPECT_TRUE(HasText(*root, "time t (s)"));
  EXPECT_TRUE(HasText(*root, "actuator input (input units)"));
  // "u#dmax#u = 5": PLplot writes the subscript as a nested tspan.
  EXPECT_TRUE(HasText(*root, "umax = 5"));
  EXPECT_TRUE(HasText(*root, "umin = -5"));
  // Two dashed horizontal lines (many dash polylines at two heights); SVG y
  // is flipped by the group transform, so u_max has the larger y.
  std::set<double> heights;
  auto dashes = PolylinesOfColor(*root, ReferenceLineColor());
  ASSERT_GT(dashes.size(), 20u);
  for (auto* d : dashes) {
    auto pts = PolylinePoints(*d);
    ASSERT_EQ(pts.size(), 2u);
    EXPECT_DOUBLE_EQ(pts[0].second, pts[1].second);
    heights.insert(pts[0].second);
  }
  ASSERT_EQ(heights.size(), 2u);
  // u of the positive step (colour 0) peaks at 90 % of u_max (the design's
  // effort margin): its highest SVG point lies between the two limit lines.
  double top = -1e300;
  for (auto* p : PolylinesOfColor(*root, SeriesColors()[0]))
    for (auto [x, y] : PolylinePoints(*p)) top = std::max(top, y);
  EXPECT_LT(top, *heights.rbegin());
  EXPECT_GT(top, *heights.begin());
  // u and v for both steps: colours 0, 1 (u) and the pale 9, 10 (v).
  for (int c : {0, 1, 9, 10}) EXPECT_FALSE(PolylinesOfColor(*root, SeriesColors()[c]).empty()) << c;
}

TEST(StepResponseFigure, BothSignsAndReferences) {
  const auto& sample = testing::GoodSample();
  auto root = ParseXml(RenderSvg(StepResponseFigure(*sample.plots.step, sample.plots.output_unit)));
  EXPECT_TRUE(HasText(*root, "output y (output units)"));
  EXPECT_TRUE(HasText(*root, "y, r0 = +2"));
  EXPECT_TRUE(HasText(*root, "y, r0 = -2"));
  EXPECT_FALSE(PolylinesOfColor(*root, SeriesColors()[0]).empty());
  EXPECT_FALSE(PolylinesOfColor(*root, SeriesColors()[1]).empty());
  EXPECT_FALSE(PolylinesOfColor(*root, SeriesColors()[8]).empty());  // r, dashed grey
}

// The spec envelope: for each step r0, the overshoot limit at
// r0 (1 + overshoot / 100) over the whole run and the band r0 (1 +- 2 %)
// from the settling time on; labelled once.
TEST(StepResponseFigure, SpecEnvelopeOfEachStep) {
  StepPlotData d;
  for (double r0 : {2.0, -1.0}) {
    StepTrajectory s;
    s.r0 = r0;
    s.t = {0.0, 0.5, 1.0};
    s.y = {0.0, 1.1 * r0, r0};
    d.steps.push_back(s);
  }
  d.envelope.overshoot_pct = 10.0;
  d.envelope.settling_time_s = 0.4;
  const Figure f = StepResponseFigure(d, "mm");
  std::vector<double> overshoot_levels, band_edges;
  int labelled = 0;
  for (const PlotSeries& s : f.series) {
    if (s.color == 3) overshoot_levels.push_back(s.y.front());
    if (s.color == 5) {
      EXPECT_EQ(s.x.front(), 0.4);
      EXPECT_EQ(s.x.back(), 1.0);
      band_edges.push_back(s.y.back());
    }
    labelled += !s.label.empty() && (s.color == 3 || s.color == 5);
  }
  EXPECT_EQ(overshoot_levels, (std::vector<double>{2.0 * 1.1, -1.0 * 1.1}));
  EXPECT_EQ(band_edges, (std::vector<double>{2.0 * 1.02, 2.0 * 0.98, -1.0 * 1.02, -1.0 * 0.98}));
  EXPECT_EQ(labelled, 2);
  auto root = ParseXml(RenderSvg(f));
  EXPECT_TRUE(HasText(*root, "overshoot limit 10 %"));
  EXPECT_TRUE(HasText(*root, "settling band 2 % about r0 after 0.4 s"));
  d.envelope = {};
  EXPECT_EQ(StepResponseFigure(d, "mm").series.size(), 2u);  // the two y, no r given
}

TEST(SRootLocusFigure, MarksTerminationTruncationPolesAndZeros) {
  RootLocusPlotData locus = *testing::WithLoci({}).root_locus;
  locus.truncation_points = {locus.s_branches[0][100], locus.s_branches[1][100]};
  auto root = ParseXml(RenderSvg(SRootLocusFigure(locus)));
  EXPECT_TRUE(HasText(*root, "Re(s) (rad/s)"));
  EXPECT_TRUE(HasText(*root, "Im(s) (rad/s)"));
  // One glyph per point plus one in the legend.
  EXPECT_EQ(CountText(*root, "\xE2\x96\xA0"), static_cast<int>(locus.termination_points.size()) + 1);  // square
  EXPECT_EQ(CountText(*root, "\xE2\x96\xB2"), 3);                                                     // triangle
  EXPECT_EQ(CountText(*root, "\xC3\x97"), 3 + 1);  // poles 0, -0.2 +- 0.98j
  EXPECT_EQ(CountText(*root, "\xE2\x97\x8B"), 1 + 1);  // zero -0.5
  EXPECT_TRUE(HasText(*root, "termination (Ke*)"));
  // The S-locus branches (colour 0): three polylines of 200 points each (the
  // legend sample is a 2-point line).
  int branches = 0;
  for (auto* p : PolylinesOfColor(*root, SeriesColors()[0])) branches += PolylinePoints(*p).size() == 200;
  EXPECT_EQ(branches, 3);
}

// A fast controller pole far from what the locus is about (100 times the
// marked points' distance) and the closed-loop root beside it, as a real
// locus has them among its termination and design points: both leave the
// view, each series' legend names what it leaves out, and the markers off
// the view are not drawn. A locus whose only zero is far still renders, the
// zero named under the x axis.
TEST(SRootLocusFigure, FarPolesLeaveTheViewAndAreNamed) {
  RootLocusPlotData locus = *testing::WithLoci({}).root_locus;
  double reach = 0.0;
  for (const auto* v : {&locus.termination_points, &locus.truncation_points, &locus.design_points})
    for (const auto& z : *v) reach = std::max(reach, std::abs(z));
  ASSERT_GT(reach, 0.0);
  const double far = -100.0 * reach;
  const std::size_t near_poles = locus.open_loop_poles.size();
  locus.open_loop_poles.push_back({far, 0.0});
  locus.termination_points.push_back({1.01 * far, 0.0});
  locus.design_points.push_back({1.02 * far, 0.0});
  locus.s_branches.push_back({{far, 0.0}, {1.01 * far, 0.0}});
  const Figure f = SRootLocusFigure(locus);
  ASSERT_TRUE(f.x_range.has_value());
  EXPECT_GT(f.x_range->first, 0.2 * far) << "the view still reaches the far pole";
  std::set<std::string> labels;
  for (const PlotSeries& s : f.series) labels.insert(s.label);
  EXPECT_TRUE(labels.contains("open-loop poles (1 beyond the view: " + FormatNumber(far) + ")"));
  EXPECT_TRUE(labels.contains("termination (K#de#u#u*#d) (1 beyond the view: " + FormatNumber(1.01 * far) + ")"));
  EXPECT_TRUE(labels.contains("design poles (1 beyond the view: " + FormatNumber(1.02 * far) + ")"));
  auto root = ParseXml(RenderSvg(f));
  EXPECT_EQ(CountText(*root, "\xC3\x97"), static_cast<int>(near_poles) + 1);  // the near poles and the legend's

  // Without a far point nothing is left out.
  const Figure plain = SRootLocusFigure(*testing::WithLoci({}).root_locus);
  for (const PlotSeries& s : plain.series) EXPECT_EQ(s.label.find("beyond the view"), std::string::npos);

  RootLocusPlotData zeros = *testing::WithLoci({}).root_locus;
  zeros.open_loop_zeros = {{far, 0.0}};
  const Figure only_far = SRootLocusFigure(zeros);
  EXPECT_EQ(only_far.x_label, "Re(s) (rad/s); open-loop zeros (1 beyond the view: " + FormatNumber(far) + ")");
  EXPECT_NO_THROW(RenderSvg(only_far));
}

TEST(SRootLocusFigure, DrawsTheAdmissibleRegionBoundary) {
  RootLocusPlotData locus = *testing::WithLoci({}).root_locus;
  // The seed's prototype 34/(s^2 + 8 s + 34): Re s <= -zeta wn = -4, zeta = 4 / sqrt(34).
  const double zeta = 4.0 / std::sqrt(34.0);
  locus.admissible_region = AdmissibleRegionData{-4.0, zeta};
  const Figure f = SRootLocusFigure(locus);
  const PlotSeries& b = f.series.back();
  ASSERT_EQ(b.x.size(), 4u);
  // The corner: on Re s = -4 and on the damping cone |Im| = |Re| sqrt(1 - zeta^2) / zeta,
  // i.e. the prototype's own poles -4 +- j sqrt(34 - 16) (wd = wn sqrt(1 - zeta^2)).
  EXPECT_DOUBLE_EQ(b.x[1], -4.0);
  EXPECT_NEAR(b.y[1], std::sqrt(18.0), 1e-12);
  EXPECT_NEAR(b.y[2], -std::sqrt(18.0), 1e-12);
  // The far ends stay on the cone (damping exactly zeta) and leave the view.
  for (int i : {0, 3}) {
    EXPECT_NEAR(-b.x[i] / std::hypot(b.x[i], b.y[i]), zeta, 1e-12);
    EXPECT_LT(b.x[i], f.x_range->first);
  }
  // The view holds the corner, the imaginary axis and every S-branch point.
  EXPECT_LT(f.x_range->first, -4.0);
  EXPECT_GT(f.x_range->second, 0.0);
  EXPECT_GT(f.y_range->second, 3.0);
  for (const auto& branch : locus.s_branches)
    for (const auto& z : branch) {
      EXPECT_GE(z.real(), f.x_range->first);
      EXPECT_LE(z.imag(), f.y_range->second);
    }
  auto root = ParseXml(RenderSvg(f));
  EXPECT_TRUE(HasText(*root, "admissible region (Re s \xE2\x89\xA4 -4, \xCE\xB6 \xE2\x89\xA5 0.68599)"));
  EXPECT_FALSE(PolylinesOfColor(*root, SeriesColors()[5]).empty());
  // A region that is not one (Re s <= +1) is refused before PLplot sees it.
  locus.admissible_region = AdmissibleRegionData{1.0, zeta};
  EXPECT_THROW(SRootLocusFigure(locus), PlotError);
}

TEST(TrackingErrorLocusFigure, PermissibleBandAndReferenceClass) {
  TrackingErrorLocusPlotData d = *testing::WithLoci({}).tracking_error_locus;
  d.permissible_error = 0.05;
  d.reference_mean = 1.0;
  d.reference_sigma = 0.5;
  const Figure f = TrackingErrorLocusFigure(d, "V", "m");
  int band = 0;
  for (const ReferenceLine& l : f.reference_lines)
    band += l.orientation == ReferenceLine::Orientation::kHorizontal && std::abs(std::abs(l.value) - 0.05) < 1e-15;
  EXPECT_EQ(band, 2);
  auto root = ParseXml(RenderSvg(f));
  EXPECT_TRUE(HasText(*root, "|\xCE\xBC" "e| = 0.05 (steady-state spec)"));
  EXPECT_TRUE(HasText(*root, "\xCE\xBC" "e(K) at \xCE\xBC" "r = 1, \xCF\x83" "r = 0.5"));
}

TEST(UHistogramFigure, DensityIntegratesToOneAndLimitsDrawn) {
  const HistogramPlotData& h = *testing::GoodSample().plots.u_histogram;
  Figure f = UHistogramFigure(h, "V");
  // Area under the histogram step line = 1 (counts / (total width)).
  const PlotSeries& bars = f.series[0];
  double area = 0;
  for (std::size_t i = 1; i + 1 < bars.x.size(); i += 2) area += (bars.x[i + 1] - bars.x[i]) * bars.y[i];
  EXPECT_NEAR(area, 1.0, 1e-12);
  // The Gaussian: trapezoid integral over +-4 sigma and beyond ~ 1.
  const PlotSeries& g = f.series[1];
  double ga = 0;
  for (std::size_t i = 1; i < g.x.size(); ++i) ga += 0.5 * (g.y[i] + g.y[i - 1]) * (g.x[i] - g.x[i - 1]);
  EXPECT_NEAR(ga, 1.0, 1e-3);
  auto root = ParseXml(RenderSvg(f));
  EXPECT_TRUE(HasText(*root, "controller output u (V)"));
  EXPECT_TRUE(HasText(*root, "umax = 5"));
  EXPECT_FALSE(PolylinesOfColor(*root, ReferenceLineColor()).empty());
}

TEST(TrackingErrorLocusFigure, SkipsNonFinitePointsOnTheLogAxis) {
  TrackingErrorLocusPlotData d;
  d.gain = {0.0, 0.1, 1.0, 10.0};
  d.mu_e = {std::numeric_limits<double>::infinity(), 0.9, 0.5, 0.09};
  Figure f = TrackingErrorLocusFigure(d, "V", "m");
  ASSERT_EQ(f.series.size(), 1u);
  EXPECT_EQ(f.series[0].x, (std::vector<double>{0.1, 1.0, 10.0}));
  auto root = ParseXml(RenderSvg(f));
  EXPECT_TRUE(HasText(*root, "mean tracking error \xCE\xBC" "e (m)"));
  d.mu_e.pop_back();
  EXPECT_THROW(TrackingErrorLocusFigure(d, "V", "m"), PlotError);
}

// A loop of three samples' delay, L = 0.5 e^{-3 j w T}: |L| = -6.02 dB at
// every w, |S| = 1 / |1 + L| between 2/3 and 2, the phase of L falls
// linearly to -540 deg at the Nyquist frequency, unwrapped without jumps.
LoopResponsePlotData DelayLoop() {
  LoopResponsePlotData d;
  const double T = 0.01, nyquist = std::numbers::pi / T;
  for (int i = 0; i <= 200; ++i) {
    const double w = nyquist * std::pow(10.0, -3.0 + 3.0 * i / 200);
    d.w.push_back(w);
    d.L.push_back(std::polar(0.5, -3.0 * w * T));
  }
  d.gain_crossover_rad_s = std::numeric_limits<double>::quiet_NaN();
  d.phase_crossover_rad_s = nyquist / 3.0;
  d.modulus_margin = 0.5;
  d.stable = true;
  return d;
}

TEST(LoopResponseFigures, MagnitudesPhasesUnwrappedAndTheCriticalPoint) {
  const LoopResponsePlotData d = DelayLoop();
  const Figure mag = LoopMagnitudeFigure(d);
  ASSERT_EQ(mag.series.size(), 3u);
  for (double y : mag.series[0].y) EXPECT_NEAR(y, 20.0 * std::log10(0.5), 1e-12);
  for (double y : mag.series[1].y) {
    EXPECT_GE(y, 20.0 * std::log10(2.0 / 3.0) - 1e-9);
    EXPECT_LE(y, 20.0 * std::log10(2.0) + 1e-9);
  }
  const Figure phase = LoopPhaseFigure(d);
  const std::vector<double>& p = phase.series[0].y;
  for (std::size_t i = 0; i < p.size(); ++i)
    EXPECT_NEAR(p[i], -3.0 * d.w[i] * 0.01 * 180.0 / std::numbers::pi, 1e-9) << i;
  std::set<double> lines;
  for (const ReferenceLine& l : phase.reference_lines)
    if (l.orientation == ReferenceLine::Orientation::kHorizontal) lines.insert(l.value);
  EXPECT_EQ(lines, (std::set<double>{-540.0, -180.0}));
  const Figure nyquist = NyquistFigure(d);
  ASSERT_TRUE(nyquist.x_range && nyquist.y_range);
  EXPECT_LT(nyquist.x_range->first, -1.0 - 0.5);
  EXPECT_GT(nyquist.x_range->second, 1.0);
  auto root = ParseXml(RenderSvg(nyquist));
  EXPECT_TRUE(HasText(*root, "critical point -1"));
  EXPECT_TRUE(HasText(*root, "min |1 + L| = 0.5 about -1"));
  LoopResponsePlotData bad = d;
  bad.L.pop_back();
  EXPECT_THROW(NyquistFigure(bad), PlotError);
}

TEST(ReportPlots, OnlyThePlotsWithData) {
  PlotData empty;
  EXPECT_TRUE(ReportPlots(empty).empty());
  PlotData all = testing::WithLoci(testing::GoodSample().plots);
  ASSERT_EQ(ReportPlots(all).size(), 8u);
  all.root_locus.reset();
  auto plots = ReportPlots(all);
  ASSERT_EQ(plots.size(), 7u);
  EXPECT_EQ(plots[2].file, "tracking_error_locus.svg");
}

}  // namespace
}  // namespace qlcc::report
