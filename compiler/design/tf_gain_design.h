#pragma once
// Gain design of a given controller structure by the S-root locus (the `tf`
// architecture; qlc-theory.md sections 3-5), and the
// analysis of a given controller (the `fixed` architecture).
//
// Loop (two degrees of freedom): r_f = F_d r, e = r_f - y, u = K G_C(s) e,
// v = sat(u), y = G_P(s) v, sampled at T (tf_realization.h).
//
// Steps:
//  1. The analysis prototype F_d = wn^2/(s^2 + 2 zeta wn s + wn^2) of the
//     transient specs and its adjoint bandwidth Omega_a
//     (qlc::ComputeAdjointBandwidth: zeta from the overshoot, wn from
//     ts = 4/(zeta wn) or the rise time; e.g. 34/(s^2+8s+34), Omega_a = 3.82488).
//     It defines the reference class and the admissible region.
//     The IMPLEMENTED pre-filter (prefilter.h) is that prototype tightened so
//     that its own exact step response uses only spec_fraction of each spec:
//     the loop lags r_f, and the seed's prototype alone already overshoots
//     5.2 % > 5 %.
//  2. Reference class of the S-root locus: a zero-mean random reference with
//     sigma_r = max |r0| over the declared steps (the largest step; this is
//     the amplitude that Omega_a's slope equation (5.10) is written for) and
//     bandwidth Omega_a. N(K) solves the quasilinear gain equation for
//     u = K G_C e (qlc/quasilinear_gain.h); the S-poles are the roots of
//     den_C den_P + K N(K) num_C num_P.
//  3. On a log grid of K in [k_min, k_max], refined by bisection at every
//     change, the set of K where each constraint holds:
//       stability          the linear loop (N = 1) is Hurwitz in continuous
//                          time AND the sampled loop with the realized
//                          controller is Schur (discrete closed-loop poles);
//       admissible_region  every quasilinear solution exists and all its
//                          S-poles lie in the region of the prototype:
//                          Re s <= -zeta wn and damping >= zeta;
//       truncation         I0(K) = sigma_r / (|1/(K C0) + P0| alpha) < max_truncation_indicator
//                          (qlc::kTruncationLevel: amplitude truncation small);
//       steady_state_error the static error |1 / (1 + K C0 P0)| <= e_ss*
//                          (the tracking-error locus of a step; 0 with an
//                          integrator) and every step's steady-state input
//                          r0 / (1/(K C0) + P0) inside the limits;
//       effort             with verify.require_unsaturated (intent "inactive"):
//                          in the SIMULATED saturated sampled loop with the
//                          pre-filter, for every declared step, u stays inside
//                          the limits with the margin verify.effort_margin;
//                          otherwise (intent "boost": saturation accepted, the
//                          quasilinear gain N accounts for it) only that the
//                          simulation does not diverge.
//     admissible = the intersection. The simulated verdict on every spec is
//     computed on the same grid (meets_specs intervals).
//  4. The choice, on the admissible interval (preferring admissible K where
//     the simulation meets every spec) with the largest upper end:
//     K = upper / choice_margin, or the interval's geometric middle when that
//     falls within choice_margin of the lower end. Why the largest: the
//     pre-filter, not the loop, shapes the response, so the loop should be as
//     fast as its constraints allow (deepest into the admissible region along
//     the locus, smallest static error, least lag behind r_f); the margin
//     keeps K away from the constraint that stops it.
//  5. The realization at that K and the verification of the sampled
//     saturated loop (every spec, every step). feasible = admissible is not
//     empty AND that verification meets every spec; a failed simulation is
//     reported as failing, never as met.
//  6. No admissible K (e.g. the S-root locus terminates before the admissible
//     region): the design fails, and says how close the structure
//     gets. The closest gain is the stable K whose SIMULATED saturated sampled
//     loop misses the specs least (verify/spec_miss.h: the smallest worst
//     relative miss max_c (value_c - limit_c) / limit_c over every check of
//     every step, ties by the sum), among the stable K kept off the stability
//     boundaries by choice_margin (as in step 4): the best of the simulated
//     grid points and those ends, refined by a golden-section search in log K
//     between its neighbours. It is realized
//     and verified like a design (step 5), its figures reported against the
//     specs, but feasible stays false whatever the simulation says: the K
//     violates the constraints listed in `closest.violated`.
//
// `fixed` (AnalyzeFixedController): K = 1 and the given controller; the
// constraint intervals are still computed (they say how far the gain could
// move), the verdict is the simulation's, and the constraints violated at
// K = 1 are listed in `notes`.
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "compiler/design/constraint.h"
#include "compiler/design/prefilter.h"
#include "compiler/design/tf_realization.h"
#include "compiler/lti/transfer_function.h"
#include "compiler/qlc/adjoint_bandwidth.h"
#include "compiler/qlc/quasilinear_gain.h"
#include "compiler/qlc/root_locus.h"
#include "compiler/spec/spec.h"
#include "compiler/verify/spec_miss.h"
#include "compiler/verify/verify_design.h"

