#!/usr/bin/env python3
"""The design benchmark: every spec of bench/plants/ compiled by qlcc with
each designed architecture (servo, adrc, pid), float64, and tabulated: the
verdict, the worst settling time of the shipped loop, its peak use of the
limits, and the "qlcc PID" baseline row beside it.

It also checks what a user relies on, and exits 1 when it does not hold:
  - a spec that some architecture meets (exit 0) is either met by every
    requested architecture, or that architecture's failure names one that
    meets (the hint of a "not found" verdict);
  - "no controller exists" (verdict.kind proven_infeasible) only when the
    existence bound proves it, and then for every architecture alike.

usage: design_suite.py QLCC_BINARY WORK_DIR [--markdown FILE]
"""
import json
import os
import shutil
import subprocess
import sys

ARCHITECTURES = ("servo", "adrc", "pid")


def compile_spec(qlcc, spec, architecture, work):
    """Compile `spec` with `architecture` into work/<name>-<architecture>;
    (exit code, report.json, stderr)."""
    patched = dict(spec)
    patched["controller"] = dict(spec.get("controller", {}), architecture=architecture)
    name = "%s-%s" % (spec["name"], architecture)
    spec_path = os.path.join(work, name + ".json")
    out = os.path.join(work, name)
    for d in (out, out + ".failed"):
        shutil.rmtree(d, ignore_errors=True)
    with open(spec_path, "w") as f:
        json.dump(patched, f)
    p = subprocess.run([qlcc, "compile", spec_path, "-o", out, "--quiet"], capture_output=True, text=True)
    report_path = os.path.join(out if p.returncode == 0 else out + ".failed", "report.json")
    report = json.load(open(report_path)) if os.path.exists(report_path) else {}
    return p.returncode, report, p.stderr


def figures(report):
    """(worst settling time, peak limit usage) of the verdict's runs."""
    runs = (report.get("verification") or {}).get("runs") or []
    settling = [float(r["settling_time_s"]) for r in runs if r.get("settling_time_s") is not None]
    usage = [float(r["limit_usage"]) for r in runs if r.get("limit_usage") is not None and r.get("kind", "step") == "step"]
    return (max(settling) if settling else None, max(usage) if usage else None)


def pid_baseline(report):
    for row in report.get("baselines") or []:
        if row.get("name") == "qlcc PID":
            return row
    return None


def fmt(v, digits=4):
    if v is None:
        return "n/a"
    if isinstance(v, str):
        return v
    return ("%%.%dg" % digits) % v


def main(argv):
    if len(argv) < 3:
        print(__doc__)
        return 2
    qlcc, work = argv[1], argv[2]
    markdown = argv[argv.index("--markdown") + 1] if "--markdown" in argv else None
    here = os.path.dirname(os.path.abspath(__file__))
    plants = os.path.join(here, "plants")
    os.makedirs(work, exist_ok=True)
    lines = ["| spec | architecture | verdict | settling (s) | peak limit use | qlcc PID baseline: meets, settling (s) |",
             "| --- | --- | --- | --- | --- | --- |"]
    problems = []
    for file in sorted(f for f in os.listdir(plants) if f.endswith(".json")):
        spec = json.load(open(os.path.join(plants, file)))
        results = {}
        for arch in ARCHITECTURES:
            rc, report, stderr = compile_spec(qlcc, spec, arch, work)
            kind = (report.get("verdict") or {}).get("kind", "spec error" if rc == 2 else "?")
            results[arch] = (rc, kind, report, stderr)
            ts, usage = figures(report)
            pid = pid_baseline(report)
            pid_text = "n/a" if pid is None else "%s, %s" % ("yes" if pid.get("meets_specs") else "no",
                                                              fmt(pid.get("settling_time_s")))
            lines.append("| %s | %s | %s | %s | %s | %s |" % (spec["name"], arch, kind,
                                                             fmt(ts) if kind != "proven_infeasible" else "",
                                                             fmt(usage) if kind != "proven_infeasible" else "",
                                                             pid_text))
            print(lines[-1], flush=True)
        met = [a for a, r in results.items() if r[0] == 0]
        for arch, (rc, kind, report, stderr) in results.items():
            if rc != 0 and met and not any('"%s"' % m in stderr for m in met):
                problems.append("%s: %s is not met, and its failure names none of %s, which meet"
                                % (spec["name"], arch, ", ".join(met)))
        kinds = {r[1] for r in results.values()}
        if "proven_infeasible" in kinds and len(kinds) > 1:
            problems.append("%s: proven infeasible for some architectures only: %s"
                            % (spec["name"], {a: r[1] for a, r in results.items()}))
        if "proven_infeasible" in kinds and met:
            problems.append("%s: proven infeasible, yet %s meets" % (spec["name"], ", ".join(met)))
    if markdown:
        with open(markdown, "w") as f:
            f.write("\n".join(lines) + "\n")
    for p in problems:
        print("PROBLEM: " + p)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
