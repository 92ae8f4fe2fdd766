#pragma once
// The plants besides the nominal one that a design is verified on, from
// plant.uncertainty: the plant k G for k at both corners of the gain range
// and at kGainSamples seeded uniform draws inside it. Each is the nominal
// problem with G_P, its realization and P0 multiplied by k (in deviations:
// the operating point stays where the spec puts it).
#include <cstdint>
#include <string>
#include <vector>

#include "compiler/spec/problem.h"

namespace qlcc {

inline constexpr int kGainSamples = 3;
inline constexpr std::uint64_t kGainSampleSeed = 20261212;

struct UncertainPlant {
  double gain = 1.0;
  std::string kind;  // "corner" or "sample"
  Problem problem;   // its spec has no uncertainty left
};

// kGainSamples seeded uniform draws in [lo, hi) (splitmix64 from
// kGainSampleSeed), in draw order: the samples of a gain range and of an
// operating-point range.
std::vector<double> RangeSamples(double lo, double hi);

// Empty without plant.uncertainty. Corners first (lo, then hi), then the
// samples in draw order.
std::vector<UncertainPlant> UncertainPlants(const Problem& nominal);

// The nominal problem with the plant multiplied by `gain`.
Problem ScaledPlant(const Problem& nominal, double gain);

}  // namespace qlcc
