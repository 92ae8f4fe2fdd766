# Sourced by bench/step_instructions.sh and bench/cortex_m4_step_instructions.sh:
# the program both count a step with, so that the host and the Cortex-M4
# figures are of the same inputs.
#   step_driver DIR WORK   sets prefix and type (the signal type, from the
#                          step's declaration "<type> <prefix>_step(") of
#                          the folder DIR, and writes WORK/driver.c: init at
#                          0, then CALLS steps (a macro: -DCALLS=N) on a
#                          slowly varying reference and measurement, small in
#                          every numeric type.
step_driver() {
  local header
  header=$(ls "$1"/*.h | grep -v qlcc_fixed.h | head -n 1)
  prefix=$(basename "$header" .h)
  type=$(sed -n "s/^\([a-z0-9_]*\) ${prefix}_step(.*/\1/p" "$header" | head -n 1)
  [ -n "$type" ] || { echo "$(basename "$0"): no ${prefix}_step declaration in $header" >&2; exit 2; }
  cat > "$2/driver.c" <<C
#include "${prefix}.h"
int main(void) {
  ${prefix}_state_t s;
  volatile ${type} sink = 0;
  long k;
  ${prefix}_init(&s, (${type})0);
  for (k = 0; k < CALLS; ++k) {
    ${type} r = (${type})((k & 255) * 3);
    ${type} y = (${type})((k & 127) * 2);
    sink = ${prefix}_step(&s, r, y);
  }
  (void)sink;
  return 0;
}
C
}
