#pragma once
// The design stage's entry (architecture.md, "design"; issue 4):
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

#include <optional>
#include <string>
#include <vector>

#include "compiler/design/adrc_design.h"
#include "compiler/controller/discrete_controller.h"
#include "compiler/design/pole_selection.h"
#include "compiler/design/sampled_quasilinear_gain.h"
#include "compiler/design/servo_design.h"
#include "compiler/design/tf_gain_design.h"
#include "compiler/qlc/adjoint_bandwidth.h"
#include "compiler/spec/diagnostic.h"
#include "compiler/spec/problem.h"
#include "compiler/verify/verify_design.h"

namespace qlcc::design {

struct DesignOptions {
  PoleSelectionOptions poles;
  // Servo observer poles: the controller's plant poles times this ratio.
  double servo_observer_ratio = 4.0;
  ServoOptions servo;
  // The fastest continuous pole (observer) may reach |s| T <= this.
  double max_pole_times_sample = 1.0;
};

struct StepExistence {
  bool exists = true;
  std::vector<double> steps;               // declared steps (both signs)
  std::vector<double> steady_state_inputs; // r0 / P0 (0 with a free integrator)
  // The exact-tracking domain (e_ss = 0, a controller with integral action,
  // C0 = inf): P0 [lo, hi] for P0 > 0 (P0 [hi, lo] for P0 < 0), unbounded
  // with P0 = inf.
  double exact_tracking_max = 0.0;
  double exact_tracking_min = 0.0;
  // Section 3's bound with the spec's allowed steady-state error e_ss* (0
  // without a steady-state spec): the largest steps of each sign for which a
  // controller exists, hi P0 / (1 - e_ss*) and lo P0 / (1 - e_ss*) for P0 > 0.
  // The same figure `qlcc check` reports as the largest trackable step.
  double largest_positive_step = 0.0;
  double largest_negative_step = 0.0;
  double steady_state_error = 0.0;         // the e_ss* of the bound
  double plant_dc_gain = 0.0;              // P0 (+-inf for a free integrator)
  std::string reason;
};

// Section 3 for the declared steps and limits, from qlc/trackable_domain.h:
// exists = qlc::CheckControllerExistence for the declared steps with e_ss* of
// the spec (0 without one), i.e. r0 <= hi P0 / (1 - e_ss*) and the mirror for
// negative steps; beside it the exact-tracking domain P0 [lo, hi].
StepExistence CheckStepExistence(const Problem& problem);

// Why the design stage gave no design, or one that misses a spec.
enum class DesignFailureCode {
  kNone,
  kNoStepReference,     // the servo, ADRC and tf designs are specified by steps
  kNoSampleTime,        // the design is made in discrete time
  kNoTimeSpec,          // a settling or rise time sets the closed-loop speed
  kNoControllerTf,      // tf and fixed need the controller's transfer function
  kStaticPlant,         // no dynamics to place poles of
  kInfeasible,          // no controller exists (qlc-theory.md section 3)
  kNoAdmissibleDesign,  // the search found no design inside its constraints
  kMissesSpecs,         // the chosen design misses a spec in simulation
  kNumerical,           // a numerical failure of a part the design calls
};
// True for the codes that say the spec cannot be designed as written (the
// command line's usage error), not that the problem is infeasible.
bool IsSpecFailure(DesignFailureCode code);

struct DesignResult {
  bool feasible = false;     // a design was produced and meets every spec in simulation
  DesignFailureCode failure = DesignFailureCode::kNone;
  std::string reason;        // why not, or "" when feasible
  Diagnostics diagnostics;
  Architecture architecture = Architecture::kServo;
  std::string intent;
  StepExistence existence;
  std::optional<qlc::AdjointBandwidth> adjoint_bandwidth;
  RandomSignal reference_class;
  DominantPair pair;
  double far_pole_ratio = 0.0;
  double observer_ratio = 0.0;
  // The search.
  double speed = 0.0;
  std::string speed_meaning;   // "pole scale (x wn)" or "wc (rad/s) / wn"
  std::string limiting_constraint;
  int evaluations = 0;
  double gain_boost = 1.0;     // intent "boost": 1/N
  std::optional<ServoDesign> servo;
  std::optional<AdrcDesign> adrc;
  std::optional<TfGainDesign> tf;  // tf and fixed (tf_gain_design.h); JSON under "tf"
  std::optional<DiscreteController> controller;
  std::optional<SampledQuasilinearResult> quasilinear;
  std::optional<verify::Verification> verification;
  double effort_margin = 0.0;
  double n_min = 0.0;
};

DesignResult DesignController(const Problem& problem, const DesignOptions& options = {});

}  // namespace qlcc::design
