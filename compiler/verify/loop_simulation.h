#pragma once
// The sampled, saturated loop of a verification run: the discrete controller
// (design/discrete_controller.h, the same update the emitted C runs) at its
// sample time T against the continuous plant behind a PlantSimulator:
//
//   at t_k = k T:   y_k = plant output,  (u_k, v_k) = ControllerUpdate(r_k, y_k)
//   on [t_k, t_k + T): plant input v_k + d(t), integrated in `sub_steps`
//                     equal sub-steps with d held over each sub-step
//
// The loop starts at rest: plant Reset(), y0 = its output, controller state
// InitControllerState(y0), r = y0 + reference_step from t = 0 on.
// The plant output is recorded at every sub-step (the fine grid) so that an
// overshoot between samples is not missed.
#include <cstdint>
#include <vector>

#include "compiler/controller/discrete_controller.h"
#include "compiler/spec/spec.h"
#include "compiler/verify/plant_simulator.h"

namespace qlcc::verify {

// A load disturbance at the plant input (plant input = v + d).
struct LoadDisturbance {
  enum class Kind { kNone, kStep, kRandom };
  Kind kind = Kind::kNone;
  double step = 0.0;        // kStep: d = step for t >= start_s
  double start_s = 0.0;     // kStep
  RandomSignal random;      // kRandom: coloured Gaussian (verify/colored_noise.h)
  std::uint64_t seed = 20261212;  // kRandom
};

struct LoopScenario {
  double reference_step = 0.0;  // r = y0 + reference_step for t >= 0
  double duration_s = 0.0;      // number of samples: round(duration_s / T), at least 1
  LoadDisturbance disturbance;
};

struct LoopSimulationOptions {
  int sub_steps = 10;  // plant sub-steps per sample (1: the output at the samples only)
};

struct LoopTrajectory {
  double sample_time = 0.0;
  double y0 = 0.0;
  // At the samples t_k = k T, k = 0 .. K-1.
  std::vector<double> t, r, y, u, v;
  // Fine grid t_j = j T / sub_steps, j = 0 .. K sub_steps (the last point is
  // the output at K T); d_fine[j] is the disturbance held over sub-step j
  // (one fewer entry than y_fine).
  std::vector<double> t_fine, y_fine, d_fine;
};

// Throws NumericalError when the sample time is not positive, and when the
// simulated output becomes non-finite (a diverging loop).
LoopTrajectory SimulateSampledLoop(PlantSimulator& plant,
                                   const DiscreteController& controller,
                                   const LoopScenario& scenario,
                                   const LoopSimulationOptions& options = {});

}  // namespace qlcc::verify
