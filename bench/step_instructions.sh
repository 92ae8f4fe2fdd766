#!/usr/bin/env bash
# Instructions per <prefix>_step of emitted C, counted by callgrind (counts are
# repeatable whatever else the machine does, unlike timings).
#   bench/step_instructions.sh DIR       (DIR written by `qlcc compile`)
# Compiles DIR/<prefix>.c at -O2 with a driver that calls the step CALLS times
# on varying inputs, and prints the instructions counted inside the step
# divided by the number of calls.
set -euo pipefail
dir=$1
calls=${CALLS:-10000}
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
cc -std=c99 -O2 -I"$dir" -o "$work/driver" "$work/driver.c" "$dir/${prefix}.c" -lm
valgrind --tool=callgrind --callgrind-out-file="$work/cg.out" \
  --toggle-collect="${prefix}_step" "$work/driver" > /dev/null 2> "$work/cg.log"
ir=$(sed -n 's/^summary: \([0-9]*\).*/\1/p' "$work/cg.out")
echo "${prefix} (${type}): $((ir / calls)) instructions per ${prefix}_step (callgrind, -O2, ${calls} calls)"
