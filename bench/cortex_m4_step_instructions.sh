#!/usr/bin/env bash
# Instructions a Cortex-M4 executes per <prefix>_step of emitted fixed-point
# C, counted under QEMU, checked against the bound of report.json.
#   bench/cortex_m4_step_instructions.sh DIR...   (each DIR written by `qlcc compile`)
#
# How: DIR/<prefix>.c is built with the flags of the size figures (-Os,
# Thumb-2, hard float) into a bare-metal program for the mps2-an386 board
# (tests/codegen/arm: vector table, semihosting) whose main calls
# <prefix>_init once, then <prefix>_step N times on the inputs of
# bench/step_instructions.sh. qemu-system-arm runs it with one guest
# instruction per translation block (-accel tcg,one-insn-per-tb=on, or
# -singlestep before QEMU 8.1) and -d exec,nochain (a trace line for every
# block executed, with the function it is in), so each trace line is one
# instruction executed. The lines from the entry into <prefix>_step until
# control is back in main (what the step calls included: a runtime library
# helper would count) are counted for N = 100 and N = 300; the difference
# over 200 steps is the step's own count, without init and start-up. Exit
# status 2 when a build or a run fails, 1 when a step exceeds the bound
# m (w M + s R + F) of DIR/report.json (codegen.step_cost.cortex_m4, defined
# in compiler/codegen/step_cost.h).
set -euo pipefail
. "$(dirname "$0")/step_driver.sh"
[ $# -ge 1 ] || { echo "usage: bench/cortex_m4_step_instructions.sh DIR..." >&2; exit 2; }
here=$(cd "$(dirname "$0")" && pwd)
arm="$here/../tests/codegen/arm"
flags=(-std=c99 -Os -mthumb -mcpu=cortex-m4 -mfloat-abi=hard -mfpu=fpv4-sp-d16 -ffunction-sections)
for tool in arm-none-eabi-gcc arm-none-eabi-nm qemu-system-arm; do
  command -v "$tool" > /dev/null || { echo "cortex_m4_step_instructions: $tool not found (make setup)" >&2; exit 2; }
done
# One guest instruction per translation block: the accelerator's property
# since QEMU 8.1, the -singlestep option before (removed in 9.0).
if qemu-system-arm -M none -accel tcg,help 2>&1 | grep -q one-insn-per-tb; then
  one_insn=(-accel tcg,one-insn-per-tb=on)
else
  one_insn=(-singlestep)
fi
status=0
for dir in "$@"; do
  work=$(mktemp -d)
  trap 'rm -rf "$work"' EXIT
  step_driver "$dir" "$work"
  # Writes the count for $1 steps into $work/count; fails loudly (the
  # caller's set -e does not reach into a command substitution).
  count() {
    if ! arm-none-eabi-gcc "${flags[@]}" -DCALLS="$1" --specs=rdimon.specs -nostartfiles -T "$arm/mps2_an386.ld" \
        -I"$dir" "$arm/startup.c" "$work/driver.c" "$dir/${prefix}.c" -o "$work/step.elf"; then
      echo "cortex_m4_step_instructions: $dir: the Cortex-M4 build failed" >&2; exit 2
    fi
    if ! timeout 30 qemu-system-arm -M mps2-an386 -nographic -semihosting "${one_insn[@]}" -d exec,nochain \
        -D "$work/trace" -kernel "$work/step.elf" > /dev/null; then
      echo "cortex_m4_step_instructions: $dir: the QEMU run failed or hung (a fault?)" >&2; exit 2
    fi
    awk -v step="${prefix}_step" '/^Trace / { if ($NF == step) inside = 1; else if ($NF == "main") inside = 0;
                                             if (inside) n++ } END { print n + 0 }' "$work/trace" > "$work/count"
  }
  count 100
  few=$(cat "$work/count")
  count 300
  many=$(cat "$work/count")
  per_step=$(( (many - few) / 200 ))
  if [ "$few" -le 0 ] || [ "$per_step" -le 0 ]; then
    echo "cortex_m4_step_instructions: $dir: no instruction of ${prefix}_step in the trace" >&2; exit 2
  fi
  read -r macs rows w s f margin bound < <(python3 - "$dir/report.json" <<'PY'
import json, sys
c = json.load(open(sys.argv[1]))["codegen"]["step_cost"]
t = c["cortex_m4"]
if t is None:
    print("0 0 0 0 0 0 -1")
else:
    print(c["macs"], c["stored_rows"], t["instructions_per_mac"], t["instructions_per_row"],
          t["fixed_overhead"], t["margin"], t["instruction_bound"])
PY
)
  verdict="no bound (floating point)"
  if [ "$bound" -ge 0 ]; then
    [ "$bound" -eq $((margin * (w * macs + s * rows + f))) ] ||
      { echo "cortex_m4_step_instructions: $dir/report.json: bound $bound is not $margin ($w M + $s R + $f)" >&2; exit 2; }
    verdict="bound ${margin} (${w} M + ${s} R + ${f}) = ${bound}: ok"
    if [ "$per_step" -gt "$bound" ]; then verdict="bound ${margin} (${w} M + ${s} R + ${f}) = ${bound}: EXCEEDED"; status=1; fi
  fi
  echo "${prefix} (${type}): ${per_step} Cortex-M4 instructions per ${prefix}_step (qemu-system-arm ${one_insn[*]}," \
       "200 steps); M = ${macs} multiply-accumulates, R = ${rows} rows, ${verdict}"
  rm -rf "$work"
  trap - EXIT
done
exit $status
