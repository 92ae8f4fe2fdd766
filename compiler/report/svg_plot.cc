#include "compiler/report/svg_plot.h"

#include <plplot.h>

#include <cstdio>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iterator>
#include <mutex>
#include <sstream>

#include <fmt/format.h>

namespace qlcc::report {
namespace {

struct Rgb {
  int r, g, b;
};

// Colour map 0: 0 background, 1 axes and text, 2 grid, 3 reference lines,
// then the series colours (a qualitative palette without red, which is kept
// for the limits).
constexpr int kBackground = 0;
constexpr int kAxis = 1;
constexpr int kGrid = 2;
constexpr int kReference = 3;
constexpr int kFirstSeries = 4;
const Rgb kSeriesRgb[] = {{0x1F, 0x77, 0xB4}, {0xFF, 0x7F, 0x0E}, {0x2C, 0xA0, 0x2C},
                          {0x94, 0x67, 0xBD}, {0x8C, 0x56, 0x4B}, {0x17, 0xBE, 0xCF},
                          {0xBC, 0xBD, 0x22}, {0xE3, 0x77, 0xC2}, {0x7F, 0x7F, 0x7F},
                          // pale blue, pale orange: wide lines under the first two
                          {0xAE, 0xC7, 0xE8}, {0xFF, 0xBB, 0x78}};
constexpr int kSeriesCount = static_cast<int>(std::size(kSeriesRgb));
const Rgb kReferenceRgb = {0xC0, 0x00, 0x00};
const Rgb kAxisRgb = {0x00, 0x00, 0x00};
const Rgb kGridRgb = {0xDD, 0xDD, 0xDD};

std::string Hex(Rgb c) { return fmt::format("#{:02X}{:02X}{:02X}", c.r, c.g, c.b); }

// PLplot is not thread-safe; one plot at a time in the whole process.
std::mutex& PlplotMutex() {
  static std::mutex mutex;
  return mutex;
}

// plabort() messages of the plot being rendered (guarded by PlplotMutex).
std::string* g_abort_message = nullptr;
void RecordAbort(PLCHAR_VECTOR message) {
  if (g_abort_message != nullptr && g_abort_message->empty()) *g_abort_message = message;
}

const char* MarkerGlyph(Marker m) {
  switch (m) {
    case Marker::kCross: return "\xC3\x97";          // U+00D7
    case Marker::kCircle: return "\xE2\x97\x8B";     // U+25CB
    case Marker::kSquare: return "\xE2\x96\xA0";     // U+25A0
    case Marker::kTriangle: return "\xE2\x96\xB2";   // U+25B2
    case Marker::kDiamond: return "\xE2\x97\x86";    // U+25C6
    case Marker::kNone: break;
  }
  return "";
}

void SetLineStyle(LineStyle style) {
  // Dash lengths in micrometres of the page.
  PLINT mark = 0, space = 0;
  switch (style) {
    case LineStyle::kSolid: plstyl(0, &mark, &space); return;
    case LineStyle::kDashed: mark = 4000; space = 2500; break;
    case LineStyle::kDotted: mark = 800; space = 1600; break;
  }
  plstyl(1, &mark, &space);
}

void Validate(const Figure& f) {
  if (f.series.empty() && f.reference_lines.empty())
    throw PlotError(fmt::format("plot '{}' has no data", f.title));
  for (const PlotSeries& s : f.series) {
    if (s.x.size() != s.y.size())
      throw PlotError(fmt::format("plot '{}', series '{}': {} x values but {} y values", f.title,
                                  s.label, s.x.size(), s.y.size()));
    if (s.x.empty())
      throw PlotError(fmt::format("plot '{}', series '{}' is empty", f.title, s.label));
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i]))
        throw PlotError(fmt::format("plot '{}', series '{}': point {} is not finite", f.title,
                                    s.label, i));
      if (f.log_x && s.x[i] <= 0.0)
        throw PlotError(fmt::format("plot '{}', series '{}': x = {} on a logarithmic axis",
                                    f.title, s.label, s.x[i]));
    }
    if (s.color >= kSeriesCount) throw PlotError(fmt::format("colour index {} out of range", s.color));
  }
  for (const ReferenceLine& l : f.reference_lines) {
    if (!std::isfinite(l.value))
      throw PlotError(fmt::format("plot '{}': reference line '{}' is not finite", f.title, l.label));
    if (f.log_x && l.orientation == ReferenceLine::Orientation::kVertical && l.value <= 0.0)
      throw PlotError(fmt::format("plot '{}': vertical line at {} on a logarithmic axis", f.title,
                                  l.value));
  }
  auto check_range = [&](const std::optional<std::pair<double, double>>& r, const char* axis) {
    if (r && !(std::isfinite(r->first) && std::isfinite(r->second) && r->first < r->second))
      throw PlotError(fmt::format("plot '{}': bad {} range", f.title, axis));
  };
  check_range(f.x_range, "x");
  check_range(f.y_range, "y");
  if (f.log_x && f.x_range && f.x_range->first <= 0.0)
    throw PlotError(fmt::format("plot '{}': logarithmic x range must be positive", f.title));
  if (f.width_pt < 100 || f.height_pt < 100) throw PlotError("plot page too small");
}

