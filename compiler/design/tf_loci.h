#pragma once
// The two loci of a `tf` design (qlc-theory.md section 5), computed beside
// the design from its own grid (tf_gain_design.h), for the report:
//
//  - S-root locus: the S-poles are the roots of den_C den_P + K_e num_C num_P
//    with K_e = K N(K), a subset of the classical root locus (K_e in
//    [0, inf)). Both are traced on one dense grid of K_e (the classical
//    roots, continued branch by branch by nearest neighbour); the S-locus is
//    the part whose K_e is reached by K N(K) for some K of the design's grid
//    (between consecutive grid points with a quasilinear solution, K_e(K) is
//    continuous, so every K_e between their two values is on the locus).
//    Marked: the termination points (S-poles at K_e* when finite), the
//    truncation points (S-poles at K0 = min{K : I0(K) = kTruncationLevel} on
//    the design's zero-mean reference class, K0 in closed form as in
//    qlc::ComputeRootLocus), the S-poles at the chosen K, and the admissible
//    region Re s <= -zeta wn, damping >= zeta.
//  - Tracking-error locus mu_e(K) = mu_u(K) / (K C0): the design's reference
//    class is zero-mean, where mu_e = 0 for every K; the locus is therefore
//    drawn for the class with the mean of the largest declared step,
//    r = r0 + sigma_r F_Omega_a w, solving the coupled gain equations at each
//    K (qlc::SolveQuasilinearGain; a K where the solver fails is left out).
//    With C0 = inf (integral action) it is 0 for every K. The permissible
//    band |mu_e| <= e_ss* r0 of the steady-state spec is drawn.
#include <complex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "compiler/design/tf_gain_design.h"
#include "compiler/qlc/root_locus.h"
#include "compiler/spec/problem.h"

namespace qlcc::design {

// The S-root locus on top of the classical root locus, branch by branch.
struct SRootLocus {
  std::vector<std::vector<std::complex<double>>> classical_branches;
  std::vector<std::vector<std::complex<double>>> s_branches;
  std::vector<std::complex<double>> open_loop_poles;
  std::vector<std::complex<double>> open_loop_zeros;
  std::vector<std::complex<double>> termination_points;  // S-poles at K_e*
  std::vector<std::complex<double>> truncation_points;   // S-poles at K0
  std::vector<std::complex<double>> design_points;       // S-poles at the chosen K
  std::optional<SPoleRegion> admissible_region;          // its boundary drawn when given
};

// mu_e(K), K > 0.
struct TrackingErrorLocus {
  std::vector<double> gain;  // K
  std::vector<double> mu_e;
  std::optional<double> design_gain;        // the chosen K
  std::optional<double> truncation_gain;    // K0
  std::optional<double> termination_gain;   // K at K_e* when finite
  // The reference class the locus is computed for.
  std::optional<double> reference_mean;     // mu_r
  std::optional<double> reference_sigma;    // sigma_r
  // The steady-state spec's band |mu_e| <= permissible_error.
  std::optional<double> permissible_error;
};

struct TfLociOptions {
  int classical_points = 600;         // log-spaced K_e of the classical locus
  double classical_span = 10.0;       // classical K_e up to this times the design's k_max
  int tracking_error_per_decade = 6;  // K of the tracking-error locus
  double truncation_level = qlc::kTruncationLevel;
};

struct TfLoci {
  SRootLocus root_locus;
  std::optional<TrackingErrorLocus> tracking_error;
  std::string tracking_error_note;  // why there is none
  // K0, or why there is none: I0(K) stays below (or, with C0 = inf, at) its
  // supremum sigma_r / (|P0| alpha) for every K.
  std::optional<double> truncation_gain;
  double truncation_level = qlc::kTruncationLevel;
  double truncation_supremum = 0.0;       // without K0
  bool controller_integrates = false;     // C0 = inf: I0 is that supremum at every K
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
TfLoci ComputeTfLoci(const Problem& problem, const lti::TransferFunction& structure, const TfGainDesign& design,
                     const TfLociOptions& options = {});

}  // namespace qlcc::design
