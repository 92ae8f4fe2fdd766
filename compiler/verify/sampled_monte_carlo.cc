#include "compiler/verify/sampled_monte_carlo.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <fmt/format.h>

#include "compiler/lti/numerical_error.h"
#include "compiler/verify/colored_noise.h"
#include "compiler/verify/plant_simulator.h"

namespace qlcc::verify {

namespace {

struct Moments {
  double n = 0.0, sum = 0.0, sum_sq = 0.0;
  void Add(double x) {
    n += 1.0;
    sum += x;
    sum_sq += x * x;
  }
  double Mean() const { return n > 0 ? sum / n : 0.0; }
  double Std() const {
    if (n < 2) return 0.0;
    const double m = Mean();
    return std::sqrt(std::max(0.0, (sum_sq - n * m * m) / (n - 1.0)));
  }
};

}  // namespace

qlc::MonteCarloResult SimulateSampledSaturatedLoop(const lti::StateSpace& plant,
                                                   const DiscreteController& controller,
                                                   const RandomSignal& reference,
                                                   double time_constant_s,
                                                   const SampledMonteCarloOptions& options) {
  const double T = controller.sample_time;
  if (!(T > 0.0) || !(time_constant_s > 0.0) || !std::isfinite(time_constant_s)) {
    throw NumericalError("Monte Carlo: the sample time and the loop's time constant must be positive",
                         "check the design's closed-loop poles");
  }
  const int batches = std::max(2, options.batches);
  const auto burn_in = static_cast<std::int64_t>(std::ceil(options.burn_in_time_constants * time_constant_s / T));
  std::int64_t samples = static_cast<std::int64_t>(std::ceil(options.horizon_time_constants * time_constant_s / T));
  samples = std::clamp<std::int64_t>(samples, 100 * batches, options.max_samples);
  samples -= samples % batches;
  const std::int64_t per_batch = samples / batches;

  verify::LinearPlantSimulator sim(plant);
  sim.Reset();
  verify::ColoredNoise noise(reference, T, options.seed);
  ControllerState state = InitControllerState(controller, sim.Output());

  // u is stored for the histogram, whose range is set by its statistics.
  std::vector<double> u_values;
  u_values.reserve(static_cast<std::size_t>(samples));
  Moments u_all, e_all;
  std::int64_t inside = 0, outside = 0;
  std::vector<double> b_mu_u, b_sigma_u, b_sigma_e, b_mu_e;
  Moments u_batch, e_batch;
  const Saturation& sat = controller.limits;
  double held = 0.0;  // the command the plant holds over the sample (at first its rest input)
  for (std::int64_t k = 0; k < burn_in + samples; ++k) {
    const double r = noise.Value();
    const double y = sim.Output();
    const ControllerStep step = ControllerUpdate(controller, &state, r, y);
    if (!std::isfinite(step.u) || !std::isfinite(y)) {
      throw NumericalError(fmt::format("Monte Carlo: the saturated loop diverged after {} samples ({:.6g} s)", k,
                                       static_cast<double>(k) * T),
                           "the design is not stable under this random reference");
    }
    if (options.computation_delay == 0) held = step.v;
    sim.Advance(held, T);
    held = step.v;
    noise.Advance();
    if (k < burn_in) continue;
    const double e = r - y;
    u_values.push_back(step.u);
    u_all.Add(step.u);
    e_all.Add(e);
    u_batch.Add(step.u);
    e_batch.Add(e);
    if (step.u > sat.min && step.u < sat.max) ++inside; else ++outside;
    if (static_cast<std::int64_t>(u_batch.n) == per_batch) {
      b_mu_u.push_back(u_batch.Mean());
      b_sigma_u.push_back(u_batch.Std());
      b_mu_e.push_back(e_batch.Mean());
      b_sigma_e.push_back(e_batch.Std());
      u_batch = {};
      e_batch = {};
    }
  }

  qlc::MonteCarloResult mc;
  mc.mu_u = qlc::BatchMeansEstimate(b_mu_u, u_all.Mean());
  mc.sigma_u = qlc::BatchMeansEstimate(b_sigma_u, u_all.Std());
  mc.mu_e = qlc::BatchMeansEstimate(b_mu_e, e_all.Mean());
  mc.sigma_e = qlc::BatchMeansEstimate(b_sigma_e, e_all.Std());
  mc.samples = samples;
  mc.N_effective = static_cast<double>(inside) / static_cast<double>(samples);
  mc.saturated_fraction = static_cast<double>(outside) / static_cast<double>(samples);
  mc.step = T;
  mc.seed = options.seed;

  // Histogram over mean +- 5 sigma, widened to show the limits when they are near.
  const double mu = u_all.Mean(), sd = std::max(u_all.Std(), 1e-300);
  double lo = mu - 5.0 * sd, hi = mu + 5.0 * sd;
  if (sat.min > lo - 2.0 * sd) lo = std::min(lo, sat.min - 0.5 * sd);
  if (sat.max < hi + 2.0 * sd) hi = std::max(hi, sat.max + 0.5 * sd);
  const int bins = std::max(4, options.histogram_bins);
  for (int i = 0; i <= bins; ++i) mc.u_histogram_edges.push_back(lo + (hi - lo) * i / bins);
  mc.u_histogram_counts.assign(static_cast<std::size_t>(bins), 0);
  for (double u : u_values) {
    const int b = static_cast<int>(std::floor((u - lo) / (hi - lo) * bins));
    if (b >= 0 && b < bins) ++mc.u_histogram_counts[static_cast<std::size_t>(b)];
  }
  return mc;
}

}  // namespace qlcc::verify
