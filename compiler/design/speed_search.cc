#include "compiler/design/speed_search.h"

#include <algorithm>
#include <cmath>

namespace qlcc::design {
namespace {

// A gap between a too-slow and a too-fast speed a factor of 2 apart is
// bisected this many times (to a factor of 2^(1/64), about 1 %).
constexpr int kGapBisections = 6;

}  // namespace

SpeedSearchResult SearchFastestSpeed(const std::function<SpeedCandidate(double)>& evaluate,
                                     const SpeedSearchOptions& options) {
  SpeedSearchResult result;
  double fastest_too_slow = 0.0;
  double slowest = 0.0;
  auto eval = [&](double s) {
    ++result.evaluations;
    SpeedCandidate c = evaluate(s);
    if (!c.admissible && !c.too_fast) fastest_too_slow = std::max(fastest_too_slow, s);
    slowest = slowest == 0.0 ? s : std::min(slowest, s);
    result.closest = fastest_too_slow > 0.0 ? fastest_too_slow : slowest;
    return c;
  };
  double s = std::clamp(options.initial, options.min, options.max);
  SpeedCandidate c = eval(s);
  // A too-fast speed already evaluated above the admissible one phase 1
  // finds, and its violation: phase 2 expands no further than it.
  double ceiling = 0.0;
  SpeedCandidate ceiling_violation;
  // 1. The first admissible speed.
  while (!c.admissible) {
    const double next = c.too_fast ? s / 2.0 : s * 2.0;
    if (next < options.min || next > options.max) {
      // One last try at the bound itself.
      const double bound = c.too_fast ? options.min : options.max;
      if (bound == s) {
        result.limiting = c;
        return result;
      }
      s = bound;
      c = eval(s);
      if (!c.admissible) {
        result.limiting = c;
        return result;
      }
      break;
    }
    const bool was_too_fast = c.too_fast;
    const double previous = s;
    const SpeedCandidate previous_candidate = c;
    s = next;
    c = eval(s);
    if (!c.admissible && c.too_fast != was_too_fast) {
      // Too slow at one end, too fast at the other: bisect the gap (the
      // admissible speeds, if any, are a narrow band inside it).
      double slow = was_too_fast ? s : previous, fast = was_too_fast ? previous : s;
      ceiling_violation = was_too_fast ? previous_candidate : c;
      for (int i = 0; i < kGapBisections && !c.admissible; ++i) {
        s = std::sqrt(slow * fast);
        c = eval(s);
        if (c.admissible) break;
        (c.too_fast ? fast : slow) = s;
        if (c.too_fast) ceiling_violation = c;
      }
      if (!c.admissible) {
        // The binding constraint is the too-fast side's (the too-slow side
        // only says the specs need more speed).
        result.limiting = ceiling_violation;
        return result;
      }
      ceiling = fast;
      break;
    }
  }
  // 2. Expand.
  double lo = s, hi = 0.0;
  SpeedCandidate hi_violation;
  while (true) {
    if (lo >= options.max) {
      result.found = true;
      result.speed = lo;
      result.limiting = SpeedCandidate{false, true, Constraint::kSampleRate, ""};
      return result;
    }
    if (ceiling > 0.0 && 2.0 * lo >= ceiling) {
      hi = ceiling;
      hi_violation = ceiling_violation;
      break;
    }
    const double next = std::min(2.0 * lo, options.max);
    const SpeedCandidate cn = eval(next);
    if (cn.admissible) {
      lo = next;
    } else {
      hi = next;
      hi_violation = cn;
      break;
    }
  }
  // 3. Bisect.
  while (hi / lo > 1.0 + options.rel_tol) {
    const double mid = std::sqrt(lo * hi);
    const SpeedCandidate cm = eval(mid);
    if (cm.admissible) {
      lo = mid;
    } else {
      hi = mid;
      hi_violation = cm;
    }
  }
  result.found = true;
  result.speed = lo;
  result.limiting = hi_violation;
  return result;
}

}  // namespace qlcc::design
