// Units as a quotient (report/unit_text.h): parentheses exactly where a
// quotient could be read two ways.
#include "compiler/report/unit_text.h"

#include <gtest/gtest.h>

namespace qlcc::report {
namespace {

TEST(UnitQuotient, ParenthesesOnlyAroundCompoundParts) {
  EXPECT_EQ(UnitQuotient("mm", "V"), "mm/V");
  EXPECT_EQ(UnitQuotient("1", "rad/s"), "1/(rad/s)");
  EXPECT_EQ(UnitQuotient("1", "m^2"), "1/(m^2)");
  EXPECT_EQ(UnitQuotient("1", "N.m"), "1/(N.m)");
  EXPECT_EQ(UnitQuotient("rad", "N m"), "rad/(N m)");
  EXPECT_EQ(UnitQuotient("m/s", "V"), "(m/s)/V");
  EXPECT_EQ(UnitQuotient("N m", "V"), "N m/V");
}

}  // namespace
}  // namespace qlcc::report
