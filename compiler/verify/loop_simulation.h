#pragma once
// The sampled, saturated loop of a verification run: the discrete controller
// (design/discrete_controller.h, the same update the emitted C runs) at its
// sample time T against the continuous plant behind a PlantSimulator:
//
//   at t_k = k T:   y_k = plant output,  (u_k, v_k) = ControllerUpdate(r_k, y_k + n_k)
//   on [t_k, t_k + T): plant input v_k + d(t) (v_{k-1} + d(t) with a
//                     computation delay), integrated in `sub_steps` equal
//                     sub-steps with d held over each sub-step
//
// The loop starts at rest: plant Reset() (or, for a bumpless start away from
// the origin, at rest at y0 + rest_output), y0 = its output, controller
// Init(y0); r = y0 + initial_reference for t < step_time_s, then
// y0 + reference_step (a plain step: step_time_s = 0).
// The plant output is recorded at every sub-step (the fine grid) so that an
// overshoot between samples is not missed.
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "compiler/controller/controller_implementation.h"
#include "compiler/controller/discrete_controller.h"
#include "compiler/spec/spec.h"
#include "compiler/verify/plant_simulator.h"

namespace qlcc::verify {

// A load disturbance at the plant input (plant input = v + d).
struct LoadDisturbance {
  enum class Kind { kNone, kStep, kRandom };
  Kind kind = Kind::kNone;
  double step = 0.0;        // kStep: d = step for start_s <= t < end_s
  double start_s = 0.0;     // kStep
  double end_s = std::numeric_limits<double>::infinity();  // kStep: a pulse when finite
  RandomSignal random;      // kRandom: coloured Gaussian (verify/colored_noise.h)
  std::uint64_t seed = 20261212;  // kRandom
};

// Noise added to each sample of the measurement the controller reads (the
// recorded y stays the plant's output): white samples of standard deviation
// sigma, or the coloured noise of verify/colored_noise.h sampled at T.
struct MeasurementNoise {
  SensorNoise noise;
  std::uint64_t seed = 20261213;
};

struct LoopScenario {
  double reference_step = 0.0;     // r = y0 + reference_step for t >= step_time_s
  double initial_reference = 0.0;  // r = y0 + initial_reference for t < step_time_s
  double step_time_s = 0.0;        // a sample time: the switch is at sample round(step_time_s / T)
  double rest_output = 0.0;        // != 0: the plant starts at rest at this output (ResetToOutput)
  // With rest_output: the loop (the controller's init, r) stays at the
  // origin's output, so the plant starts displaced from where the loop holds
  // it (an initial deviation), instead of a bumpless start at rest_output.
  bool displaced_start = false;
  double duration_s = 0.0;         // number of samples: round(duration_s / T), at least 1
  // With rest_output: the input limits (deviations) the rest state's input
  // must lie strictly inside. A rest state the actuator cannot hold is not
  // one the loop starts from (e.g. the maglev's gap crossing zero).
  std::optional<Saturation> rest_input_limits;
  LoadDisturbance disturbance;
  std::optional<MeasurementNoise> measurement_noise;
};

struct LoopSimulationOptions {
  int sub_steps = 10;  // plant sub-steps per sample (1: the output at the samples only)
  // 1: the command of sample k is applied over [t_{k+1}, t_{k+2}) (the plant
  // holds the previous command, at first the rest input, over [t_k, t_{k+1})).
  int computation_delay = 0;
  // false: the fine grid (t_fine, y_fine, d_fine) is not recorded, for the
  // long random runs whose figures come from the samples.
  bool record_fine_grid = true;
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

// Throws NumericalError when the sample time is not positive, when the
// simulated output becomes non-finite (a diverging loop), and when the plant
// cannot rest at scenario.rest_output.
LoopTrajectory SimulateSampledLoop(PlantSimulator& plant, ControllerImplementation& controller, double sample_time,
                                   const LoopScenario& scenario, const LoopSimulationOptions& options = {});
// The float64 update of `controller` (Float64Implementation).
LoopTrajectory SimulateSampledLoop(PlantSimulator& plant,
                                   const DiscreteController& controller,
                                   const LoopScenario& scenario,
                                   const LoopSimulationOptions& options = {});

}  // namespace qlcc::verify
