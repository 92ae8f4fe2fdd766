#include "compiler/report/format_number.h"

#include <cmath>

#include <fmt/format.h>

namespace qlcc::report {
namespace {

// "1.2300" -> "1.23", "1.000e+08" -> "1e+08".
std::string TrimZeros(std::string s) {
  std::size_t e = s.find_first_of("eE");
  std::string mantissa = s.substr(0, e);
  std::string exponent = e == std::string::npos ? "" : s.substr(e);
  if (mantissa.find('.') != std::string::npos) {
    while (!mantissa.empty() && mantissa.back() == '0') mantissa.pop_back();
    if (!mantissa.empty() && mantissa.back() == '.') mantissa.pop_back();
  }
  return mantissa + exponent;
}

}  // namespace

std::string FormatNumber(double x, const FormatOptions& options) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  if (x == 0.0) return "0";  // also -0
  const int digits = std::max(1, options.significant_digits);
  const double magnitude = std::abs(x);
  // Plain notation between 1e-4 and 1e6 (how `%g` would pick, with a wider
  // upper bound so that 123456 stays plain at 5 digits, rounded).
  if (magnitude >= 1e-4 && magnitude < 1e6) {
    int exponent = static_cast<int>(std::floor(std::log10(magnitude)));
    int decimals = std::max(0, digits - 1 - exponent);
    std::string s = fmt::format("{:.{}f}", x, decimals);
    if (s == "-0") s = "0";
    return TrimZeros(s);
  }
  return TrimZeros(fmt::format("{:.{}e}", x, digits - 1));
}

std::string FormatComplex(std::complex<double> z, const FormatOptions& options) {
  const double re = z.real(), im = z.imag();
  // An imaginary part at rounding level of the modulus is a real root.
  if (im == 0.0 || (std::isfinite(im) && std::abs(im) <= 1e-12 * std::abs(z))) return FormatNumber(re, options);
  std::string sign = im < 0 ? " - " : " + ";
  return FormatNumber(re, options) + sign + FormatNumber(std::abs(im), options) + "j";
}

std::string FormatRelativeDifference(double predicted, double simulated) {
  if (!std::isfinite(predicted) || !std::isfinite(simulated) || predicted == 0.0) return "n/a";
  double pct = 100.0 * (simulated - predicted) / std::abs(predicted);
  std::string s = FormatNumber(pct, {.significant_digits = 3});
  if (pct > 0) s = "+" + s;
  return s + " %";
}

}  // namespace qlcc::report
