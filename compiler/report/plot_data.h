#pragma once
// The arrays behind the report's plots, taken from the verification's
// trajectories, the tf design's loci and the Monte Carlo run. Every part is
// optional: an empty part means "no such plot".
#include <complex>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "compiler/design/tf_loci.h"

namespace qlcc::report {

// One simulated step of the saturated loop (verify stage): reference r,
// output y, commanded input u, actuator output v = sat(u), on time grid t.
struct StepTrajectory {
  std::string label;  // e.g. "r0 = +0.3 mm"; empty = from r0 and unit
  double r0 = 0.0;    // step size (sign gives the direction)
  std::string unit;   // of r0 after its value, e.g. " mm"; "" when undeclared
  std::vector<double> t, r, y, u, v;
};

// The step specs drawn on a step response (the envelope): the overshoot
// limit r0 (1 + overshoot / 100) and, from the settling time on, the band
// r0 (1 +- settling_band) about the target of each step (the verification
// measures both about the run's final value, which differs from the target
// by the steady-state error). Only for steps from rest at the operating point.
struct StepEnvelope {
  std::optional<double> overshoot_pct;
  std::optional<double> settling_time_s;
  double settling_band = 0.02;
};

struct StepPlotData {
  std::vector<StepTrajectory> steps;  // usually both signs of the largest step
  double u_min = 0.0;                 // actuator limits lo < 0 < hi
  double u_max = 0.0;
  std::string u_unit;     // after the limits' values, e.g. " V"; "" when undeclared
  StepEnvelope envelope;  // none on a load step's plot
};

// The loci of a tf design (design/tf_loci.h), drawn as computed there.
using AdmissibleRegionData = design::SPoleRegion;
using RootLocusPlotData = design::SRootLocus;
using TrackingErrorLocusPlotData = design::TrackingErrorLocus;

// Monte Carlo histogram of u (qlc/monte_carlo.h) against the Gaussian of the
// quasilinear prediction N(mu_u, sigma_u^2).
struct HistogramPlotData {
  std::vector<double> edges;           // bins + 1, increasing
  std::vector<std::int64_t> counts;    // bins
  double predicted_mu_u = 0.0;
  double predicted_sigma_u = 0.0;      // <= 0: no prediction curve
  double u_min = 0.0;                  // limits drawn when u_min < u_max
  double u_max = 0.0;
  std::string u_unit;  // after the limits' values, e.g. " V"; "" when undeclared
};

// The frequency response of the sampled linear loop, broken at the plant
// input (verify/sampled_loop_analysis.h): L(e^{j w T}) on a logarithmic grid
// up to the Nyquist frequency, and the points the margins are read at.
struct LoopResponsePlotData {
  std::vector<double> w;                // rad/s, increasing, > 0
  std::vector<std::complex<double>> L;  // same size
  double gain_crossover_rad_s = 0.0;    // of the phase margin (NaN when none)
  double phase_crossover_rad_s = 0.0;   // of the gain margin (NaN when none)
  double modulus_margin = 0.0;          // min |1 + L| (drawn as a circle about -1)
  bool stable = false;                  // the closed loop's poles inside the unit circle
};

// The comparison under the step and the random load
// (design/random_load_comparison.h): one run per controller, at the samples,
// y and r as deviations from the rest output.
struct ComparisonTrajectory {
  std::string label;
  std::vector<double> t, r, y, u;
};
struct ComparisonPlotData {
  std::vector<ComparisonTrajectory> runs;  // the design first
  double u_min = 0.0, u_max = 0.0;         // actuator limits
  std::string u_unit;                      // after the limits' values, e.g. " V"; "" when undeclared
};

struct PlotData {
  std::optional<StepPlotData> step;
  // The load step runs from the moment d steps: y as its deviation from the
  // level the loop holds, t from the load step.
  std::optional<StepPlotData> load_step;
  std::optional<RootLocusPlotData> root_locus;
  std::optional<TrackingErrorLocusPlotData> tracking_error_locus;
  std::optional<HistogramPlotData> u_histogram;
  // The random run at rest (sensor noise, random load) against the
  // quasilinear prediction of the same loop (design/random_input_gain.h).
  std::optional<HistogramPlotData> random_u_histogram;
  std::optional<LoopResponsePlotData> loop_response;
  std::optional<ComparisonPlotData> comparison;
  // Units for the axis labels: plant.units, or a default that says none was
  // declared.
  std::string output_unit = "output units";
  std::string input_unit = "input units";
};

}  // namespace qlcc::report
