#pragma once
// The arrays behind the report's plots, filled by the driver from the
// verification trajectories and the analysis' loci. Plain data so that the
// report does not depend on the other stages' C++ types. Every part is
// optional: an empty part means "no such plot".
#include <complex>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace qlcc::report {

// One simulated step of the saturated loop (verify stage): reference r,
// output y, commanded input u, actuator output v = sat(u), on time grid t.
struct StepTrajectory {
  std::string label;  // e.g. "r0 = +0.3"; empty = from r0
  double r0 = 0.0;    // step size (sign gives the direction)
  std::vector<double> t, r, y, u, v;
};

struct StepPlotData {
  std::vector<StepTrajectory> steps;  // usually both signs of the largest step
  double u_min = 0.0;                 // actuator limits lo < 0 < hi
  double u_max = 0.0;
};

// Admissible region of the S-poles (design/tf_gain_design.h, from the
// analysis prototype of the transient specs): Re s <= max_real_part < 0 and
// damping -Re s / |s| >= min_damping in (0, 1).
struct AdmissibleRegionData {
  double max_real_part = 0.0;  // -zeta wn
  double min_damping = 0.0;    // zeta
};

// S-root locus (qlc-theory.md section 5): branches of the roots of
// 1 + K_e G_C G_P = 0 for K_e in [0, K_e*], drawn on top of the classical
// root locus (K_e in [0, inf)).
struct RootLocusPlotData {
  std::vector<std::vector<std::complex<double>>> classical_branches;
  std::vector<std::vector<std::complex<double>>> s_branches;
  std::vector<std::complex<double>> open_loop_poles;
  std::vector<std::complex<double>> open_loop_zeros;
  std::vector<std::complex<double>> termination_points;  // S-poles at K_e*
  std::vector<std::complex<double>> truncation_points;   // S-poles at K0
  std::vector<std::complex<double>> design_points;       // closed-loop poles of the design
  std::optional<AdmissibleRegionData> admissible_region; // its boundary drawn when given
};

// Tracking-error locus mu_e(K) (qlc-theory.md section 5), K > 0.
struct TrackingErrorLocusPlotData {
  std::vector<double> gain;  // K
  std::vector<double> mu_e;
  std::optional<double> design_gain;        // marked when given
  std::optional<double> truncation_gain;    // K0
  std::optional<double> termination_gain;   // K at K_e* when finite
  // The reference class the locus is computed for (shown in the legend).
  std::optional<double> reference_mean;     // mu_r
  std::optional<double> reference_sigma;    // sigma_r
  // The steady-state spec's band |mu_e| <= permissible_error, drawn as two
  // dashed lines when given.
  std::optional<double> permissible_error;
};

// Monte Carlo histogram of u (qlc/monte_carlo.h) against the Gaussian of the
// quasilinear prediction N(mu_u, sigma_u^2).
struct HistogramPlotData {
  std::vector<double> edges;           // bins + 1, increasing
  std::vector<std::int64_t> counts;    // bins
  double predicted_mu_u = 0.0;
  double predicted_sigma_u = 0.0;      // <= 0: no prediction curve
  double u_min = 0.0;                  // limits drawn when u_min < u_max
  double u_max = 0.0;
};

struct PlotData {
  std::optional<StepPlotData> step;
  std::optional<RootLocusPlotData> root_locus;
  std::optional<TrackingErrorLocusPlotData> tracking_error_locus;
  std::optional<HistogramPlotData> u_histogram;
  // Units for the axis labels (the spec's signals have no declared unit, so
  // the default says so).
  std::string output_unit = "output units";
  std::string input_unit = "input units";
};

}  // namespace qlcc::report
