#pragma once
// Solution of the quasilinear gain equations (qlc-theory.md sections 2 and 5)
// for the loop e = r - y, u = K G_C e, v = sat(u), y = G_P (v + d):
//
//   sigma_u = || sigma_r F_Omega K G_C / (1 + N K G_C G_P) w_r
//              + sigma_d F_d K G_C G_P / (1 + N K G_C G_P) w_d ||_2
//   N = F_N(sigma_u, mu_u),   F_M(sigma_u, mu_u) = mu_r/P0 - mu_d - mu_u/(K C0 P0)
//
// Every solution with N in (0, 1] on which the quasilinear loop is stable is
// returned (the equations can have several: the "jumping" phenomenon).
//
// Method. The loop is realized once (quasilinear_loop.h). The stable
// intervals of N are found from den + N K num (loop_stability.h); nothing is
// ever evaluated outside them. On each stable interval the reduced function
// h(N) = N - F_N(sigma_u(N), mu_u(N)), with mu_u(N) from the mean balance, is
// sampled on a grid (Chebyshev nodes, dense at both ends, plus log-spaced
// nodes at an end that is 0 or a critical N), refined where |h| has a local minimum without a sign
// change (two close roots), and every sign change is a root:
//  - symmetric saturation, zero means: mu_u = 0 and h is the scalar equation,
//    solved by Brent to options.root_tolerance;
//  - otherwise: Ipopt on the coupled equations in (N, mu_u) (coupled_gain_nlp.h)
//    from the bracket, polished by Newton; Brent on h if Ipopt fails.
// A solution is kept only if max(|r1|, |r2|) <= options.residual_tolerance;
// duplicates are merged.
//
// Throws NumericalError when the loop is unstable for every N in (0, 1] (the
// message gives the critical N), for bad saturation limits, sigma <= 0 or a
// bandwidth <= 0 (from BuildQuasilinearLoop).
#include <optional>
#include <string>
#include <vector>

#include "compiler/lti/transfer_function.h"
#include "compiler/qlc/loop_stability.h"
#include "compiler/qlc/quasilinear_loop.h"
#include "compiler/spec/spec.h"

namespace qlcc::qlc {

struct QuasilinearGainOptions {
  int grid_points = 40;        // Chebyshev nodes per stable interval of N (plus 7 log-spaced at each open end)
  int refine_levels = 4;       // subdivisions around suspicious local minima of |h|
  int refine_points = 12;      // nodes per subdivision
  double root_tolerance = 1e-13;     // on N (Brent)
  double residual_tolerance = 1e-10; // max |r_i| of a reported solution
  double merge_tolerance = 1e-8;     // relative distance under which two roots are one
  bool use_ipopt = true;       // coupled case: Ipopt (else Brent on h + Newton)
};

struct QuasilinearSolution {
  double N = 0.0;
  double mu_u = 0.0;
  double sigma_u = 0.0;
  double m = 0.0;          // quasilinear bias
  double asymmetry = 0.0;  // P(u >= hi) - P(u <= lo)
  double sigma_e = 0.0;
  double mu_e = 0.0;       // mu_u / (K C0), 0 when C0 = inf
  double srs = 0.0;        // sigma_e / sigma_r (NaN without a reference)
  double i0 = 0.0;         // amplitude truncation indicator (NaN without a reference)
  double residual = 0.0;   // max(|N - F_N|, |mean balance|)
  double dsigma_u_dN = 0.0;
  std::string method;      // "brent" or "ipopt"
};

struct QuasilinearGainResult {
  std::vector<QuasilinearSolution> solutions;  // increasing N
  GainStability stability;                     // in N over (0, 1]
  bool symmetric_zero_mean = false;
  std::string note;  // e.g. why there is no solution
};

QuasilinearGainResult SolveQuasilinearGain(const lti::TransferFunction& plant,
                                           const lti::TransferFunction& controller,
                                           const Saturation& saturation,
                                           const std::optional<RandomSignal>& reference,
                                           const std::optional<RandomSignal>& disturbance,
                                           const QuasilinearGainOptions& options = {});

// Same on a prebuilt loop with controller K G_C (the S-root locus reuses the
// realization for every K).
QuasilinearGainResult SolveQuasilinearGain(const QuasilinearLoop& loop, const Saturation& saturation,
                                           double controller_gain,
                                           const QuasilinearGainOptions& options = {});

// I0 = sigma_r / (|1/(K C0) + P0| alpha - |mu_r|) (symmetric), the larger of
// the two sides for asymmetric limits; 0 when P0 is infinite, inf when the
// denominator is not positive, NaN without a reference.
double AmplitudeTruncationIndicator(const QuasilinearLoop& loop, const Saturation& saturation,
                                    double controller_gain);

}  // namespace qlcc::qlc
