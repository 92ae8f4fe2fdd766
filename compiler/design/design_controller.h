#pragma once
// The design stage's entry:
//
//   1. existence (qlc-theory.md section 3, qlc::CheckControllerExistence, the
//      same function the analysis uses): every declared step must satisfy
//      lo P0 / (1 - e_ss*) <= r0 <= hi P0 / (1 - e_ss*) (P0 > 0; e_ss* = 0
//      without a steady-state spec). An infeasible spec stops here with the
//      largest trackable steps.
//   2. adjoint bandwidth Omega_a of the transient specs (qlc/adjoint_bandwidth.h):
//      the reference class r ~ sigma_r F_Omega_a w, sigma_r = the largest |step|.
//   3. the architecture: servo (servo_design.h), ADRC (adrc_design.h) or
//      PID (pid_design.h). The servo and ADRC search their speed
//      (speed_search.h), the PID its gains, for the fastest design the judge
//      accepts (architecture_search.h): the saturated sampled loop over the
//      steps and the transition meets every spec with 2 % slack, the step
//      runs inside the limits, and N >= n_min when the spec gives n_min.
//      Intent "boost" (servo) instead accepts saturation: at each pole scale
//      the gains are boosted by 1/N at the quasilinear solution of the
//      boosted loop (fixed point b = 1/N(b), section 6). Without an accepted
//      design, the closest one is reported as failing, and qlcc's other
//      architectures are designed for the same spec (DesignAlternatives).
//      `tf` and `fixed`: DesignTfGain / AnalyzeFixedController (tf_gain_design.h).
//   4. the verification of the chosen design (compiler/verify).

#include "compiler/design/design_result.h"
#include "compiler/spec/problem.h"

namespace qlcc::design {

DesignResult DesignController(const Problem& problem, const DesignOptions& options = {});

// qlcc's other designed architectures for the same spec (servo, ADRC, and
// the servo's boost intent when the spec's intent is inactive), each
// designed and verified as DesignController does; what a failure names.
// DesignController computes them itself when its design misses.
std::vector<DesignResult::Alternative> DesignAlternatives(const Problem& problem, const DesignOptions& options = {});

}  // namespace qlcc::design
