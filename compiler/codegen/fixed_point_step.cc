#include "compiler/codegen/fixed_point_step.h"

#include <cassert>
#include <cmath>

#include "runtime/qlcc_fixed.h"

namespace qlcc::codegen {

FixedPointStep::FixedPointStep(const FixedPointRealization& fx) : fx_(fx) {
  x_.assign(static_cast<size_t>(fx.order), 0);
  next_ = x_;
  operands_.assign(static_cast<size_t>(fx.order) + 3, 0);
}

int64_t FixedPointStep::EvalRow(const FixedRow& row, const std::vector<int64_t>& operands,
                                bool* saturated) const {
  const double word_max = std::ldexp(1.0, fx_.word_bits - 1);
  if (fx_.word_bits == 16) {
    int32_t acc = 0;
    for (const auto& t : row.terms) {
      acc = qlcc_mac_i16(acc, static_cast<int16_t>(t.raw),
                         static_cast<int16_t>(operands[static_cast<size_t>(t.operand)]), t.shift);
    }
    const double exact = std::round(std::ldexp(static_cast<double>(acc), -row.store_shift));
    *saturated = exact > word_max - 1.0 || exact < -word_max;
    return qlcc_store_i16(acc, row.store_shift);
  }
  int64_t acc = 0;
  for (const auto& t : row.terms) {
    const auto c = static_cast<int32_t>(t.raw);
    const auto s = static_cast<int32_t>(operands[static_cast<size_t>(t.operand)]);
    if (fx_.aligned) {
      assert(t.shift == 0);
      acc = qlcc_mac_exact_i32(acc, c, s);
    } else {
      acc = qlcc_mac_i32(acc, c, s, t.shift);
    }
  }
  const double exact = std::round(std::ldexp(static_cast<double>(acc), -row.store_shift));
  *saturated = exact > word_max - 1.0 || exact < -word_max;
  return qlcc_store_i32(acc, row.store_shift);
}

int64_t FixedPointStep::SubtractSaturated(int64_t a, int64_t b) const {
  if (fx_.word_bits == 16) return qlcc_sat_i16(static_cast<int32_t>(a - b));
  return qlcc_sat_i32(a - b);
}

void FixedPointStep::Init(int64_t y0_raw) {
  operands_.assign(operands_.size(), 0);
  operands_[static_cast<size_t>(fx_.order) + 1] = fx_.has_offsets ? SubtractSaturated(y0_raw, fx_.y0_raw) : y0_raw;
  for (int i = 0; i < fx_.order; ++i) {
    bool sat = false;
    x_[static_cast<size_t>(i)] = EvalRow(fx_.init_rows[static_cast<size_t>(i)], operands_, &sat);
    if (sat) ++state_saturations_;
  }
}

void FixedPointStep::Reset() { x_.assign(x_.size(), 0); }

int64_t FixedPointStep::Step(int64_t r_raw, int64_t y_raw) {
  const auto n = static_cast<size_t>(fx_.order);
  for (size_t j = 0; j < n; ++j) operands_[j] = x_[j];
  operands_[n] = fx_.has_offsets ? SubtractSaturated(r_raw, fx_.r0_raw) : r_raw;
  operands_[n + 1] = fx_.has_offsets ? SubtractSaturated(y_raw, fx_.y0_raw) : y_raw;
  operands_[n + 2] = 0;
  bool sat = false;
  const int64_t u = EvalRow(fx_.u_row, operands_, &sat);
  last_u_raw_ = u;
  const int64_t a = fx_.has_offsets ? SubtractSaturated(u, -fx_.u0_raw) : u;
  const int64_t applied = a < fx_.u_min_raw ? fx_.u_min_raw : (a > fx_.u_max_raw ? fx_.u_max_raw : a);
  // The deviation fits the word: the format of u holds the deviation limits.
  const int64_t v = fx_.has_offsets ? applied - fx_.u0_raw : applied;
  operands_[n + 2] = v;
  for (size_t i = 0; i < n; ++i) {
    next_[i] = EvalRow(fx_.state_rows[i], operands_, &sat);
    if (sat) ++state_saturations_;
  }
  x_.swap(next_);
  return applied;
}

void FixedPointStep::InitReal(double y0) { Init(QuantizeSignal(y0, fx_.y.frac_bits, fx_.word_bits)); }

double FixedPointStep::StepReal(double r, double y) {
  const int64_t v = Step(QuantizeSignal(r, fx_.r.frac_bits, fx_.word_bits),
                         QuantizeSignal(y, fx_.y.frac_bits, fx_.word_bits));
  return DequantizeSignal(v, fx_.u.frac_bits);
}

void FixedPointStep::InitDeviation(double y0) { InitReal(y0 + fx_.offsets.y0); }

double FixedPointStep::StepDeviation(double r, double y) {
  return StepReal(r + fx_.offsets.y0, y + fx_.offsets.y0) - fx_.offsets.u0;
}

}  // namespace qlcc::codegen
