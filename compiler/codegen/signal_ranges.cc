#include "compiler/codegen/signal_ranges.h"

#include <algorithm>
#include <cmath>

namespace qlcc::codegen {

double Range::max_abs() const { return std::max(std::abs(lo), std::abs(hi)); }

double FormatBound(const Range& deviation, double offset) { return std::abs(offset) + deviation.max_abs(); }

SignalRanges ResolveSignalRanges(const std::optional<ImplementationSpec>& implementation,
                                 const Reference& reference, const Saturation& limits) {
  SignalRanges ranges;
  ranges.u = {limits.min, limits.max};
  if (implementation && implementation->r_range) {
    ranges.r = {implementation->r_range->first, implementation->r_range->second};
    ranges.r_source = "implementation.r_range";
  } else if (reference.kind == Reference::Kind::kStep) {
    const double lo = reference.step_min.value_or(-reference.step_max);
    ranges.r = {std::min(lo, 0.0), std::max(reference.step_max, 0.0)};
    ranges.r_source = "default: [step_min, step_max] of the reference";
  } else {
    const RandomSignal& rs = reference.random;
    ranges.r = {rs.mean - 4.0 * rs.sigma, rs.mean + 4.0 * rs.sigma};
    ranges.r_source = "default: mean +- 4 sigma of the random reference";
  }
  if (implementation && implementation->y_range) {
    ranges.y = {implementation->y_range->first, implementation->y_range->second};
    ranges.y_source = "implementation.y_range";
  } else {
    const double width = ranges.r.hi - ranges.r.lo;
    ranges.y = {ranges.r.lo - 0.5 * width, ranges.r.hi + 0.5 * width};
    ranges.y_source = "default: the r range widened by 50 % on each side";
  }
  return ranges;
}

}  // namespace qlcc::codegen
