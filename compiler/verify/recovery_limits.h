#pragma once
// How far the saturated loop of an open-loop unstable plant is stable: a
// saturated actuator can hold such a plant only in a bounded region, so the
// loop recovers from small upsets and diverges from large ones. Measured by
// simulation (bisection on the size, on a logarithmic scale):
//   - load pulses at the plant input, d = size for `duration` from t = 0 with
//     the loop at rest, for each duration: the largest size it recovers from;
//   - an initial deviation: the plant at rest at output y0 + deviation (held
//     there, then released), the controller initialized at y0 and r = y0:
//     the largest deviation of each sign it recovers from.
// Recovered = the run stays finite and ends (its last 10 %) inside the
// settling band of the largest declared step around y0.
#include <optional>
#include <string>
#include <vector>

#include "compiler/controller/controller_implementation.h"
#include "compiler/spec/spec.h"
#include "compiler/verify/plant_factory.h"

namespace qlcc::verify {

struct RecoveryBound {
  double largest_recovered = 0.0;  // 0: not even the smallest size tried
  double smallest_failed = 0.0;    // +inf: recovered from the largest size tried
};

struct PulseRecovery {
  double duration_s = 0.0;
  RecoveryBound size;  // in the plant input's units
};

struct RecoveryLimits {
  std::vector<PulseRecovery> pulses;
  std::optional<RecoveryBound> deviation_positive, deviation_negative;
  std::string deviation_note;  // why no deviation was measured
  double band = 0.0;           // the recovery band around y0
  double run_s = 0.0;          // the length of each run after the upset
};

struct RecoveryOptions {
  std::vector<double> pulse_durations_s;  // e.g. one sample, ten samples, the loop's time constant
  double run_s = 0.0;                     // after the upset
  double band = 0.0;                      // the recovery band
  double smallest = 1e-6, largest = 1e3;  // the sizes tried, as multiples of `scale`
  double pulse_scale = 1.0;               // the actuator range
  double deviation_scale = 1.0;           // the largest declared step
  int bisections = 14;
  int sub_steps = 10;
  int computation_delay = 0;  // LoopSimulationOptions::computation_delay
  // The initial deviations start from rest states whose input lies inside
  // these (LoopScenario::rest_input_limits); none: any rest state.
  std::optional<Saturation> input_limits;
};

RecoveryLimits MeasureRecoveryLimits(const PlantFactory& make_plant, ControllerImplementation& controller,
                                     double sample_time, const RecoveryOptions& options);

}  // namespace qlcc::verify
