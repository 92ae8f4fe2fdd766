#pragma once
// FNV-1a, 64 bits (Fowler, Noll, Vo; offset basis 14695981039346656037,
// prime 1099511628211): the spec hash in the banner of generated files.
// Not cryptographic: it identifies which spec text produced a file.
#include <cstdint>
#include <string_view>
#include <string>

namespace qlcc::codegen {

uint64_t Fnv1a64(std::string_view bytes);
// 16 lower-case hex digits.
std::string Fnv1a64Hex(std::string_view bytes);

}  // namespace qlcc::codegen
