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

// A narrow admissible band inside one doubling step: too slow at 1, too
// fast at 2, admissible only on [1.40, 1.45]. The gap is bisected and the
// band's upper edge found.
TEST(SpeedSearch, FindsANarrowBandInsideOneDoubling) {
  const double lo = 1.40, hi = 1.45;
  SpeedSearchOptions o;
  o.initial = 1.0;
  o.rel_tol = 1e-6;
  const SpeedSearchResult r = SearchFastestSpeed(
      [&](double s) {
        if (s < lo) return SpeedCandidate{false, false, Constraint::kSimulatedSpecs, "settling_time_s"};
        if (s > hi) return SpeedCandidate{false, true, Constraint::kSimulatedSpecs, "overshoot_pct"};
        return SpeedCandidate{true, true, Constraint::kStability, ""};
      },
      o);
  ASSERT_TRUE(r.found);
  EXPECT_NEAR(r.speed, hi, 1e-5 * hi);
  EXPECT_LE(r.speed, hi);
}

// No admissible speed between a too-slow and a too-fast one: the closest
// design reported is the fastest too-slow speed (inside every too-fast
// constraint), the best the family offers.
TEST(SpeedSearch, ReportsTheFastestTooSlowSpeedAsTheClosest) {
  const double edge = 1.7;
  SpeedSearchOptions o;
  o.initial = 1.0;
  const SpeedSearchResult r = SearchFastestSpeed(
      [&](double s) {
        return s < edge ? SpeedCandidate{false, false, Constraint::kSimulatedSpecs, "settling_time_s"}
                        : SpeedCandidate{false, true, Constraint::kEffort, ""};
      },
      o);
  EXPECT_FALSE(r.found);
  EXPECT_LT(r.closest, edge);
  EXPECT_GT(r.closest, edge / 1.02);  // six bisections of a factor 2: within 2^(1/64) of the edge
}

}  // namespace
}  // namespace qlcc::design
