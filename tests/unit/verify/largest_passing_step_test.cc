// Tests of the bisection for the largest passing step on synthetic
// verdicts with known thresholds (the nonlinear maglev use is in
// nonlinear_plant_simulator_test.cc).
#include "compiler/verify/largest_passing_step.h"

#include <stdexcept>

#include <gtest/gtest.h>

#include "compiler/lti/numerical_error.h"

namespace qlcc::verify {
namespace {

TEST(LargestPassingStep, BracketsAThresholdEachSign) {
  int calls = 0;
  const auto passes = [&](double step) {
    ++calls;
    return step <= 0.37 && step >= -0.21;
  };
  const StepLimits limits = FindStepLimits(passes, 1.0, -1.0, {.tolerance = 1e-3});
  EXPECT_TRUE(limits.positive.converged);
  EXPECT_LE(limits.positive.largest_passing, 0.37);
  EXPECT_GT(limits.positive.smallest_failing, 0.37);
  EXPECT_LE(limits.positive.smallest_failing - limits.positive.largest_passing,
            1e-3 * limits.positive.largest_passing + 1e-15);
  EXPECT_GE(limits.negative.largest_passing, -0.21);
  EXPECT_LT(limits.negative.smallest_failing, -0.21);
  EXPECT_LT(limits.negative.largest_passing, 0.0);
  // Bisection: both ends, then ceil(log2(1 / (1e-3 * 0.21))) = 13 halvings per sign.
  EXPECT_LE(calls, 2 * (13 + 2));
}

TEST(LargestPassingStep, EndsOfTheRangeAndErrors) {
  const auto always = [](double) { return true; };
  LargestStepResult all = FindLargestPassingStep(always, 0.01, 2.0);
  EXPECT_TRUE(all.largest_passes);
  EXPECT_EQ(all.largest_passing, 2.0);
  EXPECT_EQ(all.evaluations, 1);
  // A NumericalError (a diverging run) is a failure, and its message is kept.
  const auto diverges = [](double) -> bool { throw NumericalError("ball hit the magnet"); };
  LargestStepResult none = FindLargestPassingStep(diverges, 0.01, 2.0);
  EXPECT_TRUE(none.smallest_fails);
  EXPECT_EQ(none.largest_passing, 0.0);
  EXPECT_EQ(none.last_error, "ball hit the magnet");
  EXPECT_THROW(FindLargestPassingStep(always, 0.5, -1.0), std::invalid_argument);
}

}  // namespace
}  // namespace qlcc::verify
