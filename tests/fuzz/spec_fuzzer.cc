// libFuzzer target over a spec given as bytes (issue 8): see spec_pipeline.h
// for the stages and what counts as a bug. Built only with -DQLCC_FUZZ=ON and
// clang (`make fuzz`).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "tests/fuzz/spec_pipeline.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  qlcc::fuzz::RunSpecPipeline(std::string_view(reinterpret_cast<const char*>(data), size));
  return 0;
}
