#pragma once
// Standard normal deviates from Marsaglia's polar method on mt19937_64, so
// that the sequence is fixed by the seed on every platform (the output of
// std::normal_distribution is implementation-defined). The one generator of
// the Monte Carlo runs (qlc/monte_carlo.h) and the colored noise of the
// verification stage (verify/colored_noise.h).
#include <cstdint>
#include <random>

namespace qlcc::qlc {

class GaussianGenerator {
 public:
  explicit GaussianGenerator(std::uint64_t seed) : engine_(seed) {}
  double Next();  // a standard normal deviate

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace qlcc::qlc
