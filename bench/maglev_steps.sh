#!/usr/bin/env bash
# The step figures of the README's Performance section: the maglev servo
# (examples/maglev/maglev.json, q31) and its servo/ADRC variants in q31 and
# float32 (tests/compile/cases/), compiled by qlcc into WORK and measured by
# bench/step_instructions.sh (callgrind instructions against the bound, and
# Cortex-M4 sizes) and, for the fixed-point ones, by
# bench/cortex_m4_step_instructions.sh (instructions under QEMU against the
# Cortex-M4 bound). Fails when a step exceeds a bound.
#   bench/maglev_steps.sh QLCC WORK
set -euo pipefail
qlcc=$1
work=$2
here=$(cd "$(dirname "$0")" && pwd)
src=$(dirname "$here")
dirs=()
fixed=()
for spec in examples/maglev/maglev.json tests/compile/cases/maglev-adrc-q31.json \
            tests/compile/cases/maglev-servo-float32.json tests/compile/cases/maglev-adrc-float32.json; do
  out="$work/$(basename "$spec" .json)"
  "$qlcc" compile "$src/$spec" -o "$out" --quiet 2> /dev/null
  dirs+=("$out")
  [ -f "$out/qlcc_fixed.h" ] && fixed+=("$out")
done
"$here/step_instructions.sh" "${dirs[@]}"
"$here/cortex_m4_step_instructions.sh" "${fixed[@]}"
