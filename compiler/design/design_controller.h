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
//   3. the architecture: servo (servo_design.h) or ADRC (adrc_design.h), the
//      speed searched (speed_search.h) for the fastest design that is
//        (a) quasilinear-inactive: principal N >= n_min for the reference class
//            (sampled_quasilinear_gain.h), and
//        (b) inside the limits in the SIMULATED saturated sampled loop for steps
//            of both signs, with margin effort_margin (verify/verify_design.h),
//      and then (c) checked against every spec in that simulation. Intent
//      "boost" (servo) instead accepts saturation: at each pole scale the
//      gains are boosted by 1/N at the quasilinear solution of the boosted
//      loop (fixed point b = 1/N(b), section 6), and the scale searched is
//      the fastest whose simulated saturated loop meets every spec (an
//      overshoot miss or instability: too fast; settling, rise or e_ss: too
//      slow); none: the specs' own poles (scale 1), reported as failing.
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
