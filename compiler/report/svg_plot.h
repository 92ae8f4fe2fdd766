#pragma once
// A small 2-D line plot rendered to an SVG string with PLplot's svg driver
// (compiler/report/README.md says why PLplot).
//
// The figure is plain data: series (polylines or markers), labelled dashed
// reference lines (actuator limits, termination gains) and axis labels. The
// SVG is byte-identical for identical figures (checked by the tests): PLplot
// writes no version, date or file name into it.
//
// PLplot keeps global state (the current stream, its colour maps, the abort
// handler), so every call is serialised by one process-wide mutex and renders
// on a stream of its own, which is ended (plend1) on every path, including
// exceptions. Input is validated before PLplot sees it, because PLplot's own
// fatal errors call exit().
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace qlcc::report {

// A plot that cannot be drawn: bad data (non-finite, mismatched sizes) or a
// PLplot failure. A bug in the caller or the environment, never the spec's.
class PlotError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// PLplot cannot draw at all here (its svg driver is not installed or not
// found): the installation's fault, reported as such, never with a prompt.
class PlotDeviceError : public PlotError {
 public:
  using PlotError::PlotError;
};

enum class LineStyle { kSolid, kDashed, kDotted };
enum class Marker { kNone, kCross, kCircle, kSquare, kTriangle, kDiamond };

struct PlotSeries {
  std::string label;  // legend entry; "" = none
  std::vector<double> x;
  std::vector<double> y;
  LineStyle style = LineStyle::kSolid;
  bool line = true;               // draw the polyline
  Marker marker = Marker::kNone;  // and/or a glyph at every point
  double width = 1.5;
  // Index into SeriesColors(); -1 = the next unused one in order.
  int color = -1;
};

// A dashed, labelled line across the whole plot at x = value (vertical) or
// y = value (horizontal); drawn in the limit colour.
struct ReferenceLine {
  enum class Orientation { kHorizontal, kVertical };
  Orientation orientation = Orientation::kHorizontal;
  double value = 0.0;
  std::string label;
};

struct Figure {
  std::string title;
  std::string x_label;  // with the unit, e.g. "time t (s)"
  std::string y_label;
  bool log_x = false;  // x must then be > 0 (points at x <= 0 are an error)
  // Axis ranges; when absent, the data and reference lines plus a 5 % margin.
  std::optional<std::pair<double, double>> x_range;
  std::optional<std::pair<double, double>> y_range;
  bool equal_aspect = false;  // same scale on both axes (root loci)
  std::vector<PlotSeries> series;
  std::vector<ReferenceLine> reference_lines;
  int width_pt = 900;
  int height_pt = 500;
};

// Stroke colours as PLplot writes them into the SVG ("#1F77B4"), so that
// tests can find a series by its colour.
const std::vector<std::string>& SeriesColors();
const std::string& ReferenceLineColor();

// Throws PlotError on empty or non-finite data, mismatched x/y sizes, x <= 0
// on a log axis, or a PLplot failure.
std::string RenderSvg(const Figure& figure);

// At most max_points points, keeping the first and the last and, in each of
// the buckets between, the points with the smallest and largest y (so peaks
// survive). Deterministic. For long simulated trajectories.
void DecimateSeries(std::vector<double>& x, std::vector<double>& y, std::size_t max_points);

}  // namespace qlcc::report
