#pragma once
// Fixed-point realization of a DiscreteController: every Q-format derived
// from a bound, every coefficient quantized in its own format, every shift of
// the step fixed at compile time. The emitted C (statespace_fixed templates)
// and the bit-exact model (fixed_point_step.h) both execute this plan.
//
// Word W = 16 (q15: int16_t signals, int32_t accumulator) or 32 (q31: int32_t
// signals, int64_t accumulator). A value a with bound |a| <= b is stored as
// raw = round(a 2^f) with the largest f such that headroom * b * 2^f
// <= 2^(W-1) - 1. f may be negative or exceed W-1.
//
// Bounds:
//   r, y  the declared ranges (signal_ranges.h), headroom 1 (values are
//         converted by the caller, who saturates out-of-range values);
//   u     the actuator limits, headroom 1: the unsaturated u saturates to the
//         format's range and then to the limits, which is the same as
//         sat(u) because saturation is monotone;
//   with an operating point (controller.offsets), the formats of r, y and u
//         hold both the deviations and the absolute values (r, y in y0 + the
//         range, u in the absolute limits): the C takes absolute r, y,
//         subtracts their raw offsets with saturation, and adds U0 to u
//         before the clamp (fixed_point_step.h);
//   x_i   b_i = sum_j G_ij w_j + sup_k |(Ac^k x0)_i| with G the peak-to-peak
//         gains from w = (r, y, v) (peak_gain.h), w_j the largest |r|, |y|,
//         |v|, and x0 = init_per_y * max|y| the bumpless start; headroom
//         `state_headroom` (default 2).
//   A state a marginal mode of Ac reaches (an integrator without back-
//         calculation: with v free its l1 gain is infinite) is bounded by the
//         anti-windup structure instead: in the closed loop the integrator
//         settles where u = v (equilibrium of x = Ac x + B w with
//         Cc x + Dr r + Dy y = v), so b_i = max(equilibrium bound over the
//         input box, peak |x_i| observed in the float64 verification runs).
//         That bound is not rigorous; the state store saturates, so a longer
//         wind-up than verified clamps the integrator (it acts as an
//         integrator clamp) instead of wrapping around, and the quantized loop
//         is re-verified (quantized_loop_check.h).
//
// Products and sums, per output row (u, each x_i+, each x_i at init), with
// f_max(c) = the largest f with |c| 2^f <= 2^(W-1) - 1 (at most 2W - 2):
//
// q15 (shifted products):
//   coefficient c: f_c = f_max(c), raw_c = round(c 2^f_c); a term with
//                  raw_c = 0 is dropped;
//   product c*s is exact in the accumulator at f_c + f_s, shifted right with
//                  rounding by sh = f_c + f_s - f_acc >= 0;
//   f_acc = min over terms of (f_c + f_s), lowered until
//                  sum |raw_c| 2^(W-1) 2^-sh + terms <= 0.99 (2^(2W-1) - 1),
//                  so no input and no state can overflow the accumulator.
//
// q31 (aligned coefficients: a row is a plain dot product in int64):
//   f_acc = min over terms of (f_max(c) + f_s), lowered until
//                  sum |raw_c| 2^(W-1) <= 0.99 (2^(2W-1) - 1);
//   coefficient c: f_c = f_acc - f_s (<= f_max(c), so it fits the word),
//                  raw_c = round(c 2^f_c), so that every product c*s lands
//                  exactly in the accumulator's format (sh = 0: no shift,
//                  no rounding until the store); raw_c = 0 is dropped.
//   The price is the coefficient's resolution: 2^-f_c instead of
//   2^-f_max(c). Each term's error is then at most
//   |s| 2^-(f_c + 1) <= 2^(W-1-f_s) 2^-(f_c + 1) = 2^(W-2-f_acc), the same
//   absolute bound for every term of the row, where the q15 rule's is
//   |s| 2^-(f_max(c) + 1) + 2^-(f_acc + 1). A coefficient dropped as zero
//   (|c| 2^f_c < 1/2) misses at most |c| 2^(W-1-f_s) < 2^(W-2-f_acc) too.
//   So a row's sum differs from the exact sum of its real coefficients
//   times its operands by at most (terms, dropped ones included)
//   2^(W-2-f_acc) before the store (FixedRow::ErrorBound gives the sharper
//   sum of each term's own error). With g guard bits (f_acc is g below the
//   largest min f_max(c) + f_s, g about log2 of twice the terms, what the
//   overflow guard takes), that is 2^(g-1) steps per term of a format whose
//   word holds the row's largest product: the dominant term keeps W-1-g
//   bits, and a small term is as accurate in absolute terms as the
//   dominant one (its own relative error grows as it shrinks).
//
// Both: store: shift by k = f_acc - f_out with rounding and saturation to W.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "compiler/codegen/signal_ranges.h"
#include "compiler/controller/discrete_controller.h"
#include "compiler/spec/spec.h"

