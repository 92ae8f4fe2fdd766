#pragma once
// The two non-finite values the stages use by name: infinity for a bound that
// does not bind or a figure that is never reached (a step that never
// settles), NaN for a figure that is undefined.
#include <limits>

namespace qlcc {

inline constexpr double kInf = std::numeric_limits<double>::infinity();
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace qlcc
