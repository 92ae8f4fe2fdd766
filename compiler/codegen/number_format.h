#pragma once
// Numbers printed into generated C and JSON: exact and deterministic.
// Floating values use the shortest decimal that reads back to the same value
// in the target type (std::to_chars, which is locale-free and fixed by the
// standard), so the emitted literal is the coefficient bit for bit.
#include <cstdint>
#include <string>

namespace qlcc::codegen {

// Shortest round-trip decimal of a double, always a C floating literal
// ("1.0", "-2.5e-07"). Throws std::invalid_argument for NaN or infinity.
std::string FormatDoubleLiteral(double value);

// The value rounded to float, as the shortest decimal that reads back to that
// float, with the "f" suffix ("0.1f").
std::string FormatFloatLiteral(double value);

// A signed integer literal of the given width in bits (16, 32 or 64) that is
// valid C99 for every value, including the most negative one, which has no
// literal of its own: "(-32767 - 1)".
std::string FormatIntLiteral(int64_t value, int bits);

}  // namespace qlcc::codegen
