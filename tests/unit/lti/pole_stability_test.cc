// Stability from computed poles (lti/pole_stability.h): the axis and
// repeated-pole tolerances on poles as root finders return them.
#include "compiler/lti/pole_stability.h"

#include <gtest/gtest.h>

namespace qlcc::lti {
namespace {

TEST(ClassifyPoles, AxisAndRepeatedPolesWithinTheirTolerances) {
  // An integrator computed as 1e-17 is on the axis: marginally stable.
  const PoleStability integrator = ClassifyPoles({{1e-17, 0.0}, {-2.0, 0.0}});
  EXPECT_EQ(integrator.on_axis, 1);
  EXPECT_FALSE(integrator.asymptotically_stable());
  EXPECT_FALSE(integrator.unstable());
  // A double integrator split by rounding into two poles on the axis, 1e-10
  // and 0.7e-6 apart in the two cases, is one repeated pole: unstable without a
  // pole in the right half plane.
  const PoleStability twice = ClassifyPoles({{1e-10, 0.0}, {-1e-10, 0.0}});
  EXPECT_TRUE(ClassifyPoles({{0.0, 3.5e-7}, {0.0, -3.5e-7}}).repeated_on_axis);
  EXPECT_FALSE(ClassifyPoles({{0.0, 1.0}, {0.0, -1.0}}).repeated_on_axis);  // an oscillator: distinct
  EXPECT_EQ(twice.right_half_plane, 0);
  EXPECT_TRUE(twice.repeated_on_axis);
  EXPECT_TRUE(twice.unstable());
  // The maglev's pole at +31.3 is in the right half plane; the tolerance
  // scales with the largest modulus (1e-9 of 212.6 keeps -1e-8 on the axis).
  const PoleStability maglev = ClassifyPoles({{31.305, 0.0}, {-31.305, 0.0}, {-212.61, 0.0}, {-1e-8, 0.0}});
  EXPECT_EQ(maglev.right_half_plane, 1);
  EXPECT_EQ(maglev.on_axis, 1);
  EXPECT_TRUE(ClassifyPoles({{-1.0, 2.0}, {-1.0, -2.0}}).asymptotically_stable());
  EXPECT_TRUE(ClassifyPoles({}).asymptotically_stable());
}

}  // namespace
}  // namespace qlcc::lti
