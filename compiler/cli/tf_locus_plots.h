#pragma once
// The report's two loci of a `tf` design (qlc-theory.md section 5), computed
// beside the design from its own grid (design/tf_gain_design.h):
//
//  - S-root locus: the S-poles are the roots of den_C den_P + K_e num_C num_P
//    with K_e = K N(K), a subset of the classical root locus (K_e in
//    [0, inf)). Both are traced on one dense grid of K_e (the classical
//    roots, continued branch by branch by nearest neighbour); the S-locus is
//    the part whose K_e is reached by K N(K) for some K of the design's grid
//    (between consecutive grid points with a quasilinear solution, K_e(K) is
//    continuous, so every K_e between their two values is on the locus).
//    Marked: the termination points (S-poles at K_e* when finite), the
//    truncation points (S-poles at K0 = min{K : I0(K) = 0.4} on the design's
//    zero-mean reference class, K0 in closed form as in qlc::ComputeRootLocus),
//    the S-poles at the chosen K,
//    and the admissible region Re s <= -zeta wn, damping >= zeta.
//  - Tracking-error locus mu_e(K) = mu_u(K) / (K C0): the design's reference
//    class is zero-mean, where mu_e = 0 for every K; the locus is therefore
//    drawn for the class with the mean of the largest declared step,
//    r = r0 + sigma_r F_Omega_a w (the seed's setting, 4.3.3), solving the
//    coupled gain equations at each K (qlc::SolveQuasilinearGain; a K where
//    the solver fails is left out). With C0 = inf
//    (integral action) it is 0 for every K, as the seed's theorem says.
//    The permissible band |mu_e| <= e_ss* r0 of the steady-state spec is drawn.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "compiler/design/tf_gain_design.h"
#include "compiler/report/plot_data.h"
#include "compiler/spec/problem.h"

namespace qlcc::cli {

struct TfLocusPlotOptions {
  int classical_points = 600;        // log-spaced K_e of the classical locus
  double classical_span = 10.0;      // classical K_e up to this times the design's k_max
  int tracking_error_per_decade = 6; // K of the tracking-error locus
  double truncation_level = 0.4;     // I0 at the truncation point (qlc-theory.md section 5)
};

struct TfLocusPlots {
  report::RootLocusPlotData root_locus;
  std::optional<report::TrackingErrorLocusPlotData> tracking_error;
  std::string tracking_error_note;  // why there is none
  // For report.json's quasilinear.root_locus.
  std::optional<double> truncation_gain;  // K0
  std::string truncation_note;            // why there is no K0
  // The effective gains K_e of the S-locus (on the grid) at which every
  // S-pole lies in the admissible region, as merged intervals [lower, upper]
  // of grid values; empty: the S-locus never enters it (a failed design's
  // reason, seen on the locus).
  std::vector<std::pair<double, double>> region_effective_gains;
  double max_effective_gain = 0.0;  // the largest K_e the S-locus reaches
};

// `structure` is the spec's controller tf (the design's K multiplies it).
// Numerical failures of the extra solves leave the affected part empty (and
// the note says why); the S-locus itself comes from `design` and never throws.
TfLocusPlots BuildTfLocusPlots(const Problem& problem, const lti::TransferFunction& structure,
                               const design::TfGainDesign& design, const TfLocusPlotOptions& options = {});

}  // namespace qlcc::cli
