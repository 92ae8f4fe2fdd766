#pragma once
// How far a verification misses its specs: the closest figure a design that
// cannot meet them reaches. For each check c of each run
// (verify_design.h), step runs, load step runs and random runs, in units of the spec:
//
//     miss_c = 0                                   when c passes
//            = (value_c - limit_c) / limit_c       when limit_c > 0
//            = value_c - limit_c                   when limit_c <= 0 (e.g. saturated fraction <= 0)
//            = +inf                                for an infinite or undefined value
//
// worst = max_c miss_c (+inf when the sampled loop is unstable), total =
// sum_c miss_c; worst = 0 iff every check passes (and the loop is stable).
// Comparing designs: smaller worst first, then smaller total (Less).
#include <optional>
#include <string>

#include "compiler/verify/verify_design.h"

namespace qlcc::verify {

struct SpecMiss {
  double worst = 0.0;
  double total = 0.0;
  // The check of the worst miss (none when nothing misses, or when the cause
  // below is not a check).
  std::optional<Metric> metric;
  // "sampled_loop" for an unstable sampled loop, or why the design could not
  // be simulated; empty when a check (or nothing) misses.
  std::string cause;
  double step = 0.0;  // its run's step, a load step's size or a random run's level (0 for the sampled-loop stability)
  int failed_checks = 0;
};

SpecMiss MeasureSpecMiss(const Verification& verification);

// The worst miss in words: its metric's key, its cause, or "" when nothing misses.
std::string WorstMissName(const SpecMiss& miss);

// The miss of a design whose simulation could not be run: worst = total = +inf.
SpecMiss UnsimulatedSpecMiss(const std::string& why);

// Lexicographic on (worst, total).
bool Less(const SpecMiss& a, const SpecMiss& b);

// The check that comes closest to its limit, or goes furthest beyond it:
// the largest value / limit over the checks with a positive limit (+inf for a
// check with limit 0 that fails, such as a saturated fraction above 0). No
// metric when the verification has no check. Comparing plants of a gain
// range by it names the worst one also when every plant meets the specs.
struct TightestCheck {
  std::optional<Metric> metric;
  double ratio = 0.0;
};
TightestCheck FindTightestCheck(const Verification& verification);

}  // namespace qlcc::verify