namespace qlcc::design {

// A closed interval of controller gains, 0 < lower <= upper.
struct KInterval {
  double lower = 0.0;
  double upper = 0.0;
  bool contains(double k) const { return k >= lower && k <= upper; }
};

struct TfGainConstraint {
  Constraint constraint = Constraint::kStability;
  const char* name() const { return ConstraintKeyword(constraint); }
  std::string meaning;              // one line for the report
  std::vector<KInterval> intervals; // where it holds, inside [k_min, k_max]
  bool holds_at(double k) const {
    for (const KInterval& i : intervals)
      if (i.contains(k)) return true;
    return false;
  }
};

// Admissible region of the S-poles (from the analysis prototype).
struct SPoleRegion {
  double max_real_part = 0.0;  // -zeta_d wn_d
  double min_damping = 0.0;    // zeta_d
  bool contains(std::complex<double> s) const;
};

// One point of the S-root locus (the grid), for the report's plots.
struct SLocusPoint {
  double K = 0.0;
  bool stable = false;              // continuous linear loop
  std::vector<double> N;            // every quasilinear solution (empty: none)
  double effective_gain = 0.0;      // K N of the largest-N solution (0 without one)
  Eigen::VectorXcd s_poles;         // of that solution
  double truncation_indicator = 0.0;
  double static_error = 0.0;
  bool in_region = false;
  // Worst relative miss of the specs in the simulated loop at K
  // (verify/spec_miss.h, search options); NaN where not simulated (unstable),
  // +inf where a figure is undefined (e.g. never settles).
  double spec_miss = std::numeric_limits<double>::quiet_NaN();
};

// The gain reported when no K is admissible (step 6).
struct TfClosestGain {
  double K = 0.0;
  std::string rule;                   // how it was chosen, for the report
  verify::SpecMiss miss;              // at K, full verification options
  verify::SpecMiss search_miss;       // at K, the search's options (compared with SLocusPoint::spec_miss)
  std::vector<Constraint> violated;   // the constraints that do not hold at K
  bool simulation_meets_specs = false;
};

struct TfGainDesignOptions {
  // Searched range of K; 0 = automatic: [1e-3, 1e4] / |G_C(j wn) G_P(j wn)|
  // with wn of the pre-filter (loop gain 1 there is K = 1 on that scale).
  double k_min = 0.0;
  double k_max = 0.0;
  int points_per_decade = 8;
  int refine_iterations = 40;         // bisection steps of the cheap constraints
  int refine_iterations_simulated = 14;  // of the simulated ones
  PrefilterOptions prefilter;
  double max_truncation_indicator = qlc::kTruncationLevel;
  double choice_margin = 1.25;        // K = upper / choice_margin (>= lower)
  int closest_refine_evaluations = 12;  // golden-section steps of the closest gain (step 6)
  // Verification of the final design (require_unsaturated, effort_margin).
  verify::VerifyOptions verify;
  qlc::QuasilinearGainOptions quasilinear;
  TfRealizationOptions realization;   // prewarp_frequency 0 = the loop's gain crossover
  double region_tolerance = 1e-9;     // relative slack of the region test
};

struct TfGainDesign {
  bool feasible = false;
  std::string reason;                 // why not ("" when feasible)
  std::vector<std::string> notes;     // e.g. fixed: constraints violated at K = 1
  bool gain_designed = true;          // false for `fixed`
  Prefilter prefilter;              // the implemented pre-filter
  qlc::AdjointBandwidth prototype;  // the analysis prototype: Omega_a and the region
  RandomSignal reference_class;
  SPoleRegion region;
  double k_min = 0.0, k_max = 0.0;
  std::vector<TfGainConstraint> constraints;
  std::vector<KInterval> admissible;  // intersection of the constraints
  std::vector<KInterval> meets_specs; // simulation verdict on the grid, refined
  std::vector<SLocusPoint> locus;
  // Termination gain K_e* = lim K N(K) of the symmetric zero-mean locus
  // (qlc/root_locus.h): +inf when the locus reaches the zeros, NaN when not
  // computed (asymmetric limits); the S-poles there when finite.
  double termination_gain = 0.0;
  Eigen::VectorXcd termination_poles;
  // The chosen gain and why.
  double K = 0.0;
  std::string choice;
  // At K.
  std::vector<qlc::QuasilinearSolution> solutions;
  double N = 0.0;                     // largest-N solution (NaN without one)
  double effective_gain = 0.0;        // K N
  Eigen::VectorXcd s_poles;
  double truncation_indicator = 0.0;
  double static_error = 0.0;
  double crossover_frequency = 0.0;   // of K G_C G_P (rad/s), the prewarping frequency
  std::optional<TfRealization> realization;
  Eigen::VectorXcd closed_loop_poles_z;  // sampled linear loop
  double max_pole_modulus = 0.0;
  std::optional<verify::Verification> verification;
  // Set when no K is admissible: K, realization and verification above are
  // then those of this closest gain (feasible false).
  std::optional<TfClosestGain> closest;
};

// plant strictly proper, structure proper; steps non-empty and non-zero;
// sample_time > 0; symmetric or asymmetric limits (the S-root locus is the
// AS-root locus then, with a zero-mean reference). Throws NumericalError for
// a missing time spec (pre-filter) and for failures of the parts it calls.
TfGainDesign DesignTfGain(const lti::TransferFunction& plant, const lti::TransferFunction& structure,
                          const Saturation& saturation, const std::vector<double>& steps,
                          const PerformanceSpecs& specs, double sample_time,
                          const TfGainDesignOptions& options = {});

// The `fixed` architecture: `controller` used as given (K = 1).
TfGainDesign AnalyzeFixedController(const lti::TransferFunction& plant,
                                    const lti::TransferFunction& controller,
                                    const Saturation& saturation, const std::vector<double>& steps,
                                    const PerformanceSpecs& specs, double sample_time,
                                    const TfGainDesignOptions& options = {});

// Intersection of two sorted lists of disjoint intervals.
std::vector<KInterval> IntersectIntervals(const std::vector<KInterval>& a,
                                          const std::vector<KInterval>& b);

// "[0.495, 1.2]; [3, 4]" (or "none"), for reasons and reports.
std::string FormatIntervals(const std::vector<KInterval>& intervals);

}  // namespace qlcc::design
