#include "compiler/report/format_number.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace qlcc::report {
namespace {

TEST(FormatNumber, FiveSignificantDigitsNoTrailingZeros) {
  EXPECT_EQ(FormatNumber(5.0 / 0.99), "5.0505");  // the existence bound of qlc-theory.md section 3
  EXPECT_EQ(FormatNumber(-3473.12), "-3473.1");
  EXPECT_EQ(FormatNumber(212.615), "212.62");     // rounds half away at this digit (212.615 is 212.6149999...)
  EXPECT_EQ(FormatNumber(0.5), "0.5");
  EXPECT_EQ(FormatNumber(18.0), "18");
  EXPECT_EQ(FormatNumber(123456.0), "123456");
  EXPECT_EQ(FormatNumber(0.000123456), "0.00012346");
  EXPECT_EQ(FormatNumber(2.10764e9), "2.1076e+09");
  EXPECT_EQ(FormatNumber(3.1e-13), "3.1e-13");
  EXPECT_EQ(FormatNumber(1e6), "1e+06");
  EXPECT_EQ(FormatNumber(0.6562, {.significant_digits = 3}), "0.656");
}

TEST(FormatNumber, SpecialValues) {
  EXPECT_EQ(FormatNumber(0.0), "0");
  EXPECT_EQ(FormatNumber(-0.0), "0");
  EXPECT_EQ(FormatNumber(-1e-9 * 0.0), "0");
  EXPECT_EQ(FormatNumber(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(FormatNumber(-std::numeric_limits<double>::infinity()), "-inf");
  EXPECT_EQ(FormatNumber(std::nan("")), "nan");
  // Rounding that would print "-0": -0.000001 at 5 digits is -1e-06.
  EXPECT_EQ(FormatNumber(-0.000001), "-1e-06");
}

TEST(FormatComplex, RealAndConjugatePairs) {
  // Maglev poles (qlc-theory.md section 8).
  EXPECT_EQ(FormatComplex({-31.305, 0.0}), "-31.305");
  EXPECT_EQ(FormatComplex({-0.2, std::sqrt(0.96)}), "-0.2 + 0.9798j");
  EXPECT_EQ(FormatComplex({-0.2, -std::sqrt(0.96)}), "-0.2 - 0.9798j");
  // An imaginary part at rounding level is a real root.
  EXPECT_EQ(FormatComplex({-2.0, 1e-17}), "-2");
}

TEST(FormatRelativeDifference, SignedPercentOfThePrediction) {
  // qlc-theory.md section 9: sigma_u 1.056 predicted, 1.55 simulated.
  EXPECT_EQ(FormatRelativeDifference(1.056, 1.55), "+46.8 %");
  EXPECT_EQ(FormatRelativeDifference(0.711, 0.706), "-0.703 %");
  EXPECT_EQ(FormatRelativeDifference(-2.0, -1.0), "+50 %");  // relative to |predicted|
  EXPECT_EQ(FormatRelativeDifference(0.0, 1.0), "n/a");
  EXPECT_EQ(FormatRelativeDifference(1.0, std::numeric_limits<double>::infinity()), "n/a");
}

}  // namespace
}  // namespace qlcc::report
