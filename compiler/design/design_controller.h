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
//
// ToJson layout, under the key "design" (numbers as doubles, complex numbers
// as [re, im], null for undefined):
//   { "architecture": "servo" | "adrc", "intent": "inactive" | "boost",
//     "feasible": bool, "reason": string,
//     "existence": { "exists", "steps": [..], "steady_state_inputs": [..],
//                    "largest_trackable_step": {"positive", "negative"},
//                    "existence_bound": number|null, "plant_dc_gain" },
//     "adjoint_bandwidth": { "omega_a", "zeta", "wn", "binding" },
//     "reference_class": { "sigma_r", "bandwidth" },
//     "pole_selection": { "zeta", "wn", "wn_from", "far_pole_ratio",
//                         "observer_ratio" },
//     "search": { "speed", "speed_meaning", "limiting_constraint", "evaluations",
//                 "effort_margin", "n_min" },
//     "servo": { "K": [..], "k_i", "L": [..], "k_aw", "observer_form": "current",
//                "poles_s", "poles_z", "achieved_poles_z", "observer_poles_s",
//                "observer_poles_z", "achieved_observer_poles_z", "gain_boost" },   (servo only)
//     "adrc": { "b0", "wc", "wo", "observer_bandwidth_ratio", "k": [..],
//               "l_continuous": [..], "L": [..], "observer_form": "current",
//               "closed_loop_poles_s", "closed_loop_poles_z" },                      (adrc only)
//     "quasilinear": { "N", "mu_u", "sigma_u", "sigma_e", "sigma_u_linear",
//                      "sigma_u_bound", "solutions": [{"N","mu_u","sigma_u","sigma_e"}] },
//     "controller": { "order", "sample_time", "Ac", "Br", "By", "Bv", "Cc", "Dr", "Dy",
//                     "init_per_y", "state_names", "limits": [lo, hi] },
//     "margins": { "phase_margin_deg", "gain_margin_db", "lower_gain_margin_db",
//                  "modulus_margin", "max_pole_modulus" },
//     "simulated": { "max_abs_u", "min_u", "max_u", "limit_usage", "saturated_fraction",
//                    "overshoot_pct", "settling_time_s", "rise_time_s",
//                    "steady_state_error", "meets_specs" } }
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "compiler/design/adrc_design.h"
#include "compiler/design/discrete_controller.h"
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
  // The exact-tracking domain (e_ss = 0, a controller with integral action):
  double largest_positive_step = 0.0;      // hi P0 (P0 > 0) or lo P0 (P0 < 0); inf with P0 = inf
  double largest_negative_step = 0.0;      // lo P0 (P0 > 0) ...; -inf with P0 = inf
  // With a steady-state error spec: hi P0 / (1 - e_ss*) (section 3), the
  // largest step the verdict `exists` admits.
  std::optional<double> existence_bound;
  double plant_dc_gain = 0.0;              // P0 (+-inf for a free integrator)
  std::string reason;
};

// Section 3 for the declared steps and limits, from qlc/trackable_domain.h:
// exists = qlc::CheckControllerExistence for the declared steps with e_ss* of
// the spec (0 without one), i.e. r0 <= hi P0 / (1 - e_ss*) and the mirror for
// negative steps; beside it the exact-tracking domain P0 [lo, hi].
StepExistence CheckStepExistence(const Problem& problem);

struct DesignResult {
  bool feasible = false;     // a design was produced and meets every spec in simulation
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

nlohmann::json ToJson(const DesignResult& result);

}  // namespace qlcc::design
