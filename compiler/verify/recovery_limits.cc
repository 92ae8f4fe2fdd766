#include "compiler/verify/recovery_limits.h"

#include <cmath>
#include <limits>

#include "compiler/lti/numerical_error.h"
#include "compiler/verify/loop_simulation.h"

namespace qlcc::verify {
namespace {

// The last 10 % of the run inside the band around the loop's own rest output.
bool Recovered(const LoopTrajectory& tr, double band) {
  const std::size_t n = tr.y_fine.size();
  for (std::size_t j = n - std::max<std::size_t>(1, n / 10); j < n; ++j)
    if (!(std::abs(tr.y_fine[j] - tr.y0) <= band)) return false;
  return true;
}

// Bisection on log(size) between options.smallest and options.largest
// (times scale) of a predicate that holds for small sizes.
RecoveryBound Bisect(const std::function<bool(double)>& recovers, double scale, const RecoveryOptions& o) {
  RecoveryBound b;
  double lo = o.smallest * scale, hi = o.largest * scale;
  if (!recovers(lo)) {
    b.smallest_failed = lo;
    return b;
  }
  if (recovers(hi)) {
    b.largest_recovered = hi;
    b.smallest_failed = std::numeric_limits<double>::infinity();
    return b;
  }
  for (int i = 0; i < o.bisections; ++i) {
    const double mid = std::sqrt(lo * hi);
    (recovers(mid) ? lo : hi) = mid;
  }
  b.largest_recovered = lo;
  b.smallest_failed = hi;
  return b;
}

}  // namespace

RecoveryLimits MeasureRecoveryLimits(const PlantFactory& make_plant, ControllerImplementation& controller,
                                     double sample_time, const RecoveryOptions& o) {
  RecoveryLimits limits;
  limits.band = o.band;
  limits.run_s = o.run_s;
  LoopSimulationOptions sim;
  sim.sub_steps = o.sub_steps;
  sim.computation_delay = o.computation_delay;
  auto run = [&](const LoopScenario& scenario) {
    try {
      const std::unique_ptr<PlantSimulator> plant = make_plant();
      return Recovered(SimulateSampledLoop(*plant, controller, sample_time, scenario, sim), o.band);
    } catch (const NumericalError&) {
      return false;  // diverged, or the plant left the domain of its equations
    }
  };
  for (double duration : o.pulse_durations_s) {
    PulseRecovery p;
    p.duration_s = duration;
    p.size = Bisect(
        [&](double size) {
          LoopScenario s;
          s.duration_s = duration + o.run_s;
          s.disturbance.kind = LoadDisturbance::Kind::kStep;
          s.disturbance.step = size;
          s.disturbance.start_s = 0.0;
          s.disturbance.end_s = duration;
          return run(s);
        },
        o.pulse_scale, o);
    limits.pulses.push_back(p);
  }
  {
    const std::unique_ptr<PlantSimulator> probe = make_plant();
    if (!probe->ResetToOutput(probe->Output() + o.deviation_scale)) {
      limits.deviation_note = "the plant's simulator cannot start at rest away from its operating point";
      return limits;
    }
  }
  for (double sign : {1.0, -1.0}) {
    const RecoveryBound b = Bisect(
        [&](double size) {
          LoopScenario s;
          s.duration_s = o.run_s;
          s.rest_output = sign * size;
          s.rest_input_limits = o.input_limits;
          s.displaced_start = true;
          return run(s);
        },
        o.deviation_scale, o);
    (sign > 0 ? limits.deviation_positive : limits.deviation_negative) = b;
  }
  return limits;
}

}  // namespace qlcc::verify
