#pragma once
// Numbers for people (report.md, plot labels): a fixed count of significant
// digits, no trailing zeros, exponent only for very large or small values.
// report.json keeps full precision (report_json.h); this is display only.
#include <complex>
#include <string>

namespace qlcc::report {

struct FormatOptions {
  int significant_digits = 5;  // 4-6 reads well in tables
};

// 0.000123456 -> "0.00012346", 123456789 -> "1.2346e+08", -0 -> "0",
// inf -> "inf", -inf -> "-inf", nan -> "nan".
std::string FormatNumber(double x, const FormatOptions& options = {});
// "-0.2 + 1.3j", "-31.305" (imaginary part omitted when it is zero).
std::string FormatComplex(std::complex<double> z, const FormatOptions& options = {});
// (simulated - predicted) / |predicted| as a signed percentage, "+3.2 %";
// "n/a" when predicted is 0 or either value is not finite.
std::string FormatRelativeDifference(double predicted, double simulated);

}  // namespace qlcc::report
