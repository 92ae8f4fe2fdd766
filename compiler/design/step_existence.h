#pragma once
// The existence check of the design (qlc-theory.md section 3), for the
// declared steps and limits, through qlc::CheckControllerExistence, the same
// function the analysis and `qlcc check` use: every declared step must
// satisfy lo P0 / (1 - e_ss*) <= r0 <= hi P0 / (1 - e_ss*) (P0 > 0; e_ss* = 0
// without a steady-state spec). Beside it the exact-tracking domain P0 [lo, hi].
// With a recovery spec for load steps, each load at each level it is verified
// at must also be holdable within the recovery band (qlc/load_hold.h).
#include <string>
#include <vector>

#include "compiler/spec/problem.h"

namespace qlcc::design {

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
  // Where the spec gives what cannot be met, and what to change.
  std::string pointer = "/reference/step";
  std::string hint;
};

StepExistence CheckStepExistence(const Problem& problem);

}  // namespace qlcc::design
