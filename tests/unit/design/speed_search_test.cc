#include "compiler/design/speed_search.h"

#include <gtest/gtest.h>

namespace qlcc::design {
namespace {

// Admissible exactly on [lo, hi]: too slow below, too fast above.
TEST(SpeedSearch, FindsTheUpperEdgeOfTheAdmissibleInterval) {
  const double lo = 3.0, hi = 7.3;
  SpeedSearchOptions o;
  o.initial = 1.0;
  o.rel_tol = 1e-6;
  const SpeedSearchResult r = SearchFastestSpeed(
      [&](double s) {
        if (s < lo) return SpeedCandidate{false, false, Constraint::kStability, ""};
        if (s > hi) return SpeedCandidate{false, true, Constraint::kEffort, ""};
        return SpeedCandidate{true, true, Constraint::kStability, ""};
      },
      o);
  ASSERT_TRUE(r.found);
  EXPECT_NEAR(r.speed, hi, 1e-5 * hi);
  EXPECT_LE(r.speed, hi);
  EXPECT_EQ(r.limiting.violated, Constraint::kEffort);
}

TEST(SpeedSearch, ReportsTheBoundWhenEverythingIsAdmissible) {
  SpeedSearchOptions o;
  o.max = 10.0;
  const SpeedSearchResult r = SearchFastestSpeed([](double) { return SpeedCandidate{true, true, Constraint::kStability, ""}; }, o);
  ASSERT_TRUE(r.found);
  EXPECT_EQ(r.speed, 10.0);
  EXPECT_EQ(r.limiting.violated, Constraint::kSampleRate);
}

TEST(SpeedSearch, NothingAdmissible) {
  const SpeedSearchResult r = SearchFastestSpeed(
      [](double) { return SpeedCandidate{false, true, Constraint::kEffort, ""}; }, {});
  EXPECT_FALSE(r.found);
  EXPECT_EQ(r.limiting.violated, Constraint::kEffort);
}

}  // namespace
}  // namespace qlcc::design
