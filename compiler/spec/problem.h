#pragma once
// A validated spec lowered to what the analysis needs: the LTI plant in both
// forms, its DC gain, the limits and the specs (the "lower" step of docs/architecture.md).
#include "compiler/lti/state_space.h"
#include "compiler/lti/transfer_function.h"
#include "compiler/spec/diagnostic.h"
#include "compiler/spec/spec.h"

namespace qlcc {

struct Problem {
  Spec spec;
  lti::TransferFunction plant_tf;  // G_P(s), from any plant form
  lti::StateSpace plant_ss;        // the given realization (ss, nonlinear) or ToStateSpace(plant_tf)
  lti::DcGain plant_dc;            // P0
  // The operating point in absolute units: plant.operating_point, or for a
  // nonlinear plant the solved equilibrium (u0, y0 = output_scale h(x0, u0));
  // zero otherwise.
  SignalOffsets offsets;
};

struct LowerResult {
  std::optional<Problem> problem;
  Diagnostics diagnostics;  // e.g. a nonlinear plant with no equilibrium
};
LowerResult Lower(const Spec& spec);

}  // namespace qlcc
