#pragma once
// Bit-exact C++ model of the emitted fixed-point step: it executes the plan
// of a FixedPointRealization with the very functions of runtime/qlcc_fixed.h
// that the emitted C calls, in the same order, on the same integer types
// (int16_t/int32_t for q15, int32_t/int64_t for q31). The back-to-back tests
// check that the compiled C matches it bit for bit; the quantized loop check
// runs it in closed loop.
//
//   u_raw  = store(sum of terms of u_row, k_u)        (u in the format of u)
//   v_raw  = clamp(u_raw, u_min_raw, u_max_raw)
//   x+_i   = store(sum of terms of state_rows[i], k_i) (from the old x)
//   init:  x_i = store(term of init_rows[i] on y0)
//
// With an operating point (FixedPointRealization::has_offsets) r, y and the
// returned command are absolute: the operands are sat(r - R0), sat(y - Y0),
// the command a = clamp(sat(u_raw + U0), u_min_raw, u_max_raw) is returned
// and v = a - U0 (exact) is the operand of the state rows.
#include <cstdint>
#include <vector>

#include "compiler/codegen/fixed_point_format.h"

namespace qlcc::codegen {

class FixedPointStep {
 public:
  explicit FixedPointStep(const FixedPointRealization& fx);

  void Init(int64_t y0_raw);
  void Reset();
  // The saturated command, raw: v, or the absolute a with an operating point.
  int64_t Step(int64_t r_raw, int64_t y_raw);

  // Real-valued wrappers: quantize r, y (absolute) to their formats (round,
  // saturate), step, and return the command in real units.
  void InitReal(double y0);
  double StepReal(double r, double y);
  // The loop simulation's view, in the design's deviations: the sensor
  // reports y0 + y, the plant gets the returned command minus u0.
  void InitDeviation(double y0);
  double StepDeviation(double r, double y);

  const std::vector<int64_t>& state() const { return x_; }
  // Stores of a state that saturated since construction (a bound was wrong).
  int state_saturations() const { return state_saturations_; }
  // u of the last Step, raw, before the clamp to the limits (a deviation).
  int64_t last_u_raw() const { return last_u_raw_; }

 private:
  int64_t EvalRow(const FixedRow& row, const std::vector<int64_t>& operands, bool* saturated) const;
  // a - b saturated to the word, as qlcc_sat_i16/i32 of the wider difference.
  int64_t SubtractSaturated(int64_t a, int64_t b) const;

  const FixedPointRealization& fx_;
  std::vector<int64_t> x_, next_, operands_;
  int state_saturations_ = 0;
  int64_t last_u_raw_ = 0;
};

}  // namespace qlcc::codegen
