// libFuzzer target over a spec given as bytes: see spec_pipeline.h
// for the stages and what counts as a bug. Built only with -DQLCC_FUZZ=ON and
// clang (`make fuzz`).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "tests/fuzz/spec_pipeline.h"

// Bounds per input for the instrumented build (about 50x slower than
// Release): design for plants of order <= 8, servo and ADRC only, and a
// Monte Carlo of a few time constants at a coarse step (a loop with poles
// 10^4 apart took minutes at the ctest settings).
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  qlcc::fuzz::SpecPipelineOptions options;
  options.max_design_order = 8;
  options.design_tf = false;
  options.monte_carlo_horizon = 2;
  options.monte_carlo_burn_in = 1;
  options.monte_carlo_step_fraction = 0.1;
  qlcc::fuzz::RunSpecPipeline(std::string_view(reinterpret_cast<const char*>(data), size), options);
  return 0;
}
