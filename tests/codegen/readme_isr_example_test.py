#!/usr/bin/python3
"""The README's interrupt example, compiled and run against the golden maglev C.

    readme_isr_example_test.py SOURCE_DIR GCC WORK_DIR

Takes the first ```c block after "## Embedding the generated C" in README.md,
adds stand-ins for the firmware's I/O (a gap sensor in millimetres, a coil
driver in volts), compiles it with the emitted maglev.c of
tests/compile/golden/maglev/ (the maglev example's C, kept equal to what
`qlcc compile` writes by the golden test) under the strict flags the emitted C
is held to, and runs it:
  - at rest at the operating point (gap 20 mm, reference 20 mm) the coil gets
    u0 = 1.2 V: the spec's plant.operating_point, which is also the
    nonlinear model's equilibrium R h0 sqrt(m g / kL) = 60 * 0.02 * 1 V
    (examples/maglev/maglev-nonlinear.json);
  - with the ball below the reference (a larger gap) the command rises above
    1.2 V at once (more current pulls the ball up: the plant's high-frequency
    gain is negative, so the controller's direct term in y is positive), and
    every command lies in the absolute range [0, 12] V (a C that clamped the
    deviation limits [-1.2, 10.8] without adding u0 would leave it).
Exit 0 when all hold.
"""
import os
import re
import subprocess
import sys

STRICT = ["-std=c99", "-Wall", "-Wextra", "-Wconversion", "-Wshadow", "-pedantic", "-Werror"]

STUBS = """#include <stdio.h>
static double gap_mm = 20.0;
static double coil_volts = -1.0;
static double reference_mm(void) { return 20.0; }
static double read_gap_mm(void) { return gap_mm; }
static void set_coil_voltage(double volts) { coil_volts = volts; }
"""

MAIN = """
int main(void) {
  int k;
  control_init();
  control_isr();
  printf("%.12f\\n", coil_volts);
  gap_mm = 20.5;
  for (k = 0; k < 50; ++k) {
    control_isr();
    printf("%.12f\\n", coil_volts);
  }
  return 0;
}
"""


def main():
    if len(sys.argv) != 4 or not sys.argv[2]:
        print("FAIL: gcc not found at configure time: install the Debian package 'gcc' (make setup)")
        return 1
    src, gcc, work = sys.argv[1], sys.argv[2], sys.argv[3]
    readme = open(os.path.join(src, "README.md"), encoding="utf-8").read()
    section = readme.split("## Embedding the generated C", 1)
    if len(section) != 2:
        print("FAIL: README.md has no section 'Embedding the generated C'")
        return 1
    block = re.search(r"```c\n(.*?)```", section[1], re.S)
    if not block:
        print("FAIL: no ```c block in the README's embedding section")
        return 1
    os.makedirs(work, exist_ok=True)
    program = os.path.join(work, "isr_example.c")
    with open(program, "w") as f:
        f.write(STUBS + block.group(1) + MAIN)
    golden = os.path.join(src, "tests", "compile", "golden", "maglev")
    exe = os.path.join(work, "isr_example")
    build = subprocess.run([gcc] + STRICT + ["-I", golden, "-I", os.path.join(src, "runtime"), program,
                                             os.path.join(golden, "maglev.c"), "-o", exe],
                           capture_output=True, text=True)
    if build.returncode:
        print("FAIL: the README example does not compile:\n" + build.stderr)
        return 1
    run = subprocess.run([exe], capture_output=True, text=True)
    volts = [float(v) for v in run.stdout.split()]
    failures = []
    if run.returncode or len(volts) != 51:
        failures.append("the example did not run whole (exit %d, %d lines)" % (run.returncode, len(volts)))
    elif abs(volts[0] - 1.2) > 1e-6:
        failures.append("at rest at 20 mm the coil gets %.9g V, not u0 = 1.2 V" % volts[0])
    if volts and not all(0.0 <= v <= 12.0 for v in volts):
        failures.append("a command outside [0, 12] V: %s" % [v for v in volts if not 0.0 <= v <= 12.0][:3])
    if len(volts) > 1 and not volts[1] > volts[0]:
        failures.append("a gap of 20.5 mm (ball below the reference) gives %.9g V, not more than at rest" % volts[1])
    for f in failures:
        print("FAIL: " + f)
    if not failures:
        print("ok: the README's interrupt example compiles strictly and commands %.9g V at rest, %.9g V at 20.5 mm"
              % (volts[0], volts[1]))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
