#pragma once
// Units written as a quotient in report.md and on the plots: "mm/V",
// "1/(rad/s)", "(m/s)/V", "rad/(N m)". A divisor with a slash, a dot, a power
// or a space, and a dividend with a slash, go in parentheses, so that the
// quotient reads one way only.
#include <string>

namespace qlcc::report {

std::string UnitQuotient(const std::string& dividend, const std::string& divisor);

}  // namespace qlcc::report
