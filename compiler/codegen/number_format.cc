#include "compiler/codegen/number_format.h"

#include <charconv>
#include <cmath>
#include <stdexcept>
#include <system_error>

namespace qlcc::codegen {
namespace {

// A decimal from to_chars is a C literal of integer type when it has neither
// a point nor an exponent ("3"): make it floating.
std::string AsFloatingLiteral(std::string text) {
  if (text.find_first_of(".e") == std::string::npos) text += ".0";
  return text;
}

template <typename T>
std::string ShortestDecimal(T value) {
  if (!std::isfinite(value)) {
    throw std::invalid_argument("qlcc codegen: a coefficient is not finite");
  }
  char buffer[64];
  auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
  if (ec != std::errc()) throw std::runtime_error("qlcc codegen: to_chars failed");
  return AsFloatingLiteral(std::string(buffer, end));
}

}  // namespace

std::string FormatDoubleLiteral(double value) { return ShortestDecimal(value); }

std::string FormatFloatLiteral(double value) {
  return ShortestDecimal(static_cast<float>(value)) + "f";
}

std::string FormatIntLiteral(int64_t value, int bits) {
  const int64_t most_negative = bits >= 64 ? INT64_MIN : -(int64_t{1} << (bits - 1));
  // Unsuffixed decimal literals take the first of int, long, long long that
  // holds them, so no suffix is needed on any target.
  if (value == most_negative) return "(" + std::to_string(value + 1) + " - 1)";
  return std::to_string(value);
}

}  // namespace qlcc::codegen
