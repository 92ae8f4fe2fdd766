#pragma once
// Numbers as the command line prints them for people: six significant
// digits, "inf" / "-inf", "undefined" for NaN, never "-0". JSON output keeps
// the round-trip form instead (json_output.h).
#include <cmath>
#include <complex>
#include <string>

#include <fmt/format.h>

namespace qlcc::cli {

inline std::string HumanNumber(double v) {
  if (std::isnan(v)) return "undefined";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return fmt::format("{:.6g}", v + 0.0);  // + 0.0 turns -0 into 0
}

// a, or a + bj / a - bj.
inline std::string HumanComplex(std::complex<double> z) {
  if (z.imag() == 0.0) return HumanNumber(z.real());
  return fmt::format("{} {} {}j", HumanNumber(z.real()), z.imag() < 0 ? "-" : "+", HumanNumber(std::abs(z.imag())));
}

}  // namespace qlcc::cli
