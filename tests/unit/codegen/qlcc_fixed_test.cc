// Unit tests of runtime/qlcc_fixed.h (the C runtime, compiled here as C++;
// tests/codegen compiles it as strict C99 too). Expected values: exact
// integer arithmetic in __int128 / floor division written in the test.
#include "runtime/qlcc_fixed.h"

#include <cstdint>
#include <random>

#include <gtest/gtest.h>

namespace {

// floor((a + 2^(sh-1)) / 2^sh) exactly, in 128 bits.
__int128 RoundShiftExact(__int128 a, int sh) {
  if (sh <= 0) return a;
  const __int128 d = static_cast<__int128>(1) << sh;
  __int128 num = a + (d >> 1);
  __int128 q = num / d;
  if ((num % d != 0) && (num < 0)) --q;  // floor
  return q;
}

TEST(QlccFixed, SaturationAtExtremes) {
  EXPECT_EQ(qlcc_sat_i16(32767), 32767);
  EXPECT_EQ(qlcc_sat_i16(32768), 32767);
  EXPECT_EQ(qlcc_sat_i16(-32768), -32768);
  EXPECT_EQ(qlcc_sat_i16(-32769), -32768);
  EXPECT_EQ(qlcc_sat_i16(INT32_MAX), 32767);
  EXPECT_EQ(qlcc_sat_i16(INT32_MIN), -32768);
  EXPECT_EQ(qlcc_sat_i32(INT64_MAX), INT32_MAX);
  EXPECT_EQ(qlcc_sat_i32(INT64_MIN), INT32_MIN);
  EXPECT_EQ(qlcc_sat_i32(static_cast<int64_t>(INT32_MAX) + 1), INT32_MAX);
  EXPECT_EQ(qlcc_sat_i32(-5), -5);
  EXPECT_EQ(qlcc_clamp_i16(5, -3, 4), 4);
  EXPECT_EQ(qlcc_clamp_i16(-5, -3, 4), -3);
  EXPECT_EQ(qlcc_clamp_i32(2, -3, 4), 2);
}

TEST(QlccFixed, RoundingIsToNearestTiesUp) {
  // 5 / 2 = 2.5 -> 3; -5 / 2 = -2.5 -> -2 (ties towards +infinity); 7/4 = 1.75 -> 2.
  EXPECT_EQ(qlcc_rshift_round_i32(5, 1), 3);
  EXPECT_EQ(qlcc_rshift_round_i32(-5, 1), -2);
  EXPECT_EQ(qlcc_rshift_round_i32(-7, 2), -2);  // -1.75 -> -2
  EXPECT_EQ(qlcc_rshift_round_i32(7, 2), 2);
  EXPECT_EQ(qlcc_rshift_round_i32(-6, 2), -1);  // -1.5 -> -1
  EXPECT_EQ(qlcc_rshift_round_i32(123, 0), 123);
  // No overflow at the extremes: INT32_MAX / 2 = 1073741823.5 -> 1073741824.
  EXPECT_EQ(qlcc_rshift_round_i32(INT32_MAX, 1), 1073741824);
  EXPECT_EQ(qlcc_rshift_round_i32(INT32_MIN, 31), -1);
  EXPECT_EQ(qlcc_rshift_round_i64(INT64_MAX, 1), static_cast<int64_t>(1) << 62);
  EXPECT_EQ(qlcc_rshift_round_i64(INT64_MIN, 63), -1);
}

TEST(QlccFixed, MultiplyShiftMatchesExactArithmetic) {
  std::mt19937_64 rng(20240605);
  for (int trial = 0; trial < 200000; ++trial) {
    const auto c16 = static_cast<int16_t>(rng());
    const auto s16 = static_cast<int16_t>(rng());
    const int sh16 = static_cast<int>(rng() % 31);
    ASSERT_EQ(qlcc_mul_rshift_i16(c16, s16, sh16),
              static_cast<int32_t>(RoundShiftExact(static_cast<__int128>(c16) * s16, sh16)))
        << c16 << " " << s16 << " " << sh16;
    const auto c32 = static_cast<int32_t>(rng());
    const auto s32 = static_cast<int32_t>(rng());
    const int sh32 = static_cast<int>(rng() % 63);
    ASSERT_EQ(qlcc_mul_rshift_i32(c32, s32, sh32),
              static_cast<int64_t>(RoundShiftExact(static_cast<__int128>(c32) * s32, sh32)))
        << c32 << " " << s32 << " " << sh32;
  }
  // The extreme product (-2^15)^2 = 2^30 and (-2^31)^2 = 2^62 are exact.
  EXPECT_EQ(qlcc_mul_rshift_i16(INT16_MIN, INT16_MIN, 0), 1 << 30);
  EXPECT_EQ(qlcc_mul_rshift_i32(INT32_MIN, INT32_MIN, 0), static_cast<int64_t>(1) << 62);
}

// The branch-free multiply-accumulate of the emitted step equals the
// accumulator plus the rounded product of qlcc_mul_rshift (and the exact
// value), over the shifts the compiler emits (<= 30 for q15, <= 62 for q31),
// including the extreme products.
TEST(QlccFixed, MultiplyAccumulateEqualsTheRoundedProduct) {
  std::mt19937_64 rng(20261212);
  const int16_t e16[] = {INT16_MIN, INT16_MAX, -1, 0, 1};
  const int32_t e32[] = {INT32_MIN, INT32_MAX, -1, 0, 1};
  for (int trial = 0; trial < 200000; ++trial) {
    auto c16 = static_cast<int16_t>(rng());
    auto s16 = static_cast<int16_t>(rng());
    auto c32 = static_cast<int32_t>(rng());
    auto s32 = static_cast<int32_t>(rng());
    if (trial < 25) {
      c16 = e16[trial % 5];
      s16 = e16[trial / 5];
      c32 = e32[trial % 5];
      s32 = e32[trial / 5];
    }
    const auto acc16 = static_cast<int32_t>(static_cast<int16_t>(rng()));
    const auto acc32 = static_cast<int64_t>(static_cast<int32_t>(rng()));
    const int sh16 = static_cast<int>(rng() % 31);
    const int sh32 = static_cast<int>(rng() % 63);
    ASSERT_EQ(qlcc_mac_i16(acc16, c16, s16, sh16), acc16 + qlcc_mul_rshift_i16(c16, s16, sh16))
        << c16 << " " << s16 << " " << sh16;
    ASSERT_EQ(qlcc_mac_i32(acc32, c32, s32, sh32), acc32 + qlcc_mul_rshift_i32(c32, s32, sh32))
        << c32 << " " << s32 << " " << sh32;
    ASSERT_EQ(qlcc_mac_i32(0, c32, s32, sh32),
              static_cast<int64_t>(RoundShiftExact(static_cast<__int128>(c32) * s32, sh32)));
  }
  EXPECT_EQ(qlcc_mac_i16(0, INT16_MIN, INT16_MIN, 30), 1);          // 2^30 / 2^30
  EXPECT_EQ(qlcc_mac_i32(0, INT32_MIN, INT32_MIN, 62), 1);          // 2^62 / 2^62
  EXPECT_EQ(qlcc_mac_i32(0, INT32_MIN, INT32_MAX, 62), -1);         // -0.99999... -> -1
  EXPECT_EQ(qlcc_mac_i32(0, 3, 1, 1), 2);                           // 1.5 -> 2 (ties up)
  EXPECT_EQ(qlcc_mac_i32(0, -3, 1, 1), -1);                         // -1.5 -> -1
}

TEST(QlccFixed, StoreShiftsBothWaysAndSaturates) {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 100000; ++trial) {
    const auto acc = static_cast<int32_t>(rng()) >> (rng() % 31);
    const int k = static_cast<int>(rng() % 40) - 20;
    __int128 exact = k >= 0 ? RoundShiftExact(acc, k) : static_cast<__int128>(acc) * (static_cast<__int128>(1) << -k);
    if (exact > INT16_MAX) exact = INT16_MAX;
    if (exact < INT16_MIN) exact = INT16_MIN;
    ASSERT_EQ(qlcc_store_i16(acc, k), static_cast<int16_t>(exact)) << acc << " " << k;
    const auto acc64 = static_cast<int64_t>(rng()) >> (rng() % 63);
    const int k64 = static_cast<int>(rng() % 80) - 40;
    __int128 exact64 = k64 >= 0 ? RoundShiftExact(acc64, k64)
                                : static_cast<__int128>(acc64) * (static_cast<__int128>(1) << -k64);
    if (exact64 > INT32_MAX) exact64 = INT32_MAX;
    if (exact64 < INT32_MIN) exact64 = INT32_MIN;
    ASSERT_EQ(qlcc_store_i32(acc64, k64), static_cast<int32_t>(exact64)) << acc64 << " " << k64;
  }
  EXPECT_EQ(qlcc_store_i16(16383, -1), 32766);
  EXPECT_EQ(qlcc_store_i16(16384, -1), 32767);
  EXPECT_EQ(qlcc_store_i16(-16384, -1), -32768);
  EXPECT_EQ(qlcc_store_i16(-16385, -1), -32768);
  EXPECT_EQ(qlcc_store_i16(1, -20), 32767);
  EXPECT_EQ(qlcc_store_i16(0, -20), 0);
  EXPECT_EQ(qlcc_store_i16(INT32_MAX, 0), 32767);
  EXPECT_EQ(qlcc_store_i32(INT64_MIN, 0), INT32_MIN);
}

}  // namespace
