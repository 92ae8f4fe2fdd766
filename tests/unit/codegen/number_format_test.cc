#include "compiler/codegen/number_format.h"

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <random>

#include <gtest/gtest.h>

#include "compiler/codegen/fnv1a.h"

namespace qlcc::codegen {
namespace {

TEST(NumberFormat, DoubleLiteralsRoundTrip) {
  std::mt19937_64 rng(1);
  for (int i = 0; i < 20000; ++i) {
    const uint64_t bits = rng();
    double v;
    std::memcpy(&v, &bits, sizeof v);
    if (!std::isfinite(v)) continue;
    const std::string text = FormatDoubleLiteral(v);
    ASSERT_EQ(std::strtod(text.c_str(), nullptr), v) << text;
    ASSERT_NE(text.find_first_of(".e"), std::string::npos) << text;  // a floating literal
  }
  EXPECT_EQ(FormatDoubleLiteral(1.0), "1.0");
  EXPECT_EQ(FormatDoubleLiteral(0.1), "0.1");
  EXPECT_EQ(FormatDoubleLiteral(-2.5e-7), "-2.5e-07");
  EXPECT_THROW(FormatDoubleLiteral(NAN), std::invalid_argument);
}

TEST(NumberFormat, FloatLiteralsRoundTripInFloat) {
  std::mt19937 rng(2);
  for (int i = 0; i < 20000; ++i) {
    const uint32_t bits = static_cast<uint32_t>(rng());
    float f;
    std::memcpy(&f, &bits, sizeof f);
    if (!std::isfinite(f)) continue;
    const std::string text = FormatFloatLiteral(f);
    ASSERT_EQ(text.back(), 'f');
    ASSERT_EQ(std::strtof(text.substr(0, text.size() - 1).c_str(), nullptr), f) << text;
  }
  EXPECT_EQ(FormatFloatLiteral(0.1), "0.1f");  // the float nearest 0.1, shortest
  EXPECT_EQ(FormatFloatLiteral(3.0), "3.0f");
}

TEST(NumberFormat, IntLiteralsIncludingTheMostNegative) {
  EXPECT_EQ(FormatIntLiteral(-32768, 16), "(-32767 - 1)");
  EXPECT_EQ(FormatIntLiteral(-32767, 16), "-32767");
  EXPECT_EQ(FormatIntLiteral(-2147483648LL, 32), "(-2147483647 - 1)");
  EXPECT_EQ(FormatIntLiteral(12345, 32), "12345");
}

// Reference values of FNV-1a 64 from the authors' test suite (isthe.com/chongo/tech/comp/fnv).
TEST(Fnv1a, KnownVectors) {
  EXPECT_EQ(Fnv1a64Hex(""), "cbf29ce484222325");
  EXPECT_EQ(Fnv1a64Hex("a"), "af63dc4c8601ec8c");
  EXPECT_EQ(Fnv1a64Hex("foobar"), "85944171f73967e8");
}

}  // namespace
}  // namespace qlcc::codegen