double WorldX(const Figure& f, double x) { return f.log_x ? std::log10(x) : x; }

// Data range (in world coordinates) plus a margin; a degenerate range is
// widened so that PLplot gets a proper window.
std::pair<double, double> AutoRange(std::vector<double> values) {
  double lo = *std::min_element(values.begin(), values.end());
  double hi = *std::max_element(values.begin(), values.end());
  double span = hi - lo;
  if (span <= 1e-12 * std::max(1.0, std::abs(hi))) {
    double pad = std::max(1.0, std::abs(hi)) * 0.5;
    return {lo - pad, hi + pad};
  }
  return {lo - 0.05 * span, hi + 0.05 * span};
}

struct Window {
  double xmin, xmax, ymin, ymax;
};

// plot_aspect: height / width of the plot area in points.
Window ComputeWindow(const Figure& f, double plot_aspect) {
  std::vector<double> xs, ys;
  for (const PlotSeries& s : f.series) {
    for (double x : s.x) xs.push_back(WorldX(f, x));
    ys.insert(ys.end(), s.y.begin(), s.y.end());
  }
  for (const ReferenceLine& l : f.reference_lines) {
    if (l.orientation == ReferenceLine::Orientation::kHorizontal)
      ys.push_back(l.value);
    else
      xs.push_back(WorldX(f, l.value));
  }
  if (xs.empty()) xs.push_back(0.0);
  if (ys.empty()) ys.push_back(0.0);
  Window w{};
  auto [x0, x1] = f.x_range ? std::pair{WorldX(f, f.x_range->first), WorldX(f, f.x_range->second)}
                            : AutoRange(xs);
  auto [y0, y1] = f.y_range ? *f.y_range : AutoRange(ys);
  w = {x0, x1, y0, y1};
  if (f.equal_aspect) {
    // Same scale on both axes: grow the shorter span around its centre so the
    // plot area (aspect fixed below) is filled.
    double xs_span = w.xmax - w.xmin, ys_span = w.ymax - w.ymin;
    if (ys_span / xs_span < plot_aspect) {
      double c = 0.5 * (w.ymin + w.ymax), half = 0.5 * xs_span * plot_aspect;
      w.ymin = c - half;
      w.ymax = c + half;
    } else {
      double c = 0.5 * (w.xmin + w.xmax), half = 0.5 * ys_span / plot_aspect;
      w.xmin = c - half;
      w.xmax = c + half;
    }
  }
  return w;
}

// PLplot's SVG output, in memory: the driver writes to a memory stream that
// plend1 closes, so a plot never touches the disk (no temporary file to leave
// behind on a signal, nothing truncated by a full disk).
// The file is published only by the output folder's checked writes.
class SvgStream {
 public:
  SvgStream() {
    file_ = open_memstream(&buffer_, &size_);
    if (file_ == nullptr) throw PlotError("cannot open a memory stream for PLplot's output");
  }
  ~SvgStream() {
    if (!closed_ && file_ != nullptr) std::fclose(file_);
    std::free(buffer_);
  }
  SvgStream(const SvgStream&) = delete;
  SvgStream& operator=(const SvgStream&) = delete;
  FILE* file() const { return file_; }
  // PLplot has closed the stream (plend1 fclose()s its output file).
  void MarkClosed() { closed_ = true; }
  std::string Text() const { return buffer_ != nullptr ? std::string(buffer_, size_) : std::string(); }

 private:
  FILE* file_ = nullptr;
  char* buffer_ = nullptr;
  std::size_t size_ = 0;
  bool closed_ = false;
};

