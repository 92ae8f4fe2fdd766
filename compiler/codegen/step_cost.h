#pragma once
// The work of one emitted <prefix>_step and the instruction bounds it is held
// to, on the host (x86-64, counted by callgrind) and on a Cortex-M4 (counted
// by QEMU, one instruction per translation block):
//
//   instructions <= m (w M + s R + F)
//
// M  multiply-accumulates the emitted step is written with (the count the
//    emitted README states): fixed point, the terms of the rows of u and x+
//    (coefficients the plan dropped are not multiplied); floating point,
//    every term of the unrolled step, (n + 2) + n (n + 3) (Cc, Dr, Dy for u;
//    Ac, Br, By, Bv for each of the n rows of x+);
// R  rows the step stores: u and the n states (n + 1);
// w  instructions of one multiply-accumulate as the emitted C writes it;
// s  instructions of one row's store; F the fixed overhead of a step;
// m  the margin for the compiler's choices (register pressure, spills,
//    scheduling): 2 for the loops over tables and for floating point; 1 for
//    the unrolled fixed-point step, whose w, s and F are counted instruction
//    by instruction below and are meant to hold as they stand.
//
// Host, fixed point, layout "tables" (a loop over static const tables):
//   q15: w = 13: 4 loads (coefficient, operand index, shift, operand), 1
//        multiply, 2 for the rounding constant (1 << sh) >> 1, 1 add, 1
//        shift, 1 accumulate, 3 of loop control (advance, compare, branch);
//   q31: w = 8: 3 loads (coefficient, operand index, operand), 1 multiply,
//        1 accumulate, 3 of loop control: the aligned product has no shift;
//   s = 24: the call of the row function and its return (2), its register
//        saves and restores (8), its loop set-up from row_begin (4), the
//        store's rounding shift (4) and saturation (2 compares and branches,
//        4), the state's copy into w and back (2);
//   F = 12: the step's call and return (2), r and y into w (2), clamping u to
//        the actuator limits (2 compares, 2 selects), return value (2),
//        frame set-up (2).
// Host, fixed point, layout "unrolled" (each term written out):
//   q31: w = 4: the operand's load with sign extension, the multiply by the
//        coefficient as an immediate, the add (3), and one for an operand
//        the compiler keeps in 64 bits (a saturated deviation);
//   q15: w = 6: load, multiply by the immediate, the rounding constant's add,
//        the shift, the add (5), one spare;
//   s = 12: the store's rounding shift (4), saturation (2 compares and
//        branches, 4), the store and the state's copy back (3), one spare;
//   F = 24: call and return (2), frame (4), r and y deviations with
//        saturation (2 x 5), the command's offset, saturation and clamp (6),
//        return value (2).
// Host, floating point (unrolled, coefficients as memory operands):
//   w = 2:  multiply and add;
//   s = 1:  the state's store;
//   F = 12: call and return (2), clamping (2 compares, 2 selects), loading
//           the states (counted here, not per row, as n <= 6 here: 6).
// Cortex-M4 (Thumb-2, -Os), fixed point only (the float64 C calls the
// soft-float library there):
//   "unrolled" q31: w = 3: the operand's load, the coefficient's load from
//        the literal pool, SMLAL; q15: w = 4: the two loads, the multiply
//        with the rounding constant added (MLA), and the shifted add;
//   s = 16: the 64-bit accumulator's rounding shift (6), saturation to the
//        word (6), the store and the state's copy back (4);
//   F = 40: register saves and restores (4), r and y deviations with
//        saturation (2 x 10), the command's offset, saturation and clamp
//        (12), return (4);
//   "tables": w = 7 (q31: operand index, coefficient and operand loads,
//        SMLAL, advance, compare, branch) or 11 (q15: 4 loads, MUL, the
//        rounding constant (2), shift, add, and the loop's compare and
//        branch), s = 40 (the row function's call, saves, set-up and the
//        runtime's store for a shift of either sign), F = 40, margin 2.
// A step beyond its bound has lost its structure (a call per term, a
// library call for a 64-bit shift, unrolled code that was not folded).
//
// These constants are the only copy: report.json's codegen.step_cost carries
// them, and bench/step_instructions.sh (host) and
// bench/cortex_m4_step_instructions.sh (QEMU) read them from there to check
// their counts against the bounds.
#include <cstdint>
#include <optional>

#include <nlohmann/json.hpp>

#include "compiler/codegen/fixed_point_format.h"
#include "compiler/spec/spec.h"

namespace qlcc::codegen {

struct StepCostConstants {
  int mac_instructions = 0;    // w
  int store_instructions = 0;  // s
  int fixed_overhead = 0;      // F
  int margin = 2;              // m
};

StepCostConstants StepCostConstantsFor(Numeric numeric, ImplementationSpec::Layout layout);
// Fixed point only (none for floating point).
std::optional<StepCostConstants> CortexM4ConstantsFor(Numeric numeric, ImplementationSpec::Layout layout);

struct StepCost {
  int macs = 0;         // M
  int stored_rows = 0;  // R = n + 1
  StepCostConstants constants;
  int64_t instruction_bound = 0;  // m (w M + s R + F), host
  std::optional<StepCostConstants> cortex_m4;
  int64_t cortex_m4_bound = 0;
  nlohmann::json ToJson() const;
};

// M of the emitted step: `fixed` (required for q15/q31) gives the term
// table's rows of u and x+; floating point counts the unrolled terms.
int StepMultiplyAccumulates(Numeric numeric, int order, const FixedPointRealization* fixed);

StepCost EstimateStepCost(Numeric numeric, ImplementationSpec::Layout layout, int order,
                          const FixedPointRealization* fixed);

}  // namespace qlcc::codegen
