#!/usr/bin/python3
"""MISRA C:2012 check of emitted controllers with cppcheck's MISRA addon.

    misra_check.py CPPCHECK RUNTIME_DIR WORK_DIR FOLDER...

Each FOLDER holds one emitted controller (<prefix>.c, <prefix>.h, README.md;
qlcc_fixed.h is taken from RUNTIME_DIR, the copy every fixed-point folder
gets). cppcheck (Debian package cppcheck) runs its misra addon on <prefix>.c
with the folder and the runtime on the include path, and every finding's
rule must be one the folder's README.md lists as a deviation in its section
"MISRA C:2012" (a line "- Rule N.M ..." with the rationale): the emitted
README documents exactly what a MISRA review of the C finds. A positive
control first runs the addon on a file with known violations (a second
return, rule 15.5; an unused macro, rule 2.5), so that an addon that does not
run cannot pass the check. Exit 0 when every folder passes.
"""
import concurrent.futures
import os
import re
import subprocess
import sys

FINDING = re.compile(r"^(?P<file>[^:\n]+):(?P<line>\d+):\d+: \w+: .*\[misra-c2012-(?P<rule>\d+\.\d+)\]$", re.M)
DEVIATION = re.compile(r"^- Rule (\d+\.\d+)\b", re.M)


def findings(cppcheck, source, includes, work):
    """(rule, file:line) of every MISRA finding of one translation unit."""
    cmd = [cppcheck, "--addon=misra", "--std=c99", "--quiet", "--error-exitcode=0",
           "--cppcheck-build-dir=" + work] + ["-I" + i for i in includes] + [source]
    os.makedirs(work, exist_ok=True)
    run = subprocess.run(cmd, capture_output=True, text=True)
    if run.returncode != 0:
        raise RuntimeError("cppcheck failed on %s (exit %d):\n%s" % (source, run.returncode, run.stderr[-2000:]))
    out = run.stdout + run.stderr
    if "Bailing out" in out or "Traceback" in out:
        raise RuntimeError("the misra addon did not run on %s:\n%s" % (source, out[-2000:]))
    return [(m.group("rule"), "%s:%s" % (os.path.basename(m.group("file")), m.group("line")))
            for m in FINDING.finditer(out)]


def documented(folder):
    readme = open(os.path.join(folder, "README.md"), encoding="utf-8").read()
    section = readme.split("## MISRA C:2012", 1)
    if len(section) != 2:
        return None
    body = section[1].split("\n## ", 1)[0]
    return set(DEVIATION.findall(body))


def check_folder(cppcheck, runtime, work, folder):
    # The library; <prefix>_sil.c is a host program (stdio), not firmware.
    sources = [f for f in os.listdir(folder) if f.endswith(".c") and not f.endswith("_sil.c")]
    if len(sources) != 1:
        return ["%s: expected one .c file, found %s" % (folder, sources)]
    allowed = documented(folder)
    if allowed is None:
        return ["%s/README.md has no section 'MISRA C:2012'" % folder]
    name = os.path.basename(os.path.normpath(folder))
    found = findings(cppcheck, os.path.join(folder, sources[0]), [folder, runtime], os.path.join(work, name))
    problems = ["%s: rule %s at %s is not a documented deviation" % (name, rule, where)
                for rule, where in found if rule not in allowed]
    rules = sorted({rule for rule, _ in found}, key=lambda r: [int(p) for p in r.split(".")])
    print("%s: %d findings, rules %s, all documented: %s" % (name, len(found), ", ".join(rules) or "none",
                                                          "yes" if not problems else "no"))
    return problems


def main():
    cppcheck, runtime, work = sys.argv[1], sys.argv[2], sys.argv[3]
    folders = sys.argv[4:]
    if not cppcheck or not os.path.exists(cppcheck):
        print("FAIL: cppcheck not found: install the Debian package 'cppcheck' (make setup)")
        return 1
    os.makedirs(work, exist_ok=True)
    control = os.path.join(work, "control.c")
    with open(control, "w") as f:
        f.write("#define UNUSED_MACRO 1\nint control(int a);\nint control(int a) {\n  if (a > 0) {\n"
                "    return 1;\n  }\n  return 0;\n}\n")
    rules = {rule for rule, _ in findings(cppcheck, control, [], os.path.join(work, "control"))}
    if not {"15.5", "2.5"} <= rules:
        print("FAIL: the misra addon did not report rules 15.5 and 2.5 on the control file (got %s)" % sorted(rules))
        return 1
    problems = []
    with concurrent.futures.ThreadPoolExecutor(max_workers=2) as pool:
        for p in pool.map(lambda d: check_folder(cppcheck, runtime, work, d), folders):
            problems += p
    for p in problems:
        print("FAIL: " + p)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
