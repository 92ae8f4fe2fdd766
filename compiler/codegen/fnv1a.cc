#include "compiler/codegen/fnv1a.h"

#include <fmt/format.h>

namespace qlcc::codegen {

uint64_t Fnv1a64(std::string_view bytes) {
  uint64_t hash = 14695981039346656037ull;
  for (unsigned char byte : bytes) {
    hash ^= byte;
    hash *= 1099511628211ull;
  }
  return hash;
}

std::string Fnv1a64Hex(std::string_view bytes) { return fmt::format("{:016x}", Fnv1a64(bytes)); }

}  // namespace qlcc::codegen
