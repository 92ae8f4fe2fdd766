#pragma once
// The one writer of report.json (layout: dsl-spec/report.schema.json): the
// typed results of a compile (compile_results.h) in, the document out, each
// figure in one place. report.md and the SVG plots are rendered from this
// document and the plot data below, never from the stages' types.
//
// Conventions: numbers round-trip exactly; infinity and NaN, which JSON
// lacks, are the strings "inf", "-inf", "nan"; null means "not applicable"
// or "not computed"; complex numbers are {"re", "im"}; keys are sorted.
//
// Sections and where they come from:
//   spec          the spec as understood, with the spec's file name only
//   plant         the lowered plant: transfer function, poles, zeros, P0
//   existence     section 3 (design::CheckStepExistence): the exact-tracking
//                 domain and the largest trackable steps hi P0 / (1 - e_ss*)
//   adjoint_bandwidth  section 4
//   quasilinear   the design's loop with v = N u + m for the reference class
//                 (every solution, the one used, the Monte Carlo beside it;
//                 for tf, the S-root locus figures)
//   design        architecture, search, gains, poles, the realization, the
//                 linear prediction of the step figures
//   verification  the simulated saturated loop: worst figures, each step's
//                 figures and checks, the sampled loop's margins, the
//                 nonlinear model's run when there is one
//   baselines     the spec's baselines (design/baselines.h)
//   codegen       files, numeric type, fixed-point formats, the step's cost,
//                 the quantized loop's re-verification, Cortex-M4 sizes
//   plots         the SVG files and their captions
//   verdict       kind, the four questions of report.md, the failure
#include <nlohmann/json.hpp>

#include "compiler/report/compile_results.h"
#include "compiler/report/plot_data.h"

namespace qlcc::report {

// The version of the layout (report_version).
inline constexpr int kReportVersion = 2;

// Without the plot list and the generator (write_report.h adds them).
nlohmann::json BuildReportDocument(const CompileResults& results);

// The arrays behind the plots: the verification's step runs (thinned to
// kPlotPoints samples each), the tf loci, the Monte Carlo histogram of u
// against the used solution's Gaussian.
inline constexpr std::size_t kPlotPoints = 2000;
PlotData BuildPlotData(const CompileResults& results);

}  // namespace qlcc::report