// Ends the stream and restores the caller's on every path.
class StreamGuard {
 public:
  explicit StreamGuard(SvgStream& output) : output_(output) {
    plgstrm(&previous_);
    plmkstrm(&stream_);
    if (stream_ < 0) throw PlotError("PLplot: no free plot stream");
  }
  void Init() {
    plinit();
    initialised_ = true;
  }
  ~StreamGuard() {
    if (stream_ >= 0) {
      plend1();  // also frees a stream that was never initialised
      plsstrm(previous_);
    }
    // An initialised stream's driver has closed its output file.
    if (initialised_) output_.MarkClosed();
    plsabort(nullptr);
  }
  StreamGuard(const StreamGuard&) = delete;
  StreamGuard& operator=(const StreamGuard&) = delete;

 private:
  SvgStream& output_;
  PLINT previous_ = 0;
  PLINT stream_ = -1;
  bool initialised_ = false;
};

// PLplot's device "svg" must be loadable: when its driver is missing (a
// PLPLOT_DRV_DIR that points elsewhere, the package not installed), plinit
// would print an interactive device menu on stdout and read the answer from
// stdin. The devices are listed first, and a missing one is an error.
void RequireSvgDevice() {
  const char** menu = nullptr;
  const char** names = nullptr;
  PLINT count = 64;
  std::vector<const char*> menu_buf(count, nullptr), names_buf(count, nullptr);
  menu = menu_buf.data();
  names = names_buf.data();
  // PLplot reports a missing drivers folder through its abort handler, not
  // on stderr: its message goes into the error below.
  std::string plplot_says;
  g_abort_message = &plplot_says;
  plsabort(RecordAbort);
  plgDevs(&menu, &names, &count);
  plsabort(nullptr);
  g_abort_message = nullptr;
  for (PLINT i = 0; i < count; ++i)
    if (names[i] != nullptr && std::string(names[i]) == "svg") return;
  const char* dir = std::getenv("PLPLOT_DRV_DIR");
  throw PlotDeviceError(
      fmt::format("PLplot has no \"svg\" device ({}{}); install PLplot's drivers (Debian: "
                  "libplplot17), or unset PLPLOT_DRV_DIR",
                  dir != nullptr ? fmt::format("PLPLOT_DRV_DIR is {}", dir) : std::string("its drivers were not found"),
                  plplot_says.empty() ? "" : "; PLplot: " + plplot_says));
}

void DrawLegend(const Figure& f, const std::vector<int>& colors) {
  std::vector<PLINT> opt, text_colors, line_colors, line_styles, symbol_colors, symbol_numbers;
  std::vector<PLFLT> line_widths, symbol_scales;
  std::vector<const char*> text, symbols;
  for (std::size_t i = 0; i < f.series.size(); ++i) {
    const PlotSeries& s = f.series[i];
    if (s.label.empty()) continue;
    PLINT o = 0;
    if (s.line) o |= PL_LEGEND_LINE;
    if (s.marker != Marker::kNone) o |= PL_LEGEND_SYMBOL;
    if (o == 0) o = PL_LEGEND_NONE;
    opt.push_back(o);
    text.push_back(s.label.c_str());
    text_colors.push_back(kAxis);
    line_colors.push_back(colors[i]);
    // Legend line styles are PLplot's predefined ones (pllsty), the nearest
    // to SetLineStyle's at the legend's size: 1 solid, 3 long dashes (dashed),
    // 2 short dashes (reads as dotted in a short legend sample).
    line_styles.push_back(s.style == LineStyle::kSolid ? 1 : s.style == LineStyle::kDashed ? 3 : 2);
    line_widths.push_back(s.width);
    symbol_colors.push_back(colors[i]);
    symbol_numbers.push_back(1);
    symbol_scales.push_back(1.0);
    symbols.push_back(MarkerGlyph(s.marker));
  }
  if (opt.empty()) return;
  PLFLT width = 0, height = 0;
  pllegend(&width, &height, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX,
           PL_POSITION_OUTSIDE | PL_POSITION_RIGHT, 0.02, 0.0, 0.06,
           kBackground, kAxis, 1, 0, 0, static_cast<PLINT>(opt.size()), opt.data(), 1.0, 0.75, 1.6,
           0.0, text_colors.data(), text.data(), nullptr, nullptr, nullptr, nullptr,
           line_colors.data(), line_styles.data(), line_widths.data(), symbol_colors.data(),
           symbol_scales.data(), symbol_numbers.data(), symbols.data());
}

