#pragma once
// The report's figures, built from PlotData (plain arrays) as svg_plot.h
// Figures. One function per plot; ReportPlots() lists those whose data is
// present, in the order report.md shows them.
#include <string>
#include <vector>

#include "compiler/report/plot_data.h"
#include "compiler/report/svg_plot.h"

namespace qlcc::report {

struct ReportPlotOptions {
  // Longest polyline per series; simulated trajectories are decimated
  // (keeping peaks) to keep the SVG small and readable on a code host.
  std::size_t max_points_per_series = 1500;
};

// y(t) and r(t) for every step (both signs), with the spec envelope
// (overshoot limit, settling band after the settling time) when given.
Figure StepResponseFigure(const StepPlotData& d, const std::string& output_unit,
                          const ReportPlotOptions& options = {});
// u(t) commanded and v(t) = sat(u) applied, with the limits u_min, u_max as
// dashed, labelled lines.
Figure ControlEffortFigure(const StepPlotData& d, const std::string& input_unit,
                           const ReportPlotOptions& options = {});
// Classical locus (thin, dotted), S-locus (thick), open-loop poles (x) and
// zeros (o), termination (square) and truncation (triangle) points, design
// poles (diamond). Equal axis scales.
Figure SRootLocusFigure(const RootLocusPlotData& d);
// mu_e(K) on a logarithmic K axis; design, truncation and termination gains
// as dashed vertical lines. Non-finite points (K -> 0) are skipped.
Figure TrackingErrorLocusFigure(const TrackingErrorLocusPlotData& d, const std::string& input_unit,
                                const std::string& output_unit);
// Histogram of u as a density, the predicted Gaussian density, the limits.
Figure UHistogramFigure(const HistogramPlotData& d, const std::string& input_unit,
                        const std::string& title = "Monte Carlo: distribution of u against the quasilinear Gaussian");

// Bode magnitude in dB of the loop L, the sensitivity S = 1 / (1 + L) and the
// complementary sensitivity T = L / (1 + L), on a logarithmic w axis; 0 dB
// and the gain crossover marked.
Figure LoopMagnitudeFigure(const LoopResponsePlotData& d);
// Their phases in degrees, each unwrapped along w from its principal value
// at the lowest frequency; the phase crossover marked.
Figure LoopPhaseFigure(const LoopResponsePlotData& d);
// Nyquist curve of L for w from the grid's lowest frequency to the Nyquist
// frequency (solid) and its mirror image for negative w (dashed), the
// critical point -1, the unit circle and the circle of radius min |1 + L|
// about -1. Zoomed on the critical region (equal axis scales): far parts of
// the curve leave the window.
Figure NyquistFigure(const LoopResponsePlotData& d);

// y(t) of every controller of the comparison under the step and the random
// load, the reference dashed; and their commanded u(t) with the limits, the
// u axis limited to the limits' span on either side of them (a controller
// that commands far more leaves the window, its peak is in the table).
Figure ComparisonResponseFigure(const ComparisonPlotData& d, const std::string& output_unit,
                                const ReportPlotOptions& options = {});
Figure ComparisonEffortFigure(const ComparisonPlotData& d, const std::string& input_unit,
                              const ReportPlotOptions& options = {});

struct NamedPlot {
  std::string file;     // "step_response.svg"
  std::string caption;  // for report.md
  Figure figure;
};
std::vector<NamedPlot> ReportPlots(const PlotData& data, const ReportPlotOptions& options = {});

}  // namespace qlcc::report
