/* qlcc_fixed.h -- fixed-point arithmetic for controllers emitted by qlcc.
 *
 * Hand-written C99, no libm, no globals, header only (static inline).
 * Included by the generated <prefix>.c of the q15 and q31 numeric types.
 *
 * Number format: a raw integer s with f fraction bits stands for s * 2^-f.
 * f is any integer (it may exceed the word width or be negative): qlcc picks
 * it per signal, state and coefficient from a bound of the value.
 *
 * Arithmetic used by the generated step (see the header of <prefix>.h):
 *   product   p = c * s, exact in the accumulator type (16x16 -> 32 bits,
 *             32x32 -> 64 bits); in q15 shifted right by sh >= 0 with
 *             rounding to nearest, ties towards +infinity: (p + 2^(sh-1)) >> sh
 *             (qlcc_mac_i16 adds such a product to the accumulator); in q31
 *             the coefficients are aligned so that p is already in the
 *             accumulator's format and is added as it is (qlcc_mac_exact_i32:
 *             one 32x32 -> 64 multiply-accumulate, SMLAL on a Cortex-M4);
 *   sum       of the products in the accumulator; the compiler chooses
 *             the accumulator format so that the sum cannot overflow for any
 *             input and state (no saturation needed there);
 *   store     the accumulator is shifted by k (right with the same rounding
 *             when k > 0, left with saturation when k < 0) and saturated to
 *             the signal type.
 *
 * Requirement: ">>" of a negative signed integer is an arithmetic shift
 * (floor). C99 leaves it implementation-defined; GCC, Clang, IAR, armcc and
 * MSVC all shift arithmetically. The typedef below fails to compile otherwise.
 */
#ifndef QLCC_FIXED_H
#define QLCC_FIXED_H

/* The version of this runtime's arithmetic; every generated <prefix>.c
 * checks it (#error on another), so that a stale copy cannot be linked. */
#define QLCC_FIXED_VERSION 2

#include <stdint.h>

typedef char qlcc_arithmetic_shift_required[((-1) >> 1) == -1 ? 1 : -1];

/* ---- saturation ------------------------------------------------------- */

static inline int16_t qlcc_sat_i16(int32_t a) {
  if (a > INT16_MAX) {
    return INT16_MAX;
  }
  if (a < INT16_MIN) {
    return INT16_MIN;
  }
  return (int16_t)a;
}

static inline int32_t qlcc_sat_i32(int64_t a) {
  if (a > INT32_MAX) {
    return INT32_MAX;
  }
  if (a < INT32_MIN) {
    return INT32_MIN;
  }
  return (int32_t)a;
}

static inline int16_t qlcc_clamp_i16(int16_t a, int16_t lo, int16_t hi) {
  return (a < lo) ? lo : ((a > hi) ? hi : a);
}

static inline int32_t qlcc_clamp_i32(int32_t a, int32_t lo, int32_t hi) {
  return (a < lo) ? lo : ((a > hi) ? hi : a);
}

/* ---- rounding right shifts (sh >= 0) ----------------------------------- */

/* (a + 2^(sh-1)) >> sh without overflow: the rounding bit is added after
 * the shift, so a = INT32_MAX stays in range. sh in [0, 31]. */
static inline int32_t qlcc_rshift_round_i32(int32_t a, int sh) {
  if (sh <= 0) {
    return a;
  }
  return (a >> sh) + ((a >> (sh - 1)) & 1);
}

/* sh in [0, 63]. */
static inline int64_t qlcc_rshift_round_i64(int64_t a, int sh) {
  if (sh <= 0) {
    return a;
  }
  return (a >> sh) + ((a >> (sh - 1)) & 1);
}

/* ---- multiply with rounding shift -------------------------------------- */

/* c * s exactly in 32 bits, then shifted right by sh with rounding. */
static inline int32_t qlcc_mul_rshift_i16(int16_t c, int16_t s, int sh) {
  return qlcc_rshift_round_i32((int32_t)c * (int32_t)s, sh);
}

/* c * s exactly in 64 bits, then shifted right by sh with rounding. */
static inline int64_t qlcc_mul_rshift_i32(int32_t c, int32_t s, int sh) {
  return qlcc_rshift_round_i64((int64_t)c * (int64_t)s, sh);
}

/* ---- multiply-accumulate (the step's inner loop) ------------------------ */

/* acc + c * s shifted right by sh with rounding: the same value as
 * acc + qlcc_mul_rshift_i16(c, s, sh), written without a branch. The
 * rounding bit 2^(sh-1) is added before the shift ((1 << sh) >> 1 is 0 for
 * sh = 0); |c * s| <= 2^30 and sh <= 30 (qlcc drops a term shifted by 31 or
 * more) keep the sum below 2^31. */
static inline int32_t qlcc_mac_i16(int32_t acc, int16_t c, int16_t s, int sh) {
  const int32_t p = (int32_t)c * (int32_t)s;
  return acc + ((p + (((int32_t)1 << sh) >> 1)) >> sh);
}

/* The same in 64 bits: |c * s| <= 2^62 and sh <= 62. */
static inline int64_t qlcc_mac_i32(int64_t acc, int32_t c, int32_t s, int sh) {
  const int64_t p = (int64_t)c * (int64_t)s;
  return acc + ((p + (((int64_t)1 << sh) >> 1)) >> sh);
}

/* acc + c * s, exact: the q31 step's multiply-accumulate, whose coefficient
 * is aligned so that the product is in the accumulator's format. The
 * compiler chooses the formats so that the sum cannot overflow. */
static inline int64_t qlcc_mac_exact_i32(int64_t acc, int32_t c, int32_t s) {
  return acc + ((int64_t)c * (int64_t)s);
}

/* ---- accumulator to signal: shift by k (either sign), saturate ---------- */

static inline int16_t qlcc_store_i16(int32_t acc, int k) {
  if (k >= 0) {
    return qlcc_sat_i16(qlcc_rshift_round_i32(acc, k));
  }
  /* Left shift by -k: any |acc| >= 2^(15 + k) saturates, so test first. */
  if (-k >= 16) {
    return (acc > 0) ? INT16_MAX : ((acc < 0) ? INT16_MIN : 0);
  }
  if (acc > (INT16_MAX >> -k)) {
    return INT16_MAX;
  }
  if (acc < (INT16_MIN >> -k)) {
    return INT16_MIN;
  }
  return (int16_t)(acc * ((int32_t)1 << -k));
}

static inline int32_t qlcc_store_i32(int64_t acc, int k) {
  if (k >= 0) {
    return qlcc_sat_i32(qlcc_rshift_round_i64(acc, k));
  }
  if (-k >= 32) {
    return (acc > 0) ? INT32_MAX : ((acc < 0) ? INT32_MIN : 0);
  }
  if (acc > (INT32_MAX >> -k)) {
    return INT32_MAX;
  }
  if (acc < (INT32_MIN >> -k)) {
    return INT32_MIN;
  }
  return (int32_t)(acc * ((int64_t)1 << -k));
}

#endif /* QLCC_FIXED_H */
