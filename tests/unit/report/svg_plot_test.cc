#include "compiler/report/svg_plot.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <thread>

#include <gtest/gtest.h>

#include "tests/unit/report/xml_inspect.h"

namespace qlcc::report {
namespace {

using testing::FindAll;
using testing::ParseXml;
using testing::PolylinePoints;
using testing::PolylinesOfColor;
using testing::SvgTexts;

// y = 1 - exp(-t) cos(2 t): a damped second-order step response.
Figure DampedFigure() {
  Figure f;
  f.title = "damped response";
  f.x_label = "time t (s)";
  f.y_label = "output y (m)";
  PlotSeries s;
  s.label = "y";
  for (int i = 0; i <= 200; ++i) {
    double t = 0.05 * i;
    s.x.push_back(t);
    s.y.push_back(1.0 - std::exp(-t) * std::cos(2 * t));
  }
  f.series.push_back(s);
  f.reference_lines.push_back({ReferenceLine::Orientation::kHorizontal, 1.2, "limit 1.2"});
  return f;
}

bool Contains(const std::vector<std::string>& texts, const std::string& s) {
  for (const auto& t : texts)
    if (t == s) return true;
  return false;
}

TEST(RenderSvg, WellFormedWithSeriesLabelsAndDashedReference) {
  const std::string svg = RenderSvg(DampedFigure());
  auto root = ParseXml(svg);
  ASSERT_EQ(root->name, "svg");
  auto texts = SvgTexts(*root);
  EXPECT_TRUE(Contains(texts, "time t (s)"));
  EXPECT_TRUE(Contains(texts, "output y (m)"));
  EXPECT_TRUE(Contains(texts, "damped response"));
  EXPECT_TRUE(Contains(texts, "limit 1.2"));
  // The series: one polyline in the first series colour through all 201
  // points (plus the short legend sample).
  auto series = PolylinesOfColor(*root, SeriesColors()[0]);
  ASSERT_FALSE(series.empty());
  std::size_t longest = 0;
  for (auto* p : series) longest = std::max(longest, PolylinePoints(*p).size());
  EXPECT_EQ(longest, 201u);
  // The reference line is dashed: PLplot draws each dash as its own short
  // polyline, all at the same height.
  auto dashes = PolylinesOfColor(*root, ReferenceLineColor());
  ASSERT_GT(dashes.size(), 10u);
  const double y0 = PolylinePoints(*dashes[0])[0].second;
  for (auto* d : dashes)
    for (auto [x, y] : PolylinePoints(*d)) EXPECT_DOUBLE_EQ(y, y0);
  // PLplot writes no machine path into the SVG.
  EXPECT_EQ(svg.find("/tmp"), std::string::npos);
  EXPECT_EQ(svg.find("qlcc-plot-"), std::string::npos);
}

TEST(RenderSvg, ByteIdenticalAcrossCalls) {
  EXPECT_EQ(RenderSvg(DampedFigure()), RenderSvg(DampedFigure()));
}

TEST(RenderSvg, BadDataThrowsAndLeavesPlplotUsable) {
  const std::string good = RenderSvg(DampedFigure());
  Figure nan = DampedFigure();
  nan.series[0].y[7] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(RenderSvg(nan), PlotError);
  Figure mismatched = DampedFigure();
  mismatched.series[0].x.pop_back();
  EXPECT_THROW(RenderSvg(mismatched), PlotError);
  Figure log = DampedFigure();
  log.log_x = true;  // x starts at 0
  EXPECT_THROW(RenderSvg(log), PlotError);
  EXPECT_THROW(RenderSvg(Figure{}), PlotError);
  Figure color = DampedFigure();
  color.series[0].color = 99;
  EXPECT_THROW(RenderSvg(color), PlotError);
  EXPECT_EQ(RenderSvg(DampedFigure()), good);
}

TEST(RenderSvg, ConcurrentCallsAreSerialisedAndIdentical) {
  const std::string expected = RenderSvg(DampedFigure());
  std::string a, b;
  std::thread ta([&] { a = RenderSvg(DampedFigure()); });
  std::thread tb([&] { b = RenderSvg(DampedFigure()); });
  ta.join();
  tb.join();
  EXPECT_EQ(a, expected);
  EXPECT_EQ(b, expected);
}

TEST(RenderSvg, DegenerateRangeAndMarkersOnly) {
  Figure f;
  f.title = "one point";
  f.x_label = "Re(s) (rad/s)";
  f.y_label = "Im(s) (rad/s)";
  f.equal_aspect = true;
  PlotSeries p;
  p.label = "pole";
  p.x = {-2.0};
  p.y = {0.0};
  p.line = false;
  p.marker = Marker::kCross;
  f.series.push_back(p);
  auto root = ParseXml(RenderSvg(f));
  int crosses = 0;
  for (const auto& t : SvgTexts(*root)) crosses += t == "\xC3\x97";
  EXPECT_EQ(crosses, 2);  // the point and the legend's sample
}

TEST(DecimateSeries, KeepsEndpointsAndPeakWithinBudget) {
  std::vector<double> x, y;
  const int n = 100000;
  for (int i = 0; i < n; ++i) {
    x.push_back(i * 1e-4);
    y.push_back(std::sin(2 * std::numbers::pi * x.back()) + (i == 31337 ? 5.0 : 0.0));
  }
  std::vector<double> x0 = x, y0 = y;
  DecimateSeries(x, y, 1000);
  ASSERT_EQ(x.size(), y.size());
  EXPECT_LE(x.size(), 1000u);
  EXPECT_GT(x.size(), 900u);
  EXPECT_EQ(x.front(), x0.front());
  EXPECT_EQ(x.back(), x0.back());
  EXPECT_EQ(*std::max_element(y.begin(), y.end()), *std::max_element(y0.begin(), y0.end()));
  EXPECT_EQ(*std::min_element(y.begin(), y.end()), *std::min_element(y0.begin(), y0.end()));
  EXPECT_TRUE(std::is_sorted(x.begin(), x.end()));
  std::vector<double> small = {1, 2, 3}, small_y = {1, 2, 3};
  DecimateSeries(small, small_y, 1000);
  EXPECT_EQ(small.size(), 3u);
}

}  // namespace
}  // namespace qlcc::report
