#include "compiler/design/random_load_comparison.h"

#include <algorithm>
#include <cmath>

#include "compiler/design/baselines.h"
#include "compiler/lti/numerical_error.h"
#include "compiler/verify/loop_simulation.h"
#include "compiler/verify/plant_simulator.h"
#include "compiler/verify/step_metrics.h"
#include "compiler/verify/verify_design.h"

namespace qlcc::design {

std::optional<RandomLoadScenario> RandomLoadComparisonScenario(const Problem& problem) {
  const Spec& spec = problem.spec;
  if (spec.reference.kind != Reference::Kind::kStep || !spec.disturbance || !spec.implementation) return std::nullopt;
  RandomLoadScenario s;
  s.step = spec.reference.step_max;
  s.duration_s = std::max(kBaselineMinDuration, kBaselineSettlingMultiple * spec.specs.settling_time_s.value_or(0.2));
  s.window_start_s = 0.5 * s.duration_s;
  return s;
}

std::optional<RandomLoadRun> MeasureUnderRandomLoad(const Problem& problem, const DiscreteController& controller) {
  const std::optional<RandomLoadScenario> s = RandomLoadComparisonScenario(problem);
  if (!s) return std::nullopt;
  const verify::VerifyOptions o = verify::VerifyOptionsForSpec(problem.spec);
  verify::LoopScenario scenario;
  scenario.reference_step = s->step;
  scenario.duration_s = s->duration_s;
  scenario.disturbance.kind = verify::LoadDisturbance::Kind::kRandom;
  scenario.disturbance.random = *problem.spec.disturbance;
  if (problem.spec.noise) scenario.measurement_noise = verify::MeasurementNoise{*problem.spec.noise};
  RandomLoadRun run;
  try {
    verify::LinearPlantSimulator plant(problem.plant_ss);
    const verify::LoopTrajectory tr = verify::SimulateSampledLoop(plant, controller, scenario, o.simulation);
    // The step's transient: the fine grid up to the window.
    std::vector<double> t_first, y_first;
    for (std::size_t j = 0; j < tr.t_fine.size() && tr.t_fine[j] <= s->window_start_s; ++j) {
      t_first.push_back(tr.t_fine[j]);
      y_first.push_back(tr.y_fine[j]);
    }
    const verify::StepResponseMetrics m = verify::ComputeStepResponseMetrics(t_first, y_first, tr.y0, s->step);
    run.overshoot_pct = m.overshoot_pct;
    run.rise_time_s = m.rise_time_s;
    const verify::EffortMetrics e = verify::ComputeEffortMetrics(tr.u, controller.limits);
    run.max_abs_u = e.max_abs_u;
    run.saturated_fraction = e.saturated_fraction;
    double sum_e2 = 0.0, sum_u = 0.0, sum_u2 = 0.0;
    long n = 0;
    for (std::size_t k = 0; k < tr.t.size(); ++k) {
      if (tr.t[k] < s->window_start_s) continue;
      const double dev = tr.y[k] - tr.r[k];
      sum_e2 += dev * dev;
      sum_u += tr.u[k];
      sum_u2 += tr.u[k] * tr.u[k];
      ++n;
    }
    if (n > 1) {
      run.deviation_rms = std::sqrt(sum_e2 / n);
      const double mean = sum_u / n;
      run.sigma_u = std::sqrt(std::max(0.0, (sum_u2 - n * mean * mean) / (n - 1)));
    }
    run.t = tr.t;
    run.y.reserve(tr.y.size());
    run.r.reserve(tr.r.size());
    for (double y : tr.y) run.y.push_back(y - tr.y0);
    for (double r : tr.r) run.r.push_back(r - tr.y0);
    run.u = tr.u;
  } catch (const NumericalError& e) {
    run = RandomLoadRun{};
    run.stable = false;
    run.note = std::string("diverges: ") + e.what();
  }
  return run;
}

}  // namespace qlcc::design
