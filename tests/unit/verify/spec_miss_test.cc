#include "compiler/verify/spec_miss.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace qlcc::verify {
namespace {

SpecCheck Check(Metric metric, double value, double limit) {
  SpecCheck c;
  c.metric = metric;
  c.value = value;
  c.limit = limit;
  c.pass = value <= limit;
  c.margin = limit - value;
  return c;
}

Verification TwoRuns() {
  Verification v;
  v.sampled_loop.stable = true;
  StepRun a;
  a.step = 1.0;
  a.checks = {Check(Metric::kOvershoot, 7.5, 5.0), Check(Metric::kSettlingTime, 0.8, 1.0)};
  StepRun b;
  b.step = -1.0;
  b.checks = {Check(Metric::kOvershoot, 4.0, 5.0), Check(Metric::kSettlingTime, 1.2, 1.0),
              Check(Metric::kSaturatedFraction, 0.25, 0.0)};
  v.runs = {a, b};
  return v;
}

TEST(MeasureSpecMiss, RelativeToTheSpecAbsoluteForAZeroLimit) {
  // By hand: overshoot (7.5 - 5)/5 = 0.5 at step 1; settling (1.2 - 1)/1 = 0.2
  // and saturated fraction 0.25 - 0 = 0.25 at step -1.
  const SpecMiss m = MeasureSpecMiss(TwoRuns());
  EXPECT_DOUBLE_EQ(m.worst, 0.5);
  EXPECT_EQ(m.metric, Metric::kOvershoot);
  EXPECT_EQ(WorstMissName(m), "overshoot_pct");
  EXPECT_EQ(m.step, 1.0);
  EXPECT_DOUBLE_EQ(m.total, 0.5 + 0.2 + 0.25);
  EXPECT_EQ(m.failed_checks, 3);
}

TEST(MeasureSpecMiss, ZeroWhenEverythingPasses) {
  Verification v = TwoRuns();
  v.runs[0].checks[0] = Check(Metric::kOvershoot, 5.0, 5.0);  // on the limit passes
  v.runs[1].checks.resize(1);
  const SpecMiss m = MeasureSpecMiss(v);
  EXPECT_EQ(m.worst, 0.0);
  EXPECT_EQ(m.total, 0.0);
  EXPECT_EQ(m.failed_checks, 0);
  EXPECT_FALSE(m.metric.has_value());
  EXPECT_EQ(WorstMissName(m), "");
}

TEST(MeasureSpecMiss, UndefinedFiguresAndUnstableLoopsAreInfinite) {
  Verification v = TwoRuns();
  v.runs[1].checks[1] = Check(Metric::kSettlingTime, std::numeric_limits<double>::infinity(), 1.0);
  const SpecMiss never_settles = MeasureSpecMiss(v);
  EXPECT_TRUE(std::isinf(never_settles.worst));
  EXPECT_EQ(never_settles.metric, Metric::kSettlingTime);
  EXPECT_EQ(never_settles.step, -1.0);
  v = TwoRuns();
  v.sampled_loop.stable = false;
  const SpecMiss unstable = MeasureSpecMiss(v);
  EXPECT_TRUE(std::isinf(unstable.worst));
  EXPECT_EQ(unstable.cause, "sampled_loop");
  EXPECT_EQ(WorstMissName(unstable), "sampled_loop");
}

TEST(SpecMissLess, WorstFirstThenTotal) {
  SpecMiss a, b;
  a.worst = 0.5;
  a.total = 3.0;
  b.worst = 0.6;
  b.total = 0.6;
  EXPECT_TRUE(Less(a, b));
  EXPECT_FALSE(Less(b, a));
  b.worst = 0.5;
  EXPECT_TRUE(Less(b, a));
  EXPECT_FALSE(Less(a, a));
  EXPECT_TRUE(Less(a, UnsimulatedSpecMiss("unstable")));
}

}  // namespace
}  // namespace qlcc::verify