namespace qlcc::codegen {

struct FixedPointOptions {
  double state_headroom = 2.0;  // bound multiplier of the states
};

// Operand numbering in a term: 0..n-1 the states x_j, then r, y, v.
struct FixedTerm {
  int operand = 0;
  std::string matrix;  // "cc", "dr", "dy", "ac", "br", "by", "bv", "init"
  int row = 0;
  int col = 0;
  double value = 0.0;  // the real coefficient
  int64_t raw = 0;     // round(value 2^frac_bits)
  int frac_bits = 0;
  int shift = 0;       // right shift of the product into the accumulator
};

struct FixedRow {
  std::vector<FixedTerm> terms;
  // Non-zero coefficients the plan does not multiply by: zero at their
  // resolution, or (q15) shifted out of the accumulator.
  std::vector<FixedTerm> dropped;
  int acc_frac_bits = 0;
  int out_frac_bits = 0;
  int store_shift = 0;  // acc_frac_bits - out_frac_bits (negative: left)
  // A bound on |accumulator * 2^-acc_frac_bits - sum c_k s_k| over every
  // raw operand, with c_k the real coefficients (dropped ones included) and
  // s_k the operands' values: the coefficients' quantization, the dropped
  // terms and the products' rounding, before the store (which adds half a
  // step of the output format, and saturation).
  double ErrorBound(int word_bits, const std::vector<int>& operand_frac_bits) const;
};

struct FixedSignal {
  std::string name;
  double bound = 0.0;     // the bound before headroom
  double headroom = 1.0;
  int frac_bits = 0;
  std::string bound_source;  // where the bound came from
};

struct FixedPointRealization {
  Numeric numeric = Numeric::kQ15;
  int word_bits = 16;
  int acc_bits = 32;
  // q31: every term's shift is 0 (aligned coefficients, see above).
  bool aligned = false;
  int order = 0;
  FixedSignal r, y, u;
  std::vector<FixedSignal> states;
  int64_t u_min_raw = 0;  // absolute limits when has_offsets
  int64_t u_max_raw = 0;
  // The operating point: y0 in the formats of r and of y, u0 in that of u.
  SignalOffsets offsets;
  bool has_offsets = false;
  int64_t r0_raw = 0;
  int64_t y0_raw = 0;
  int64_t u0_raw = 0;
  // The raw r and y the state bounds hold for: y0 +- the largest |deviation|
  // of the declared range (the box the peak-to-peak gains are taken over).
  int64_t r_box_lo_raw = 0, r_box_hi_raw = 0;
  int64_t y_box_lo_raw = 0, y_box_hi_raw = 0;
  FixedRow u_row;                    // u from x, r, y
  std::vector<FixedRow> state_rows;  // x_i+ from x, r, y, v
  std::vector<FixedRow> init_rows;   // x_i from y0
  // Coefficient raw values and formats by matrix, row-major, for the tables.
  double max_coefficient_error = 0.0;  // max |c - raw 2^-f| / |c| over kept terms
  int operand_frac_bits(int operand) const;
};

// Throws NumericalError when a state has no finite bound (a marginal mode and
// no observed peaks), or when a bound is not finite.
FixedPointRealization DesignFixedPoint(const DiscreteController& controller,
                                       const SignalRanges& ranges, Numeric numeric,
                                       const std::optional<Eigen::VectorXd>& observed_state_peaks,
                                       const FixedPointOptions& options = {});

// The raw value of a real signal in a format: round(a 2^f), saturated to W.
int64_t QuantizeSignal(double value, int frac_bits, int word_bits);
double DequantizeSignal(int64_t raw, int frac_bits);

// Largest f with headroom * bound * 2^f <= 2^(word_bits-1) - 1 (bound 0: W-1).
int FracBitsForBound(double bound, double headroom, int word_bits);

}  // namespace qlcc::codegen

namespace qlcc::codegen {

// The controller whose coefficients are those the fixed-point C multiplies
// by (raw 2^-f; dropped terms 0), for the closed-loop poles.
DiscreteController QuantizedCoefficients(const FixedPointRealization& fx,
                                                 const DiscreteController& original);
// The same controller with every coefficient rounded to float (float32 C).
DiscreteController Float32Coefficients(const DiscreteController& original);

}  // namespace qlcc::codegen
