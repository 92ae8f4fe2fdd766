#!/usr/bin/env bash
# Instructions per <prefix>_step of emitted C, counted by callgrind (counts are
# repeatable whatever else the machine does, unlike timings), checked against
# a cost bound; and the controller's Cortex-M4 .text/.data/.bss.
#   bench/step_instructions.sh DIR...     (each DIR written by `qlcc compile`)
# Compiles DIR/<prefix>.c at -O2 with a driver that calls the step CALLS times
# on varying inputs, and prints the instructions counted inside the step
# divided by the number of calls. Exit status 1 when a step exceeds its bound.
#
# The bound (issue 5: "within 2x of the realization's multiply-accumulate
# count plus a stated fixed overhead"):
#
#   instructions <= 2 (w M + s R + F)
#
# M  multiply-accumulates of one step, from DIR/codegen-model.json: the
#    nonzero coefficients the step multiplies by (fixed point: the terms of
#    rows 0..n of the term table, row_begin[n+1]; floating point: the nonzero
#    entries of Cc, Dr, Dy, Ac, Br, By, Bv);
# R  rows the step stores: u and the n states (n + 1);
# w  instructions of one multiply-accumulate as the emitted C writes it;
# s  instructions of one row's store; F the fixed overhead of a step.
#
# Fixed point (the step loops over static const term tables, qlcc_mac_*):
#   w = 13: 4 loads (coefficient, operand index, shift, operand), 1 multiply,
#           2 for the rounding constant (1 << sh) >> 1, 1 add, 1 shift,
#           1 accumulate, 3 of loop control (advance, compare, branch);
#   s = 24: the call of the row function and its return (2), its register
#           saves and restores (8), its loop set-up from row_begin (4), the
#           store's rounding shift (4) and saturation (2 compares and
#           branches, 4), the state's copy into w and back (2);
#   F = 12: the step's call and return (2), r and y into w (2), clamping u to
#           the actuator limits (2 compares, 2 selects), return value (2),
#           frame set-up (2).
# Floating point (unrolled, coefficients as memory operands):
#   w = 2:  multiply and add;
#   s = 1:  the state's store;
#   F = 12: call and return (2), clamping (2 compares, 2 selects), loading
#           the states (counted here, not per row, as n <= 6 here: 6).
# The factor 2 is the margin for the compiler's choices (register pressure,
# spills); a step beyond it has lost its structure (a call per term, a
# library call for a 64-bit shift, unrolled code that was not folded).
set -euo pipefail
[ $# -ge 1 ] || { echo "usage: bench/step_instructions.sh DIR..." >&2; exit 2; }
calls=${CALLS:-10000}
opt=${OPT:--O2}  # OPT=-O0 shows a step beyond its bound
status=0
for dir in "$@"; do
  header=$(ls "$dir"/*.h | grep -v qlcc_fixed.h | head -n 1)
  prefix=$(basename "$header" .h)
  # The signal type, from the step's declaration: "<type> <prefix>_step(".
  type=$(sed -n "s/^\([a-z0-9_]*\) ${prefix}_step(.*/\1/p" "$header" | head -n 1)
  [ -n "$type" ] || { echo "step_instructions: no ${prefix}_step declaration in $header" >&2; exit 2; }
  work=$(mktemp -d)
  trap 'rm -rf "$work"' EXIT
  cat > "$work/driver.c" <<C
#include "${prefix}.h"
int main(void) {
  ${prefix}_state_t s;
  volatile ${type} sink = 0;
  long k;
  ${prefix}_init(&s, (${type})0);
  for (k = 0; k < ${calls}L; ++k) {
    /* a slowly varying reference and measurement, small in every numeric type */
    ${type} r = (${type})((k & 255) * 3);
    ${type} y = (${type})((k & 127) * 2);
    sink = ${prefix}_step(&s, r, y);
  }
  (void)sink;
  return 0;
}
C
  cc -std=c99 "$opt" -I"$dir" -o "$work/driver" "$work/driver.c" "$dir/${prefix}.c" -lm
  valgrind --tool=callgrind --callgrind-out-file="$work/cg.out" \
    --toggle-collect="${prefix}_step" "$work/driver" > /dev/null 2> "$work/cg.log"
  ir=$(sed -n 's/^summary: \([0-9]*\).*/\1/p' "$work/cg.out")
  per_step=$((ir / calls))
  # M, R and the constants from the model (Debian's python3).
  read -r macs rows w s f < <(python3 - "$dir/codegen-model.json" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))
n = int(m["order"])
if m["is_fixed"]:
    macs = int(m["row_begin"][n + 1]["value"])
    w, s, f = 13, 24, 12
else:
    values = [e["value"] for e in m["cc"] + m["br"] + m["by"] + m["bv"]]
    values += [e["value"] for row in m["ac"] for e in row["row"]]
    values += [m["dr"], m["dy"]]
    macs = sum(1 for v in values if float(v.rstrip("f")) != 0.0)
    w, s, f = 2, 1, 12
print(macs, n + 1, w, s, f)
PY
)
  bound=$((2 * (w * macs + s * rows + f)))
  verdict=ok
  if [ "$per_step" -gt "$bound" ]; then verdict=EXCEEDED; status=1; fi
  sizes="(arm-none-eabi-gcc not installed)"
  if command -v arm-none-eabi-gcc > /dev/null; then
    arm-none-eabi-gcc -std=c99 -Os -mthumb -mcpu=cortex-m4 -mfloat-abi=hard -mfpu=fpv4-sp-d16 \
      -ffunction-sections -I"$dir" -c "$dir/${prefix}.c" -o "$work/arm.o"
    sizes=$(arm-none-eabi-size "$work/arm.o" | awk 'NR == 2 { printf ".text %d .data %d .bss %d", $1, $2, $3 }')
  fi
  echo "${prefix} (${type}): ${per_step} instructions per ${prefix}_step (callgrind, ${opt}, ${calls} calls);" \
       "M = ${macs} multiply-accumulates, R = ${rows} rows, bound 2 (${w} M + ${s} R + ${f}) = ${bound}: ${verdict};" \
       "Cortex-M4 -Os ${sizes}"
  rm -rf "$work"
  trap - EXIT
done
exit $status
