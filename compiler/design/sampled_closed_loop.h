#pragma once
// The closed loop of a controller with the plant, with the saturation replaced
// by its quasilinear gain, v = N u (qlc-theory.md sections 2 and 6; N = 1 is
// the unsaturated loop, which is LTI). Input r, outputs [y; u], state
// [x_plant; x_controller].
//
// Controller structure (both time bases): x_c+ (or x_c') = Ac x_c + Br r + By y + Bv v,
// u = Cc x_c + Dr r + Dy y, so with y = C x_p and v = N u:
//
//   u      = [Dy C, Cc] X + Dr r
//   X+/X'  = ([A_p, 0; By C, Ac] + N [B_p; Bv] [Dy C, Cc]) X + ([0; Br] + N [B_p; Bv] Dr) r
//
// Sampled: the plant enters as its exact ZOH sampling (A_p = Ad, B_p = Bd), so
// the model is exact at the sampling instants for a piecewise-constant r.
#include "compiler/controller/discrete_controller.h"
#include "compiler/lti/discretize.h"
#include "compiler/lti/state_space.h"

namespace qlcc::design {

// plant_zoh: the ZOH-sampled plant at controller.sample_time (strictly proper).
lti::DiscreteStateSpace SampledClosedLoop(const lti::DiscreteStateSpace& plant_zoh,
                                          const DiscreteController& controller, double N);

// controller: continuous, B = [Br, By, Bv] (nc x 3), C = Cc, D = [Dr, Dy, 0].
lti::StateSpace ContinuousClosedLoop(const lti::StateSpace& plant, const lti::StateSpace& controller,
                                     double N);

}  // namespace qlcc::design
