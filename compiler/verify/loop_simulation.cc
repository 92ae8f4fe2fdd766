#include "compiler/verify/loop_simulation.h"

#include <cmath>
#include <memory>

#include <fmt/format.h>

#include "compiler/lti/numerical_error.h"
#include "compiler/verify/colored_noise.h"

namespace qlcc::verify {

LoopTrajectory SimulateSampledLoop(PlantSimulator& plant, ControllerImplementation& controller, double sample_time,
                                   const LoopScenario& scenario, const LoopSimulationOptions& options) {
  const double T = sample_time;
  if (!(T > 0.0) || !std::isfinite(T)) {
    throw NumericalError(fmt::format("verification: the controller's sample time is {} s", T),
                         "discretize the controller at a positive sample time");
  }
  const int sub = std::max(1, options.sub_steps);
  const double dt = T / sub;
  const long samples = std::max(1L, std::lround(scenario.duration_s / T));

  const LoadDisturbance& dist = scenario.disturbance;
  std::unique_ptr<ColoredNoise> noise;
  if (dist.kind == LoadDisturbance::Kind::kRandom)
    noise = std::make_unique<ColoredNoise>(dist.random, dt, dist.seed);

  std::unique_ptr<ColoredNoise> coloured_measurement;
  std::unique_ptr<GaussianGenerator> white_measurement;
  double measurement_sigma = 0.0;
  if (scenario.measurement_noise) {
    const SensorNoise& n = scenario.measurement_noise->noise;
    if (n.bandwidth) {
      coloured_measurement =
          std::make_unique<ColoredNoise>(RandomSignal{n.sigma, 0.0, *n.bandwidth}, T, scenario.measurement_noise->seed);
    } else {
      white_measurement = std::make_unique<GaussianGenerator>(scenario.measurement_noise->seed);
      measurement_sigma = n.sigma;
    }
  }

  LoopTrajectory tr;
  tr.sample_time = T;
  plant.Reset();
  const double origin = plant.Output();
  if (scenario.rest_output != 0.0 && !plant.ResetToOutput(origin + scenario.rest_output)) {
    throw NumericalError(fmt::format("verification: the plant cannot rest at output {}", scenario.rest_output),
                         "start the run at the operating point");
  }
  if (scenario.rest_output != 0.0 && scenario.rest_input_limits &&
      !(plant.RestInput() > scenario.rest_input_limits->min && plant.RestInput() < scenario.rest_input_limits->max)) {
    throw NumericalError(fmt::format("verification: the plant rests at output {} only with the input {} (a "
                                     "deviation), outside the limits [{}, {}]",
                                     scenario.rest_output, plant.RestInput(), scenario.rest_input_limits->min,
                                     scenario.rest_input_limits->max),
                         "start the run where the actuator can hold the plant");
  }
  tr.y0 = scenario.displaced_start ? origin : plant.Output();
  const long switch_sample = std::lround(scenario.step_time_s / T);
  // The sub-steps [first, last) a step disturbance acts on (integers, so that
  // a pulse of one sample lasts exactly `sub` sub-steps).
  const long first_disturbed = static_cast<long>(std::ceil(dist.start_s / dt - 1e-9));
  const long last_disturbed =
      std::isfinite(dist.end_s) ? std::lround(dist.end_s / dt) : std::numeric_limits<long>::max();
  controller.Init(tr.y0);

  for (std::vector<double>* at_samples : {&tr.t, &tr.r, &tr.y, &tr.u, &tr.v}) at_samples->reserve(samples);
  const bool fine = options.record_fine_grid;
  if (fine) {
    tr.t_fine.reserve(samples * sub + 1);
    tr.y_fine.reserve(samples * sub + 1);
    tr.d_fine.reserve(samples * sub);
    tr.t_fine.push_back(0.0);
    tr.y_fine.push_back(plant.Output());
  }
  // With a computation delay the plant holds its rest input until the first
  // command takes effect.
  double held = plant.RestInput();
  for (long k = 0; k < samples; ++k) {
    const double y = plant.Output();
    const double r = tr.y0 + (k < switch_sample ? scenario.initial_reference : scenario.reference_step);
    double measured = y;
    if (coloured_measurement) {
      measured += coloured_measurement->Value();
      coloured_measurement->Advance();
    } else if (white_measurement) {
      measured += measurement_sigma * white_measurement->Next();
    }
    const ControllerStep step = controller.Step(r, measured);
    tr.t.push_back(k * T);
    tr.r.push_back(r);
    tr.y.push_back(y);
    tr.u.push_back(step.u);
    tr.v.push_back(step.v);
    if (options.computation_delay == 0) held = step.v;
    const double applied = held;
    held = step.v;
    for (int j = 0; j < sub; ++j) {
      const long index = k * sub + j;  // sub-step [index dt, (index + 1) dt)
      double d = 0.0;
      if (dist.kind == LoadDisturbance::Kind::kStep) {
        // On the sub-step grid: a step starting inside a sub-step takes
        // effect at the next one; a pulse ends at the sub-step nearest end_s.
        d = (index >= first_disturbed && index < last_disturbed) ? dist.step : 0.0;
      } else if (noise) {
        d = noise->Value();
        noise->Advance();
      }
      plant.Advance(applied + d, dt);
      if (fine) {
        tr.d_fine.push_back(d);
        tr.t_fine.push_back((index + 1) * dt);
        tr.y_fine.push_back(plant.Output());
      }
    }
    if (!std::isfinite(plant.Output())) {
      throw NumericalError(
          fmt::format("verification: the simulated loop diverged at t = {} s", (k + 1) * T),
          "the sampled loop is unstable: check the closed-loop poles of the design");
    }
  }
  return tr;
}

}  // namespace qlcc::verify

namespace qlcc::verify {

LoopTrajectory SimulateSampledLoop(PlantSimulator& plant, const DiscreteController& controller,
                                   const LoopScenario& scenario, const LoopSimulationOptions& options) {
  Float64Implementation implementation(controller);
  return SimulateSampledLoop(plant, implementation, controller.sample_time, scenario, options);
}

}  // namespace qlcc::verify
