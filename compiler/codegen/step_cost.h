#pragma once
// The work of one emitted <prefix>_step and the instruction bound it is held
// to (within 2x of the realization's multiply-accumulate count plus a stated
// overhead per row and per step):
//
//   instructions <= 2 (w M + s R + F)
//
// M  multiply-accumulates the emitted step is written with (the count the
//    emitted README states): fixed point, the terms of the rows of u and x+
//    in the term table (coefficients the plan dropped are not multiplied);
//    floating point, every term of the unrolled step, (n + 2) + n (n + 3)
//    (Cc, Dr, Dy for u; Ac, Br, By, Bv for each of the n rows of x+);
// R  rows the step stores: u and the n states (n + 1);
// w  instructions of one multiply-accumulate as the emitted C writes it;
// s  instructions of one row's store; F the fixed overhead of a step.
//
// Fixed point (the step loops over static const term tables, qlcc_mac_*):
//   w = 13: 4 loads (coefficient, operand index, shift, operand), 1 multiply,
//           2 for the rounding constant (1 << sh) >> 1, 1 add, 1 shift,
//           1 accumulate, 3 of loop control (advance, compare, branch);
//   s = 24: the call of the row function and its return (2), its register
//           saves and restores (8), its loop set-up from row_begin (4), the
//           store's rounding shift (4) and saturation (2 compares and
//           branches, 4), the state's copy into w and back (2);
//   F = 12: the step's call and return (2), r and y into w (2), clamping u to
//           the actuator limits (2 compares, 2 selects), return value (2),
//           frame set-up (2).
// Floating point (unrolled, coefficients as memory operands):
//   w = 2:  multiply and add;
//   s = 1:  the state's store;
//   F = 12: call and return (2), clamping (2 compares, 2 selects), loading
//           the states (counted here, not per row, as n <= 6 here: 6).
// The factor 2 is the margin for the compiler's choices (register pressure,
// spills); a step beyond it has lost its structure (a call per term, a
// library call for a 64-bit shift, unrolled code that was not folded).
//
// These constants are the only copy: report.json's codegen.step_cost carries
// them, and bench/step_instructions.sh reads them from there to check the
// callgrind count of `make bench` against the bound.
#include <cstdint>

#include <nlohmann/json.hpp>

#include "compiler/codegen/fixed_point_format.h"
#include "compiler/spec/spec.h"

namespace qlcc::codegen {

struct StepCostConstants {
  int mac_instructions = 0;    // w
  int store_instructions = 0;  // s
  int fixed_overhead = 0;      // F
};

StepCostConstants StepCostConstantsFor(Numeric numeric);

struct StepCost {
  int macs = 0;         // M
  int stored_rows = 0;  // R = n + 1
  StepCostConstants constants;
  int64_t instruction_bound = 0;  // 2 (w M + s R + F)
  nlohmann::json ToJson() const;
};

// M of the emitted step: `fixed` (required for q15/q31) gives the term
// table's rows of u and x+; floating point counts the unrolled terms.
int StepMultiplyAccumulates(Numeric numeric, int order, const FixedPointRealization* fixed);

StepCost EstimateStepCost(Numeric numeric, int order, const FixedPointRealization* fixed);

}  // namespace qlcc::codegen
