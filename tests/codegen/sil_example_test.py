#!/usr/bin/python3
"""The emitted software-in-the-loop program, built and run with cmake alone.

    sil_example_test.py CMAKE CTEST WORK_DIR FOLDER[+fails] ...

Each FOLDER is a `qlcc compile` output (the maglev variants fixture). It is
copied to WORK_DIR, configured from scratch with the emitted CMakeLists.txt
(the C compiler's default, the strict warnings the emitted C is held to
added as errors), built, and its ctest run: it passes for a design that
meets its specs, and fails for a FOLDER marked +fails (forced emission of a
design whose figures miss them). Then the program's figures are compared
with the folder's report.json, verification.runs, run by run: the program
computes them from its own simulation (the plant in double, sampled exactly
by the ZOH the compiler wrote into it) and from the C itself, so they
agree with the compiler's simulation of the bit-exact model to rounding:
  - overshoot, settling time, rise time and steady-state error to 1e-9
    relative (1e-12 absolute near 0; infinite only where the report's is);
  - the largest command, for a run that never saturates (then the command
    applied is the command computed), to the command's resolution;
  - a run is reported missing the spec exactly where one of these figures
    fails a check of the report (the hold checks are the report's alone).
Exit 0 when all hold.
"""
import json
import math
import os
import re
import shutil
import subprocess
import sys

STRICT = "-Wall -Wextra -Wconversion -Wshadow -pedantic -Werror"
FIGURES = ["overshoot_pct", "settling_time_s", "rise_time_s", "steady_state_error"]
LINE = re.compile(r"^from (\S+) to (\S+):(.*)$")


def run(cmd, cwd=None):
    p = subprocess.run(cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    return p.returncode, p.stdout


def close(a, b, rel, absolute):
    if math.isinf(a) or math.isinf(b):
        return a == b
    return abs(a - b) <= max(rel * max(abs(a), abs(b)), absolute)


def check_folder(cmake, ctest, work, folder, should_fail):
    errors = []
    name = os.path.basename(folder)
    report = json.load(open(os.path.join(folder, "report.json")))
    prefix = next(f["name"][:-len("_sil.c")] for f in report["codegen"]["files"] if f["name"].endswith("_sil.c"))
    src = os.path.join(work, name)
    shutil.rmtree(src, ignore_errors=True)
    shutil.copytree(folder, src)
    build = os.path.join(src, "build")
    rc, out = run([cmake, "-S", src, "-B", build, "-DCMAKE_C_FLAGS=" + STRICT])
    if rc != 0:
        return [f"{name}: cmake configure failed:\n{out}"]
    rc, out = run([cmake, "--build", build])
    if rc != 0:
        return [f"{name}: build failed:\n{out}"]
    rc, out = run([ctest, "--test-dir", build, "--output-on-failure"])
    if (rc != 0) != should_fail:
        errors.append(f"{name}: ctest exit {rc}, expected {'failure' if should_fail else 'success'}:\n{out}")
    rc, out = run([os.path.join(build, prefix + "_sil")])
    lines = [LINE.match(l) for l in out.splitlines()]
    lines = [m for m in lines if m]
    runs = report["verification"]["runs"]
    if len(lines) != len(runs):
        return errors + [f"{name}: {len(lines)} runs printed, the report has {len(runs)}:\n{out}"]
    resolution = report["verification"]["command_resolution"]
    for m, r in zip(lines, runs):
        words = m.group(3).split()
        values = {words[i]: float(words[i + 1]) for i in range(0, len(words) - 1, 2)
                  if re.match(r"^[a-z_]+$", words[i]) and re.match(r"^[-+0-9.einf]+$", words[i + 1])}
        where = f"{name}: run {m.group(1)} -> {m.group(2)}"
        to = r["from"] + r["step"] if r["kind"] == "transition" else r["step"]
        if not (float(m.group(1)) == r["from"] and close(float(m.group(2)), to, 1e-15, 0.0)):
            errors.append(f"{where}: not the report's run {r['from']} -> {to}")
        for key in FIGURES:
            if not close(values[key], float(r[key]), 1e-9, 1e-12):
                errors.append(f"{where}: {key} {values[key]!r}, report {r[key]!r}")
        if r["saturated_fraction"] == 0:
            if not close(values["max_abs_command"], r["max_abs_u"], 1e-9, resolution):
                errors.append(f"{where}: max_abs_command {values['max_abs_command']!r}, report max_abs_u "
                              f"{r['max_abs_u']!r} (resolution {resolution})")
            if values["limit_fraction"] != 0:
                errors.append(f"{where}: at a limit {values['limit_fraction']}, the report never saturates")
        missed = {c["metric"] for c in r["checks"] if not c["met"] and c["metric"] in FIGURES}
        printed = set(re.findall(r"MISSES (\w+)", m.group(3))) & set(FIGURES)
        if missed != printed:
            errors.append(f"{where}: the program says it misses {sorted(printed)}, the report {sorted(missed)}")
    return errors


def main():
    cmake, ctest, work = sys.argv[1:4]
    os.makedirs(work, exist_ok=True)
    errors = []
    for arg in sys.argv[4:]:
        folder, _, mark = arg.partition("+")
        errors += check_folder(cmake, ctest, work, folder, mark == "fails")
    for e in errors:
        print(e)
    print(f"{len(sys.argv) - 4} folders, {len(errors)} errors")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
