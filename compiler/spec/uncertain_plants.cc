#include "compiler/spec/uncertain_plants.h"

namespace qlcc {
namespace {

// splitmix64 (Steele, Lea and Flood 2014): a seeded, portable stream of
// 64-bit values, so that the samples are the same on every machine.
std::uint64_t SplitMix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

// Uniform in [0, 1) from the top 53 bits.
double Uniform(std::uint64_t& state) { return static_cast<double>(SplitMix64(state) >> 11) * 0x1.0p-53; }

}  // namespace

Problem ScaledPlant(const Problem& nominal, double gain) {
  Problem p = nominal;
  p.spec.plant.gain_range.reset();
  p.spec.plant.tf.num *= gain;
  p.plant_tf.num *= gain;
  p.plant_ss.C *= gain;
  p.plant_ss.D *= gain;
  p.plant_dc = lti::ComputeDcGain(p.plant_tf);
  return p;
}

std::vector<UncertainPlant> UncertainPlants(const Problem& nominal) {
  std::vector<UncertainPlant> out;
  const auto& range = nominal.spec.plant.gain_range;
  if (!range) return out;
  const auto [lo, hi] = *range;
  for (double k : {lo, hi})
    if (k != 1.0) out.push_back({k, "corner", ScaledPlant(nominal, k)});
  for (double k : RangeSamples(lo, hi)) out.push_back({k, "sample", ScaledPlant(nominal, k)});
  return out;
}

std::vector<double> RangeSamples(double lo, double hi) {
  std::vector<double> out;
  std::uint64_t state = kGainSampleSeed;
  for (int i = 0; i < kGainSamples; ++i) out.push_back(lo + (hi - lo) * Uniform(state));
  return out;
}

}  // namespace qlcc
