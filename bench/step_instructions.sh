#!/usr/bin/env bash
# Instructions per <prefix>_step of emitted C, counted by callgrind (counts are
# repeatable whatever else the machine does, unlike timings), checked against
# a cost bound; and the controller's Cortex-M4 .text/.data/.bss.
#   bench/step_instructions.sh DIR...     (each DIR written by `qlcc compile`)
# Compiles DIR/<prefix>.c at -O2 with a driver that calls the step CALLS times
# on varying inputs, and prints the instructions counted inside the step
# divided by the number of calls. Exit status 1 when a step exceeds its bound.
#
# The bound (the realization's multiply-accumulate count plus a stated
# overhead per row and per step, times a margin for the compiler):
#
#   instructions <= m (w M + s R + F)
#
# M multiply-accumulates of one step, R rows it stores, w instructions of one
# multiply-accumulate, s of one row's store, F the fixed overhead, m the
# margin for the compiler (2, or 1 for the unrolled fixed-point step): defined,
# with the reasons for w, s and F per arithmetic, in one place,
# compiler/codegen/step_cost.h, and read here from DIR/report.json
# (codegen.step_cost), the figures the report states. A codegen test
# (StepBound.ScriptAgreesWithTheReport) runs this script and checks its M, R
# and bound against the report's.
set -euo pipefail
. "$(dirname "$0")/step_driver.sh"
[ $# -ge 1 ] || { echo "usage: bench/step_instructions.sh DIR..." >&2; exit 2; }
calls=${CALLS:-10000}
opt=${OPT:--O2}  # OPT=-O0 shows a step beyond its bound
status=0
for dir in "$@"; do
  work=$(mktemp -d)
  trap 'rm -rf "$work"' EXIT
  step_driver "$dir" "$work"
  cc -std=c99 "$opt" -DCALLS="${calls}L" -I"$dir" -o "$work/driver" "$work/driver.c" "$dir/${prefix}.c" -lm
  valgrind --tool=callgrind --callgrind-out-file="$work/cg.out" \
    --toggle-collect="${prefix}_step" "$work/driver" > /dev/null 2> "$work/cg.log"
  ir=$(sed -n 's/^summary: \([0-9]*\).*/\1/p' "$work/cg.out")
  per_step=$((ir / calls))
  # M, R, w, s, F and the bound from the report (Debian's python3).
  read -r macs rows w s f margin bound < <(python3 - "$dir/report.json" <<'PY'
import json, sys
c = json.load(open(sys.argv[1]))["codegen"]["step_cost"]
print(c["macs"], c["stored_rows"], c["instructions_per_mac"], c["instructions_per_row"],
      c["fixed_overhead"], c["margin"], c["instruction_bound"])
PY
)
  [ "$bound" -eq $((margin * (w * macs + s * rows + f))) ] ||
    { echo "step_instructions: $dir/report.json: bound $bound is not $margin ($w M + $s R + $f)" >&2; exit 2; }
  verdict=ok
  if [ "$per_step" -gt "$bound" ]; then verdict=EXCEEDED; status=1; fi
  sizes="(arm-none-eabi-gcc not installed)"
  if command -v arm-none-eabi-gcc > /dev/null; then
    arm-none-eabi-gcc -std=c99 -Os -mthumb -mcpu=cortex-m4 -mfloat-abi=hard -mfpu=fpv4-sp-d16 \
      -ffunction-sections -I"$dir" -c "$dir/${prefix}.c" -o "$work/arm.o"
    sizes=$(arm-none-eabi-size "$work/arm.o" | awk 'NR == 2 { printf ".text %d .data %d .bss %d", $1, $2, $3 }')
  fi
  echo "${prefix} (${type}): ${per_step} instructions per ${prefix}_step (callgrind, ${opt}, ${calls} calls);" \
       "M = ${macs} multiply-accumulates, R = ${rows} rows, bound ${margin} (${w} M + ${s} R + ${f}) = ${bound}: ${verdict};" \
       "Cortex-M4 -Os ${sizes}"
  rm -rf "$work"
  trap - EXIT
done
exit $status