// Page fraction the legend needs, from its longest label (PLplot reports the
// width only after drawing it): symbol column plus about 0.62 em per character
// at the legend's text size. Escape sequences (#d, #u, #g?) print nothing or
// one glyph.
double LegendWidth(const Figure& f) {
  std::size_t longest = 0;
  for (const PlotSeries& s : f.series) {
    std::size_t n = 0;
    for (std::size_t i = 0; i < s.label.size(); ++i) {
      unsigned char c = static_cast<unsigned char>(s.label[i]);
      if (c == '#' && i + 1 < s.label.size()) {
        if (s.label[i + 1] == 'g') ++n;
        i += s.label[i + 1] == 'g' ? 2 : 1;
        continue;
      }
      if ((c & 0xC0) != 0x80) ++n;  // count UTF-8 code points
    }
    longest = std::max(longest, n);
  }
  const double em = 17.0 * 0.85 * 0.75 / f.width_pt;  // font size (pt) * plschr * text_scale
  return std::clamp(0.09 + 0.62 * em * static_cast<double>(longest), 0.15, 0.45);
}

}  // namespace

const std::vector<std::string>& SeriesColors() {
  static const std::vector<std::string> colors = [] {
    std::vector<std::string> c;
    for (const Rgb& rgb : kSeriesRgb) c.push_back(Hex(rgb));
    return c;
  }();
  return colors;
}

const std::string& ReferenceLineColor() {
  static const std::string c = Hex(kReferenceRgb);
  return c;
}

