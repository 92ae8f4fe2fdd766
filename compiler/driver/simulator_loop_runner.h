#pragma once
// The closed-loop runner of code generation (codegen/quantized_loop_check.h)
// on the verification stage's plant simulator (verify/plant_simulator.h):
// the quantized controller the C runs is re-verified against the same plant
// model as the design (exact ZOH for a linear plant, the integrated
// equations for a nonlinear one), not against a second plant model.
//
// Each scenario: plant Reset() (its rest state, output y_rest), controller
// init at y_rest, then for k = 0 .. steps-1:
//   y_k = plant output, v_k = controller step(r, y_k), plant advanced over
//   one sample time with v_k held (the actuator's ZOH).
// The scenarios of codegen::DefaultLoopScenarios start at rest at y0 = 0,
// which is the rest output of both simulators (deviation variables); a
// scenario with another y0 is a caller's bug (std::invalid_argument).
#include <functional>
#include <memory>
#include <vector>

#include "compiler/codegen/quantized_loop_check.h"
#include "compiler/verify/plant_factory.h"

namespace qlcc::driver {

using verify::PlantFactory;

// computation_delay 1: the command of sample k acts from t_{k+1} (the plant
// holds its rest input over the first sample).
codegen::ClosedLoopRunner MakeSimulatorLoopRunner(PlantFactory make_plant, double sample_time,
                                                  std::vector<codegen::LoopScenario> scenarios,
                                                  int computation_delay = 0);

}  // namespace qlcc::driver