std::string RenderSvg(const Figure& f) {
  Validate(f);
  const bool has_legend =
      std::any_of(f.series.begin(), f.series.end(), [](const PlotSeries& s) { return !s.label.empty(); });
  // Plot area in normalised page coordinates; the legend (if any) goes
  // outside it on the right.
  const double vx0 = 0.09, vx1 = has_legend ? 0.95 - LegendWidth(f) : 0.95, vy0 = 0.12, vy1 = 0.90;
  const Window w = ComputeWindow(f, (vy1 - vy0) * f.height_pt / ((vx1 - vx0) * f.width_pt));

  // Colour of each series: explicit, or the next one not taken explicitly.
  std::vector<int> colors(f.series.size());
  {
    std::vector<bool> taken(kSeriesCount, false);
    for (const PlotSeries& s : f.series)
      if (s.color >= 0) taken[s.color] = true;
    int next = 0;
    for (std::size_t i = 0; i < f.series.size(); ++i) {
      int c = f.series[i].color;
      if (c < 0) {
        int tries = 0;
        while (taken[next % kSeriesCount] && tries++ < kSeriesCount) ++next;
        c = next % kSeriesCount;
        ++next;
      }
      colors[i] = kFirstSeries + c;
    }
  }

  std::lock_guard<std::mutex> lock(PlplotMutex());
  RequireSvgDevice();
  SvgStream file;
  std::string abort_message;
  g_abort_message = &abort_message;
  {
    StreamGuard stream(file);
    plsabort(RecordAbort);
    plsdev("svg");
    plsfile(file.file());
    plspage(0, 0, f.width_pt, f.height_pt, 0, 0);
    plscmap0n(kFirstSeries + kSeriesCount);
    plscol0(kBackground, 255, 255, 255);
    plscol0(kAxis, kAxisRgb.r, kAxisRgb.g, kAxisRgb.b);
    plscol0(kGrid, kGridRgb.r, kGridRgb.g, kGridRgb.b);
    plscol0(kReference, kReferenceRgb.r, kReferenceRgb.g, kReferenceRgb.b);
    for (int i = 0; i < kSeriesCount; ++i)
      plscol0(kFirstSeries + i, kSeriesRgb[i].r, kSeriesRgb[i].g, kSeriesRgb[i].b);
    stream.Init();
    pladv(0);
    plschr(0.0, 0.85);
    if (f.equal_aspect) {
      plvpas(vx0, vx1, vy0, vy1, (w.ymax - w.ymin) / (w.xmax - w.xmin));
    } else {
      plvpor(vx0, vx1, vy0, vy1);
    }
    plwind(w.xmin, w.xmax, w.ymin, w.ymax);
    const char* xopt_grid = f.log_x ? "ghl" : "g";
    plcol0(kGrid);
    plwidth(0.5);
    plbox(xopt_grid, 0.0, 0, "g", 0.0, 0);
    plcol0(kAxis);
    plwidth(1.0);
    plbox(f.log_x ? "bcnstl" : "bcnst", 0.0, 0, "bcnstv", 0.0, 0);
    pllab(f.x_label.c_str(), f.y_label.c_str(), f.title.c_str());

    for (std::size_t i = 0; i < f.series.size(); ++i) {
      const PlotSeries& s = f.series[i];
      std::vector<PLFLT> x(s.x.size()), y(s.y.begin(), s.y.end());
      for (std::size_t k = 0; k < x.size(); ++k) x[k] = WorldX(f, s.x[k]);
      plcol0(colors[i]);
      plwidth(s.width);
      if (s.line && x.size() >= 2) {
        SetLineStyle(s.style);
        plline(static_cast<PLINT>(x.size()), x.data(), y.data());
        SetLineStyle(LineStyle::kSolid);
      }
      if (s.marker != Marker::kNone)
        plstring(static_cast<PLINT>(x.size()), x.data(), y.data(), MarkerGlyph(s.marker));
    }

    plcol0(kReference);
    plwidth(1.2);
    const double dx = w.xmax - w.xmin, dy = w.ymax - w.ymin;
    for (const ReferenceLine& l : f.reference_lines) {
      SetLineStyle(LineStyle::kDashed);
      if (l.orientation == ReferenceLine::Orientation::kHorizontal) {
        pljoin(w.xmin, l.value, w.xmax, l.value);
        SetLineStyle(LineStyle::kSolid);
        // Right-aligned, on the inner side of the line (below a line in the
        // upper half, above one in the lower half), clear of it.
        const double offset = l.value > 0.5 * (w.ymin + w.ymax) ? -0.045 * dy : 0.035 * dy;
        if (!l.label.empty()) plptex(w.xmax - 0.01 * dx, l.value + offset, 1.0, 0.0, 1.0, l.label.c_str());
      } else {
        double x = WorldX(f, l.value);
        pljoin(x, w.ymin, x, w.ymax);
        SetLineStyle(LineStyle::kSolid);
        // Left of a line in the left half, right of one in the right half.
        const bool left = x < 0.5 * (w.xmin + w.xmax);
        if (!l.label.empty())
          plptex(x + (left ? -0.01 : 0.01) * dx, w.ymax - 0.05 * dy, 1.0, 0.0, left ? 1.0 : 0.0, l.label.c_str());
      }
    }
    plwidth(1.0);
    if (has_legend) {
      plcol0(kAxis);
      DrawLegend(f, colors);
    }
  }  // plend1: the SVG is complete, and its stream closed
  g_abort_message = nullptr;
  if (!abort_message.empty()) throw PlotError("PLplot: " + abort_message);
  std::string svg = file.Text();
  // PLplot does not check its writes: a stream that could not grow (no
  // memory) ends early, and such a plot must not be published.
  const std::size_t end = svg.find_last_not_of(" \t\r\n");
  if (!svg.empty() && (end == std::string::npos || end < 5 || svg.compare(end - 5, 6, "</svg>") != 0))
    throw PlotError("PLplot's SVG output is incomplete (it does not end with </svg>)");
  if (svg.empty()) throw PlotError("PLplot wrote no SVG (is the svg driver installed? it ships in libplplot17)");
  return svg;
}

void DecimateSeries(std::vector<double>& x, std::vector<double>& y, std::size_t max_points) {
  const std::size_t n = x.size();
  if (n <= max_points || max_points < 4) return;
  const std::size_t buckets = (max_points - 2) / 2;
  std::vector<double> xo{x.front()}, yo{y.front()};
  const double per = static_cast<double>(n - 2) / static_cast<double>(buckets);
  for (std::size_t b = 0; b < buckets; ++b) {
    std::size_t begin = 1 + static_cast<std::size_t>(std::floor(b * per));
    std::size_t end = 1 + static_cast<std::size_t>(std::floor((b + 1) * per));
    end = std::min(end, n - 1);
    if (begin >= end) continue;
    std::size_t lo = begin, hi = begin;
    for (std::size_t k = begin; k < end; ++k) {
      if (y[k] < y[lo]) lo = k;
      if (y[k] > y[hi]) hi = k;
    }
    for (std::size_t k : {std::min(lo, hi), std::max(lo, hi)}) {
      if (k == std::max(lo, hi) && lo == hi) break;
      xo.push_back(x[k]);
      yo.push_back(y[k]);
    }
  }
  xo.push_back(x.back());
  yo.push_back(y.back());
  x = std::move(xo);
  y = std::move(yo);
}

}  // namespace qlcc::report
