#!/usr/bin/python3
"""End-to-end tests of `qlcc compile` through the real binary (see
CMakeLists.txt beside this file). Each subcommand is one ctest test:

  golden QLCC SRC CASE SPEC WORK      compile SPEC (path relative to SRC, the
        cwd) into WORK/CASE; the exit code and report.json, report.md and the
        C files must equal tests/compile/golden/CASE/ (QLCC_REBASE=1 rewrites
        them; a mismatch prints a unified diff); report.json validates against
        dsl-spec/report.schema.json; every SVG is well-formed with its labels
        (tests/report/check_report.py); qlc-theory.md beside report.md equals
        dsl-spec/qlc-theory.md (not golden-compared) and every relative link
        of report.md resolves inside the folder, anchors included.
  variant QLCC SRC SPEC WORK GCC      a maglev.json variant: exit 0, meets_specs,
        the peak use of the limits inside 1 - effort_margin, the emitted C
        builds with gcc -std=c99 -Wall -Wextra -Wconversion -Wshadow -pedantic
        -Werror and runs in the codegen harness's driver (tests/codegen/driver.c.in).
  deterministic QLCC SRC SPEC WORK    two compiles from different working
        folders and output paths are byte-identical.
  failed QLCC SRC GOOD BAD WORK       GOOD compiled into DIR, then BAD (a failed
        design) into the same DIR: exit 1, DIR byte-identical to before,
        DIR.failed/ holds the report with the reason at the top and no C.
  stale QLCC SRC SPEC WORK            a DIR.qlcc-tmp-<pid>-<hex> of a dead process is
        removed by the next run, one of a live process is kept.
  usage QLCC SRC SPEC WORK            usage and input errors exit 2 with
        FILE: /pointer: error: message, and write nothing.
  force QLCC SRC SPEC WORK            a design that misses its specs: exit 1,
        no C; with --force the C is emitted and its first line says so.
  killed QLCC SRC OLD NEW WORK        OLD compiled into DIR, then compiles of NEW
        SIGKILLed at spread-out moments: DIR is always exactly OLD's or NEW's
        output, never a mix or missing, and the next run cleans the leftovers.
Each prints "N passed, 0 failed" or "FAIL: ..." and exits 1.
"""
import difflib
import filecmp
import json
import math
import os
import re
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET

HERE = os.path.dirname(os.path.abspath(__file__))
GOLDEN = os.path.join(HERE, "golden")
SOURCE = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(SOURCE, "tests", "report"))
import check_report  # noqa: E402  (the report developer's checks, reused)

STRICT = ["-std=c99", "-Wall", "-Wextra", "-Wconversion", "-Wshadow", "-pedantic", "-Werror"]
passed = 0


def fail(message):
    print("FAIL: " + message)
    sys.exit(1)


def ok(what):
    global passed
    passed += 1
    print("ok: " + what)


def run(cmd, cwd, env=None):
    p = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, env=env, timeout=600)
    return p.returncode, p.stdout, p.stderr


def compile_spec(qlcc, src, spec, out, *extra):
    return run([qlcc, "compile", spec, "-o", out, *extra], cwd=src)


def read(path):
    with open(path, encoding="utf-8") as f:
        return f.read()


def report_of(folder):
    return json.loads(read(os.path.join(folder, "report.json")))


THEORY_PAGE = "qlc-theory.md"
RUNTIME_HEADER = "qlcc_fixed.h"


def compared_files(folder):
    """The files under golden comparison: everything but the SVG plots, the
    theory page, the runtime header and codegen-model.json. The page and the
    runtime header are copies, compared byte for byte with dsl-spec/ and
    runtime/ instead (check_copies), so that editing them does not mean
    rebasing every golden folder; codegen-model.json is what the C was
    rendered from, and the C is its golden form."""
    return sorted(n for n in os.listdir(folder)
                  if not n.endswith(".svg") and n not in (THEORY_PAGE, RUNTIME_HEADER, "codegen-model.json"))


# The Cortex-M4 sizes and the cross compiler's version are the host
# toolchain's, not qlcc's: the golden text holds a placeholder, and the codegen
# tests check the figures against their own build of the emitted C.
HOST_TOOLCHAIN = "(the host toolchain's, compared outside the golden files)"
# Likewise the versions of the numerical libraries qlcc runs on are the
# host's Debian packages (tests/numerics checks which ones are loaded).
HOST_LIBRARIES = "(the host's Debian packages, compared outside the golden files)"


def without_toolchain(name, text):
    if name == "report.json":
        # The numerical libraries' versions are the host's Debian release's.
        text = re.sub(r'("numerical_libraries": \[)[^\]]*(\])', r'\1"%s"\2' % HOST_LIBRARIES, text, flags=re.S)
        # Only the measured target_size block has these keys.
        text = re.sub(r'"compiler": "[^"]*"', '"compiler": "%s"' % HOST_TOOLCHAIN, text)
        return re.sub(r'"(text|data|bss)_bytes": [0-9]+', r'"\1_bytes": "%s"' % HOST_TOOLCHAIN, text)
    if name == "report.md":
        lines = text.split("\n")
        for i, line in enumerate(lines):
            if line.startswith("| Cortex-M4 `.text` / `.data` / `.bss` (bytes) |"):
                lines[i] = "| Cortex-M4 `.text` / `.data` / `.bss` (bytes) | %s |" % HOST_TOOLCHAIN
            elif line.startswith("| Cortex-M4 compiler |"):
                lines[i] = "| Cortex-M4 compiler | %s |" % HOST_TOOLCHAIN
        return "\n".join(lines)
    return text


def check_copies(folder):
    page = os.path.join(folder, THEORY_PAGE)
    if not os.path.isfile(page):
        fail("%s: no %s beside report.md" % (folder, THEORY_PAGE))
    if read(page) != read(os.path.join(SOURCE, "dsl-spec", THEORY_PAGE)):
        fail("%s differs from dsl-spec/%s (rebuild qlcc: the page is embedded)" % (page, THEORY_PAGE))
    ok("%s beside report.md is dsl-spec/%s" % (THEORY_PAGE, THEORY_PAGE))
    header = os.path.join(folder, RUNTIME_HEADER)
    if os.path.isfile(header):
        if read(header) != read(os.path.join(SOURCE, "runtime", RUNTIME_HEADER)):
            fail("%s differs from runtime/%s (rebuild qlcc: the header is embedded)" % (header, RUNTIME_HEADER))
        ok("%s is runtime/%s" % (RUNTIME_HEADER, RUNTIME_HEADER))
    model = os.path.join(folder, "codegen-model.json")
    if os.path.isfile(model):
        json.loads(read(model))  # raises when it is not JSON
        ok("codegen-model.json is JSON")
    # Every relative link of report.md (theory sections, plots) resolves in
    # the folder, anchors by GitHub's heading slugs.
    n = check_report.check_links([folder])
    ok("%d links of report.md resolve inside %s" % (n, os.path.basename(folder)))


def check_schema(folder):
    import jsonschema
    schema = json.loads(read(os.path.join(SOURCE, "dsl-spec", "report.schema.json")))
    errors = list(jsonschema.Draft202012Validator(schema).iter_errors(report_of(folder)))
    for e in errors[:20]:
        print("  /%s: %s" % ("/".join(map(str, e.path)), e.message[:300]))
    if errors:
        fail("%s/report.json does not match dsl-spec/report.schema.json" % folder)
    ok("report.json validates against the schema")


def svg_labels(report):
    """Axis labels each plot must carry (compiler/report/report_plots.cc), in
    the spec's plant.units, or the defaults of report/plot_data.h when it
    declares none."""
    lo, hi = report["spec"]["saturation"]["min"], report["spec"]["saturation"]["max"]
    fmt = lambda v: ("%.5g" % v)
    units = report["plant"]["units"]
    y_unit, u_unit = units["output"] or "output units", units["input"] or "input units"
    after_u = " " + units["input"] if units["input"] else ""  # a limit's value in a legend
    per_u = "1/(%s)" % u_unit if any(c in u_unit for c in "/.^ ") else "1/" + u_unit
    return {
        "step_response.svg": ["time t (s)", "output y (%s)" % y_unit],
        "control_effort.svg": ["time t (s)", "actuator input (%s)" % u_unit,
                               "umax = " + fmt(hi) + after_u, "umin = " + fmt(lo) + after_u],
        "load_step_response.svg": ["time after the load step (s)", "y - level (%s)" % y_unit],
        "load_step_effort.svg": ["time after the load step (s)", "actuator input (%s)" % u_unit],
        "u_histogram.svg": ["controller output u (%s)" % u_unit, "probability density (%s)" % per_u],
        "random_u_histogram.svg": ["controller output u (%s)" % u_unit, "probability density (%s)" % per_u,
                                   "simulated (histogram)"],
        "loop_bode_magnitude.svg": ["frequency \u03c9 (rad/s)", "magnitude (dB)", "0 dB"],
        "loop_bode_phase.svg": ["frequency \u03c9 (rad/s)", "phase (deg)"],
        "nyquist.svg": ["Re L", "Im L", "critical point -1"],
        "comparison_response.svg": ["time t (s)", "output y (%s)" % y_unit, "y, qlcc design"],
        "comparison_effort.svg": ["time t (s)", "controller output u (%s)" % u_unit, "u, qlcc design",
                                  "umax = " + fmt(hi) + after_u, "umin = " + fmt(lo) + after_u],
        "s_root_locus.svg": locus_labels(report, fmt),
        "tracking_error_locus.svg": tracking_error_labels(report, fmt, y_unit),
    }


def root_locus_of(report):
    return ((report.get("quasilinear") or {}).get("root_locus")) or {}


def locus_labels(report, fmt):
    """The S-root locus of a tf design (compiler/cli/tf_locus_plots.h): the
    series in the legend, by what report.json says is on the plot."""
    rl = root_locus_of(report)
    labels = ["Re(s) (rad/s)", "Im(s) (rad/s)", "classical root locus", "S-root locus", "open-loop poles"]
    region = rl.get("admissible_region")
    if region:
        labels.append("admissible region (Re s \u2264 %s, \u03b6 \u2265 %s)"
                      % (fmt(region["max_real_part"]), fmt(region["min_damping"])))
    if rl.get("termination_points"):
        labels.append("termination (Ke*)")
    if rl.get("truncation_points"):
        labels.append("truncation (I0 = 0.4)")
    return labels


def tracking_error_labels(report, fmt, y_unit):
    te = root_locus_of(report).get("tracking_error_locus")
    labels = ["controller gain K on GC (dimensionless)", "mean tracking error \u03bce (%s)" % y_unit]
    if te:
        labels.append("\u03bce(K) at \u03bcr = %s, \u03c3r = %s" % (fmt(te["reference_mean"]), fmt(te["reference_sigma"])))
        if "permissible_error" in te:
            labels.append("|\u03bce| = %s (steady-state spec)" % fmt(te["permissible_error"]))
    return labels


# Series colours (compiler/report/svg_plot.cc, used by report_plots.cc).
S_LOCUS, CLASSICAL, REGION = "#1F77B4", "#7F7F7F", "#17BECF"


def check_loci(folder):
    """A tf design's loci: the S-locus, the classical locus and the
    admissible region drawn (by their colours)."""
    report = report_of(folder)
    plots = [p["file"] for p in report["plots"]]
    # Every tf design that got as far as the S-root locus (also a failed one:
    # the locus is what explains it) draws both loci.
    if report["spec"]["controller"].get("architecture") == "tf" and "admissible_region" in root_locus_of(report):
        for name in ("s_root_locus.svg", "tracking_error_locus.svg"):
            if name not in plots:
                fail("a tf design without %s (plots %s)" % (name, plots))
    if "s_root_locus.svg" not in plots:
        return
    strokes = check_report.stroke_colors(os.path.join(folder, "s_root_locus.svg"))
    for color, what in ((S_LOCUS, "S-root locus"), (CLASSICAL, "classical root locus"), (REGION, "admissible region")):
        if color not in strokes:
            fail("s_root_locus.svg: no %s polyline (colour %s) among %s" % (what, color, sorted(strokes)))
    ok("s_root_locus.svg draws the S-locus, the classical locus and the admissible region")
    if "tracking_error_locus.svg" in plots and S_LOCUS not in check_report.stroke_colors(
            os.path.join(folder, "tracking_error_locus.svg")):
        fail("tracking_error_locus.svg: no mu_e(K) polyline")


def check_rendered_labels(folder, rsvg):
    """Every plot renders to PNG with every label inside the picture
    (check_report.check_png): the legends and ticks depend on the compile's
    data and units."""
    if not rsvg:
        return
    n = check_report.check_png(rsvg, folder, [p["file"] for p in report_of(folder)["plots"]])
    ok("%d plots rendered to PNG, their labels inside the picture" % n)


def check_svgs(folder):
    report = report_of(folder)
    plots = [p["file"] for p in report["plots"]]
    on_disk = sorted(n for n in os.listdir(folder) if n.endswith(".svg"))
    if sorted(plots) != on_disk:
        fail("plots listed %s, on disk %s" % (plots, on_disk))
    if not plots and report["verdict"]["meets_specs"]:
        fail("a verified design has no plot")
    labels = svg_labels(report)
    check_report.LABELS = {p: labels.get(p, []) for p in plots}
    for p in plots:  # parse first: check_svg's own message is terse
        ET.parse(os.path.join(folder, p))
    check_report.check_svg(folder)
    ok("%d SVG plots well-formed, with their labels" % len(plots))


def golden(qlcc, src, case, spec, work):
    out = os.path.join(work, case)
    shutil.rmtree(out, ignore_errors=True)
    shutil.rmtree(out + ".failed", ignore_errors=True)
    code, stdout, stderr = compile_spec(qlcc, src, spec, out, "--quiet")
    if code == 3 or code == 2:
        fail("qlcc compile %s exited %d:\n%s" % (spec, code, stderr))
    written = out if code == 0 or os.path.isdir(out) else out + ".failed"
    if not os.path.isdir(written):
        fail("no output folder after exit %d:\n%s" % (code, stderr))
    expected_dir = os.path.join(GOLDEN, case)
    actual = {"exit": "%d\n" % code}
    for name in compared_files(written):
        actual[name] = without_toolchain(name, read(os.path.join(written, name)))
    if os.environ.get("QLCC_REBASE") == "1":
        shutil.rmtree(expected_dir, ignore_errors=True)
        os.makedirs(expected_dir)
        for name, text in actual.items():
            with open(os.path.join(expected_dir, name), "w", encoding="utf-8") as f:
                f.write(text)
        print("rebased %s (%d files)" % (expected_dir, len(actual)))
    if not os.path.isdir(expected_dir):
        fail("no golden folder %s: run with QLCC_REBASE=1 to create it" % expected_dir)
    expected_names = sorted(os.listdir(expected_dir))
    if expected_names != sorted(actual):
        fail("files differ: expected %s, got %s (QLCC_REBASE=1 rebases)" % (expected_names, sorted(actual)))
    mismatched = []
    for name in expected_names:
        want = read(os.path.join(expected_dir, name))
        if want != actual[name]:
            diff = difflib.unified_diff(want.splitlines(True), actual[name].splitlines(True),
                                        "golden/%s/%s" % (case, name), "actual/%s" % name, n=2)
            sys.stdout.writelines(list(diff)[:200])
            mismatched.append(name)
    if mismatched:
        fail("%s differ from the golden files (QLCC_REBASE=1 rebases them): %s" % (case, mismatched))
    ok("%s: exit %d and %d files equal the golden ones" % (case, code, len(expected_names)))
    check_schema(written)
    check_svgs(written)
    check_loci(written)
    check_rendered_labels(written, shutil.which("rsvg-convert"))
    check_copies(written)
    # The report must not carry a machine path or the output folder's name.
    text = actual["report.json"] + actual["report.md"]
    for leak in (os.path.abspath(src), os.path.abspath(work), out):
        if leak in text:
            fail("the report contains the path %s" % leak)
    ok("no machine path in the report")


def build_and_run_c(folder, prefix, numeric, gcc):
    """The emitted C through the codegen harness's driver (tests/codegen/driver.c.in):
    a strict C99 build of <prefix>.c, then a replay of a short input sequence."""
    src = os.path.join(folder, prefix + ".c")
    build = os.path.join(folder, "build-c")
    shutil.rmtree(build, ignore_errors=True)
    os.makedirs(build)
    code, out, err = run([gcc, *STRICT, "-O2", "-c", src, "-o", os.path.join(build, prefix + ".o")], cwd=folder)
    if code != 0:
        fail("%s does not build with gcc %s:\n%s%s" % (src, " ".join(STRICT), out, err))
    ok("%s builds with gcc %s" % (prefix + ".c", " ".join(STRICT)))
    fixed = numeric in ("q15", "q31")
    ctype = {"float32": "float", "float64": "double", "q15": "int16_t", "q31": "int32_t"}[numeric]
    # Inputs: the loop at rest at y = 0, then r steps to 1 (raw integers for fixed point).
    model = json.loads(read(os.path.join(folder, "codegen-model.json")))
    rows = ["  {1, 0, 0},"] + ["  {0, %s, 0}," % ("1" if not fixed else "1000") for _ in range(99)]
    with open(os.path.join(build, "inputs.h"), "w") as f:
        f.write("#include <stdint.h>\nstatic const int kCount = 100;\nstatic const %s kInputs[100][3] = {\n%s\n};\n"
                % (ctype, "\n".join(rows)))
    driver = read(os.path.join(SOURCE, "tests", "codegen", "driver.c.in"))
    driver = driver.replace("@PREFIX@", prefix).replace("@TYPE@", ctype).replace(
        "@PRINT@", 'printf("%ld\\n", (long)u)' if fixed else "print_value((double)u)")
    with open(os.path.join(build, "driver.c"), "w") as f:
        f.write(driver)
    exe = os.path.join(build, "driver")
    code, out, err = run([gcc, *STRICT, "-O2", "-I", folder, "-I", build, os.path.join(build, "driver.c"), src,
                          "-o", exe], cwd=build)
    if code != 0:
        fail("the harness driver does not build against %s:\n%s%s" % (prefix, out, err))
    code, out, err = run([exe], cwd=build)
    lines = out.split()
    if code != 0 or len(lines) != 101 or lines[-1] != "end":
        fail("the driver of %s ran badly (exit %d, %d lines)" % (prefix, code, len(lines)))
    if len(set(lines[:-1])) < 2:
        fail("the controller %s does not react to the reference step" % prefix)
    ok("%s runs in the harness driver (100 steps, reacts to r) [%s]" % (prefix, model.get("numeric")))


def variant(out, src, spec, gcc):
    """A variant of the maglev example as compiled once per run into the
    folder `out` (the fixture of tests/codegen/example_fixture.cc)."""
    if not os.path.isfile(os.path.join(out, "report.json")):
        fail("no compile of %s in %s (fixture maglev_variants)" % (spec, out))
    r = report_of(out)
    v = r["verification"]
    if v["meets_specs"] is not True or r["verdict"]["meets_specs"] is not True:
        fail("report says meets_specs %s" % v["meets_specs"])
    margin = r["spec"]["controller"]["effort_margin"]
    usage = v["effort"]["peak_limit_usage"]
    # The same figure from the runs themselves (limit usage of each declared
    # step; the transition between the extremes may saturate).
    runs_usage = max(run["limit_usage"] for run in v["runs"] if run["kind"] == "step")
    kinds = [run["kind"] for run in v["runs"]]
    if kinds.count("step") < 4 or kinds.count("transition") != 1 or v["arithmetic"] != r["codegen"]["numeric"]:
        fail("the verification is not of the step ladder and the transition in the emitted arithmetic: %s, %s"
             % (kinds, v["arithmetic"]))
    if abs(usage - runs_usage) > 1e-12 or not (0 < usage <= 1 - margin):
        fail("peak limit usage %s (runs: %s) not inside 1 - effort_margin = %s" % (usage, runs_usage, 1 - margin))
    if v["saturated_fraction"] != 0:
        fail("the inactive design saturates: %s" % v["saturated_fraction"])
    ok("meets_specs true, peak use of the limits %.4f <= 1 - %.2f" % (usage, margin))
    spec_json = json.loads(read(os.path.join(src, spec)))
    numeric, prefix = spec_json["implementation"]["numeric"], spec_json["implementation"]["prefix"]
    if r["codegen"]["numeric"] != numeric or r["design"]["architecture"] != spec_json["controller"]["architecture"]:
        fail("report codegen/design do not match the spec")
    expected = {prefix + ".h", prefix + ".c", "CMakeLists.txt", "README.md", "codegen-model.json"}
    if numeric in ("q15", "q31"):
        expected.add("qlcc_fixed.h")
    if "nonlinear" not in spec_json["plant"] and not spec_json["implementation"].get("computation_delay"):
        expected.add(prefix + "_sil.c")  # software in the loop: linear plants, no computation delay
    listed = {f["name"] for f in r["codegen"]["files"]}
    if listed != expected or not expected <= set(os.listdir(out)):
        fail("codegen files %s, expected %s" % (sorted(listed), sorted(expected)))
    ok("the C files are listed and written")
    build_and_run_c(out, prefix, numeric, gcc)
    check_schema(out)


def sanitize(qlcc, src, spec, work, gcc):
    """One compile through the binary, checked as a variant is: the pass of
    the sanitizer build runs one per architecture and numeric type."""
    out = os.path.join(work, os.path.splitext(os.path.basename(spec))[0])
    shutil.rmtree(out, ignore_errors=True)
    code, stdout, stderr = compile_spec(qlcc, src, spec, out, "--quiet")
    if code != 0:
        fail("qlcc compile %s exited %d (expected 0):\n%s" % (spec, code, stderr))
    if stdout:
        fail("--quiet printed on stdout: %r" % stdout[:200])
    ok("%s compiles (exit 0)" % spec)
    variant(out, src, spec, gcc)


def deterministic(qlcc, src, spec, work):
    first, second = os.path.join(work, "first"), os.path.join(work, "elsewhere", "second")
    for d in (first, second):
        shutil.rmtree(d, ignore_errors=True)
    code1, _, err1 = compile_spec(qlcc, src, spec, first, "-q")
    # From another working folder, with the spec given by an absolute path.
    os.makedirs(os.path.join(work, "elsewhere"), exist_ok=True)
    code2, _, err2 = run([qlcc, "compile", os.path.join(src, spec), "-o", "second", "-q"],
                         cwd=os.path.join(work, "elsewhere"))
    if code1 != 0 or code2 != 0:
        fail("exit %d / %d:\n%s%s" % (code1, code2, err1, err2))
    cmp = filecmp.dircmp(first, second)
    if cmp.left_only or cmp.right_only:
        fail("different file sets: %s / %s" % (cmp.left_only, cmp.right_only))
    different = [n for n in sorted(os.listdir(first))
                 if read(os.path.join(first, n)) != read(os.path.join(second, n))]
    if different:
        fail("not byte-identical: %s" % different)
    ok("two compiles are byte-identical (%d files)" % len(os.listdir(first)))


def snapshot(folder):
    return {n: open(os.path.join(folder, n), "rb").read() for n in sorted(os.listdir(folder))}


def failed(qlcc, src, good, bad, work):
    out = os.path.join(work, "out")
    shutil.rmtree(out, ignore_errors=True)
    shutil.rmtree(out + ".failed", ignore_errors=True)
    code, _, err = compile_spec(qlcc, src, good, out, "-q")
    if code != 0:
        fail("the good spec exited %d:\n%s" % (code, err))
    before = snapshot(out)
    inode = os.stat(out).st_ino
    code, stdout, err = compile_spec(qlcc, src, bad, out)
    if code != 1:
        fail("the failed design exited %d (expected 1):\n%s" % (code, err))
    if snapshot(out) != before or os.stat(out).st_ino != inode:
        fail("the earlier good output was touched")
    ok("exit 1, the earlier good %s is untouched" % out)
    fdir = out + ".failed"
    if not os.path.isdir(fdir):
        fail("no %s" % fdir)
    names = os.listdir(fdir)
    if any(n.endswith((".c", ".h")) for n in names):
        fail("C written for a failed design: %s" % names)
    md = read(os.path.join(fdir, "report.md")).splitlines()
    top = "\n".join(md[:8])
    if "**Failed**" not in top and "No controller exists" not in top:
        fail("report.md does not start with the reason:\n%s" % top)
    r = report_of(fdir)
    if r["verdict"]["failure"] is None or r["verdict"]["code_emitted"] is not False:
        fail("report.json verdict: %s" % r["verdict"])
    if fdir not in err and os.path.basename(fdir) not in err:
        fail("stderr does not say where the report is:\n%s" % err)
    ok("%s has the report, reason at the top (%s), no C" % (fdir, r["verdict"]["failure"]["stage"]))
    check_schema(fdir)
    check_copies(fdir)
    # A failure again replaces DIR.failed (atomically) and still leaves DIR alone.
    code, _, _ = compile_spec(qlcc, src, bad, out, "-q")
    if code != 1 or snapshot(out) != before:
        fail("second failed run: exit %d, DIR touched" % code)
    # A later success removes the outdated DIR.failed.
    code, _, _ = compile_spec(qlcc, src, good, out, "-q")
    if code != 0 or os.path.exists(fdir):
        fail("a success after a failure: exit %d, %s still there" % (code, fdir))
    ok("a later success replaces DIR and removes the outdated DIR.failed")


def dead_pid():
    p = subprocess.Popen(["true"])
    p.wait()
    return p.pid  # reaped: no such process (pids are not reused this fast)


def stale(qlcc, src, spec, work):
    out = os.path.join(work, "out")
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    # Temporaries as qlcc names them (pid, 16 random hex digits) and owns
    # them (a manifest listing every file in the folder).
    dead = "%s.qlcc-tmp-%d-%016x" % (out, dead_pid(), 0x1234)
    live = "%s.qlcc-tmp-%d-%016x" % (out, os.getpid(), 0x1234)
    for d in (dead, live):
        os.makedirs(d)
        with open(os.path.join(d, "report.json"), "w") as f:
            f.write("{}")
        with open(os.path.join(d, ".qlcc-output"), "w") as f:
            f.write("qlcc output folder 1\n.qlcc-output\nreport.json\n")
    code, _, err = compile_spec(qlcc, src, spec, out, "-q")
    if code != 0:
        fail("exit %d:\n%s" % (code, err))
    if os.path.exists(dead):
        fail("the stale %s of a dead process was not removed" % dead)
    if not os.path.exists(live):
        fail("%s of a live process was removed" % live)
    leftovers = [n for n in os.listdir(work) if ".qlcc-tmp-" in n and n != os.path.basename(live)]
    if leftovers:
        fail("temporary folders left behind: %s" % leftovers)
    ok("a dead run's temporary folder is cleaned, a live one's kept, none left by this run")


def usage(qlcc, src, spec, work):
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    out = os.path.join(work, "out")
    cases = [
        ([qlcc, "compile"], "no spec given"),
        ([qlcc, "compile", spec], "no output folder"),
        ([qlcc, "compile", spec, "-o"], "needs a folder"),
        ([qlcc, "compile", spec, "-o", out, "--frobnicate"], "unknown option"),
        ([qlcc, "compile", "no/such/spec.json", "-o", out], "no/such/spec.json: error: cannot read the spec"),
    ]
    for cmd, message in cases:
        code, stdout, err = run(cmd, cwd=src)
        if code != 2 or message not in err:
            fail("%s: exit %d, stderr %r (expected 2 and %r)" % (" ".join(cmd[1:]), code, err, message))
    ok("usage errors exit 2 and say what to do")
    # An invalid spec: FILE: /pointer: error: message, exit 2, nothing written.
    bad = os.path.join(work, "bad.json")
    spec_json = json.loads(read(os.path.join(src, spec)))
    spec_json["actuator"] = {"saturation": {"min": 1.0, "max": 10.8}}
    del spec_json["implementation"]["prefix"]
    spec_json["implementation"]["prefix"] = "1bad"
    with open(bad, "w") as f:
        json.dump(spec_json, f)
    code, _, err = run([qlcc, "compile", bad, "-o", out], cwd=src)
    if code != 2 or not re.search(r"^%s: /actuator/saturation/min: error: " % re.escape(bad), err, re.M):
        fail("invalid spec: exit %d, stderr:\n%s" % (code, err))
    if os.path.exists(out) or os.path.exists(out + ".failed"):
        fail("an invalid spec wrote output")
    ok("an invalid spec exits 2 with FILE: /pointer: error: message and writes nothing")
    # A folder qlcc did not write is never replaced.
    mine = os.path.join(work, "mine")
    os.makedirs(mine)
    with open(os.path.join(mine, "thesis.tex"), "w") as f:
        f.write("precious")
    code, _, err = run([qlcc, "compile", spec, "-o", mine], cwd=src)
    if code != 2 or "will not write" not in err or read(os.path.join(mine, "thesis.tex")) != "precious":
        fail("a foreign folder: exit %d, stderr %s" % (code, err))
    ok("a folder without report.json is refused (exit 2) and untouched")
    code, stdout, _ = run([qlcc, "compile", "--help"], cwd=src)
    if code != 0 or "qlcc compile examples/maglev/maglev.json -o out/maglev" not in stdout:
        fail("compile --help has no example")
    ok("qlcc compile --help shows an example")


def force(qlcc, src, spec, work):
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    # The maglev asked to settle in 5 ms: existence holds (the steps are
    # trackable), but no design inside the limits is that fast.
    spec_json = json.loads(read(os.path.join(src, spec)))
    spec_json["specs"]["settling_time_s"] = 0.005
    spec_json["name"] = "maglev-too-fast"
    fast = os.path.join(work, "maglev-too-fast.json")
    with open(fast, "w") as f:
        json.dump(spec_json, f, indent=2)
    out = os.path.join(work, "out")
    code, _, err = run([qlcc, "compile", fast, "-o", out, "-q"], cwd=src)
    if code != 1 or os.path.exists(out) or not os.path.isdir(out + ".failed"):
        fail("a design missing its specs: exit %d, DIR exists %s:\n%s" % (code, os.path.exists(out), err))
    r = report_of(out + ".failed")
    if r["verdict"]["failure"]["stage"] not in ("design", "verification") or r["verdict"]["exists"] is not True:
        fail("verdict %s" % r["verdict"])
    ok("a design that misses its specs writes only %s.failed (stage %s)" % (out, r["verdict"]["failure"]["stage"]))
    code, _, err = run([qlcc, "compile", fast, "-o", out, "--force", "-q"], cwd=src)
    if r["verdict"]["failure"]["stage"] == "design" and code == 1 and not os.path.exists(out):
        ok("--force: no controller was produced at all, so there is nothing to emit")
        return
    prefix = spec_json["implementation"]["prefix"]
    if code != 1 or not os.path.exists(os.path.join(out, prefix + ".c")):
        fail("--force: exit %d, files %s:\n%s" % (code, os.listdir(out) if os.path.exists(out) else None, err))
    for name in (prefix + ".c", prefix + ".h"):
        first = read(os.path.join(out, name)).splitlines()[0]
        if "FORCED" not in first.upper() and "FAIL" not in first.upper():
            fail("%s first line does not say the design failed: %r" % (name, first))
    r = report_of(out)
    if r["verdict"]["forced"] is not True or r["codegen"]["forced"] is not True:
        fail("report does not say forced")
    ok("--force emits C whose first line says the design failed; exit 1")


def load_steps(qlcc, src, spec, work):
    """The load steps of SPEC enter the verdict: met as given, each at rest and
    at both extreme levels; a peak bound no servo reaches fails verification
    naming peak_deviation; a load beyond the actuator's authority has no
    controller (existence, at the load's field); a load whose steady effort
    leaves the margin has no design under the inactive intent, even with no
    bound on the response. The random runs (sensor noise and random load) at
    the same levels meet specs.noise and specs.disturbance.sigma_y as the
    quasilinear prediction says; a sigma_u bound no design reaches fails
    naming sigma_u."""
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    base = json.loads(read(os.path.join(src, spec)))
    loads = [d["step"] for d in base["disturbance"] if "step" in d]
    step = base["reference"]["step"]
    levels = [0.0, step["max"], step.get("min", -step["max"])]

    out = os.path.join(work, "met")
    code, _, err = compile_spec(qlcc, src, spec, out, "-q")
    if code != 0:
        fail("%s: exit %d:\n%s" % (spec, code, err))
    r = report_of(out)
    runs = r["verification"]["load_steps"]
    expected = [(l["size"], level) for l in loads for level in levels]
    if [(x["size"], x["level"]) for x in runs] != expected:
        fail("load step runs %s, expected %s" % ([(x["size"], x["level"]) for x in runs], expected))
    bounds = {k: v for k, v in base["specs"]["disturbance"].items() if k in ("peak_deviation", "recovery_time_s")}
    for x in runs:
        for c in x["checks"]:
            if c["metric"] in bounds and (x[c["metric"]] <= bounds[c["metric"]]) != c["met"]:
                fail("load step %s: check %s" % (x, c))
        if not x["meets_specs"] or not set(bounds) <= {c["metric"] for c in x["checks"]}:
            fail("load step run %s" % x)
    md = read(os.path.join(out, "report.md"))
    if "## Disturbance rejection" not in md or "![Load step response" not in md \
            or not os.path.exists(os.path.join(out, "load_step_response.svg")):
        fail("report.md has no load step section or plot")
    ok("%d load step runs (%d loads at levels %s) meet specs.disturbance, in report.json and report.md"
       % (len(runs), len(loads), levels))

    # The sensor noise and the random load together, one run per level,
    # checked against specs.noise.sigma_u and specs.disturbance.sigma_y.
    randoms = r["verification"]["random_runs"]
    if [x["level"] for x in randoms] != levels:
        fail("random runs at %s, expected %s" % ([x["level"] for x in randoms], levels))
    limits = {"sigma_u": base["specs"]["noise"]["sigma_u"], "sigma_y": base["specs"]["disturbance"]["sigma_y"]}
    predicted = r["verification"]["random_inputs"]["predicted"]
    if [p["level"] for p in predicted] != levels:
        fail("predictions at %s, expected %s" % ([p["level"] for p in predicted], levels))
    for x, p in zip(randoms, predicted):
        checks = {c["metric"]: c for c in x["checks"]}
        if set(checks) != set(limits) or not x["meets_specs"]:
            fail("random run %s" % x)
        for key, limit in limits.items():
            if checks[key]["limit"] != limit or checks[key]["met"] != (x[key]["value"] <= limit):
                fail("random run at %s: check %s" % (x["level"], checks[key]))
            # White sensor noise through the servo's gains keeps u close to
            # Gaussian, where stochastic linearization is accurate
            # (qlc-theory.md section 9): the prediction within 3 % plus the
            # run's own 95 % half-width.
            if abs(p["principal"][key] - x[key]["value"]) > x[key]["half_width_95"] + 0.03 * x[key]["value"]:
                fail("random run at %s: %s predicted %s, simulated %s" % (x["level"], key, p["principal"][key], x[key]))
    if "## Noise" not in md or "| level (mm) | N predicted |" not in md:
        fail("report.md has no noise section")
    ok("%d random runs (sensor noise and random load) meet specs.noise and sigma_y, as predicted"
       % len(randoms))

    # The comparison under the step and the random load together: the design
    # and every baseline row, in that order. The design keeps the rms of
    # y - r inside the sigma_y bound (its random run at the level says so,
    # and the step's transient is over in the window); its sigma_u is that
    # of the random run at the step's level within the statistics'
    # tolerance (the same loop, another stretch of the same inputs).
    comp = r["comparison"]
    names = [x["name"] for x in comp["rows"]]
    if names != ["qlcc design"] + [b["name"] for b in r["baselines"]]:
        fail("comparison rows %s, baselines %s" % (names, [b["name"] for b in r["baselines"]]))
    design = comp["rows"][0]
    at_step = next((x for x in randoms if x["level"] == comp["scenario"]["step"]), None)
    if at_step is None:
        fail("comparison: no random run at the step's level %s" % comp["scenario"]["step"])
    if not design["stable"] or design["deviation_rms"] > limits["sigma_y"]:
        fail("comparison: the design's row %s" % design)
    if abs(design["sigma_u"] - at_step["sigma_u"]["value"]) > 0.1 * at_step["sigma_u"]["value"]:
        fail("comparison: the design's sigma_u %s against its random run's %s" % (design["sigma_u"], at_step["sigma_u"]))
    if "### The step and the random load together" not in md or "comparison_response.svg" not in md:
        fail("report.md has no comparison under the random load")
    ok("the comparison under the step and the random load: %d rows, the design's rms %.3g, sigma_u %.3g"
       % (len(names), design["deviation_rms"], design["sigma_u"]))

    def variant(name, edit):
        j = json.loads(json.dumps(base))
        j["name"] = name
        edit(j)
        path = os.path.join(work, name + ".json")
        with open(path, "w") as f:
            json.dump(j, f, indent=2)
        o = os.path.join(work, name)
        code, _, err = compile_spec(qlcc, src, path, o, "-q")
        if code != 1 or os.path.exists(o) or not os.path.isdir(o + ".failed"):
            fail("%s: exit %d, DIR exists %s:\n%s" % (name, code, os.path.exists(o), err))
        return report_of(o + ".failed"), err

    # The servo's fastest admissible speed leaves a peak deviation of 0.07 mm.
    def tight_peak(j):
        # Without the noise bounds, so that the message's visible part names the peak.
        j["specs"]["disturbance"] = {"peak_deviation": 0.05, "recovery_time_s": 0.1}
        del j["specs"]["noise"]
    r, err = variant("tight-peak", tight_peak)
    failure = r["verdict"]["failure"]
    if failure["stage"] not in ("design", "verification") or r["verdict"]["exists"] is not True \
            or "peak_deviation" not in failure["message"] or "peak_deviation" not in err:
        fail("tight peak: %s" % failure)
    ok("a peak deviation no design reaches: qlcc found no design, naming peak_deviation")

    # The servo that meets the step specs passes at least 0.2 V rms of the
    # 0.02 mm sensor noise to u.
    r, err = variant("noisy-sensor", lambda j: j["specs"]["noise"].update(sigma_u=0.1))
    failure = r["verdict"]["failure"]
    if failure["stage"] not in ("design", "verification") or r["verdict"]["exists"] is not True \
            or "sigma_u" not in failure["message"] or "noise.sigma" not in failure["hint"]:
        fail("noisy sensor: %s" % failure)
    ok("a sigma_u bound no design reaches: qlcc found no design, naming sigma_u and the sensor noise")

    # +1.5 V of load needs -1.5 V at rest, and the driver's floor is 1.2 V below the rest input.
    r, err = variant("beyond-authority", lambda j: j["disturbance"][0]["step"].update(size=1.5))
    failure = r["verdict"]["failure"]
    if failure["stage"] != "existence" or r["verdict"]["exists"] is not False \
            or failure["pointer"] != "/disturbance/0/step/size" or "/disturbance/0/step/size: error" not in err:
        fail("beyond the authority: %s" % failure)
    ok("a load beyond the actuator's authority: no controller exists, at /disturbance/0/step/size")

    # +1 V at y = -2 mm needs -1.12 V of the -1.2 V side: 93 %, beyond the 10 % margin.
    def effort(j):
        j["disturbance"][0]["step"]["size"] = 1.0
        del j["specs"]["disturbance"]
    r, err = variant("load-effort", effort)
    failure = r["verdict"]["failure"]
    if failure["stage"] != "design" or failure["pointer"] != "/disturbance/0/step/size" \
            or "effort_margin" not in failure["message"] or r["verdict"]["exists"] is not True:
        fail("load effort: %s" % failure)
    ok("a load whose steady effort leaves the margin: no design under the inactive intent, at the load's size")


def operating_range(qlcc, src, spec, work):
    """plant.uncertainty.operating_point on the nonlinear maglev: every
    corner and sample of the gap range has its equilibrium (the closed form
    i = h sqrt(m g / kL), v = R i), its extreme steps from rest there in the
    verification, each met; the servo, whose speed that meets the step specs
    at one end of the range misses them at the other, fails naming a run from
    rest at a point of the range."""
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    base = json.loads(read(os.path.join(src, spec)))
    nl = base["plant"]["nonlinear"]
    p = nl["parameters"]
    name, (lo, hi) = next(iter(base["plant"]["uncertainty"]["operating_point"].items()))
    h0 = nl["operating_point"][name]
    out = os.path.join(work, "met")
    code, _, err = compile_spec(qlcc, src, spec, out, "-q")
    if code != 0:
        fail("%s: exit %d:\n%s" % (spec, code, err))
    r = report_of(out)
    rng = r["verification"]["operating_range"]
    points = rng["points"]
    if [x["kind"] for x in points] != ["corner", "corner", "sample", "sample", "sample"] \
            or [points[0]["value"], points[1]["value"]] != [lo, hi]:
        fail("operating range points %s" % points)
    steps = [base["reference"]["step"]["max"], base["reference"]["step"].get("min", -base["reference"]["step"]["max"])]
    for x in points:
        h = x["value"]
        if not lo <= h <= hi:
            fail("point %s outside [%s, %s]" % (h, lo, hi))
        # The equilibrium in closed form (w = 0, kL (i/h)^2 = m g, v = R i).
        v = p["R"] * h * math.sqrt(p["m"] * p["g"] / p["kL"])
        level = nl["output_scale"] * (h - h0)
        if abs(x["rest_input"] - v) > 1e-9 * v or abs(x["level"] - level) > 1e-9 * max(1.0, abs(level)):
            fail("point %s: rest input %s, level %s; the closed form gives %s, %s"
                 % (h, x["rest_input"], x["level"], v, level))
        runs = [run for run in r["verification"]["runs"] if run["kind"] == "step" and run["from"] == x["level"]]
        if sorted(run["step"] for run in runs) != sorted(steps) or not all(run["meets_specs"] for run in runs) \
                or not x["meets_specs"]:
            fail("point %s: runs %s" % (h, [(run["step"], run["meets_specs"]) for run in runs]))
    worst = rng["worst_point"]
    ratios = [x["tightest_check"]["ratio"] for x in points]
    if worst["value"] != points[ratios.index(max(ratios))]["value"]:
        fail("worst point %s, the largest tightest-check ratio is at %s" % (worst, points[ratios.index(max(ratios))]))
    md = read(os.path.join(out, "report.md"))
    if "| h | point | level y (mm) | rest input (V) |" not in md or "from rest at" not in md \
            or "Worst point: h = " not in md:
        fail("report.md has no operating range table or runs from rest at its points")
    ok("%d points of %s in [%s, %s]: equilibria as the closed form, extreme steps from rest at each met"
       % (len(points), name, lo, hi))

    j = json.loads(json.dumps(base))
    j["name"] = "gap-range-servo"
    j["controller"] = {"architecture": "servo"}
    path = os.path.join(work, "servo.json")
    with open(path, "w") as f:
        json.dump(j, f, indent=2)
    o = os.path.join(work, "servo")
    code, _, err = compile_spec(qlcc, src, path, o, "-q")
    if code != 1 or os.path.exists(o):
        fail("servo over the gap range: exit %d:\n%s" % (code, err))
    failure = report_of(o + ".failed")["verdict"]["failure"]
    if "from rest at" not in failure["message"]:
        fail("servo over the gap range: %s" % failure)
    ok("the servo over the gap range: qlcc found no design, naming a run from rest at a point of the range")


def killed(qlcc, src, old, new, work):
    import signal
    import time
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    out, ref = os.path.join(work, "out"), os.path.join(work, "new-reference")
    start = time.monotonic()
    code, _, err = compile_spec(qlcc, src, new, ref, "-q")
    duration = time.monotonic() - start
    if code != 0:
        fail("NEW exited %d:\n%s" % (code, err))
    code, _, err = compile_spec(qlcc, src, old, out, "-q")
    if code != 0:
        fail("OLD exited %d:\n%s" % (code, err))
    old_snapshot, new_snapshot = snapshot(out), snapshot(ref)
    if old_snapshot == new_snapshot:
        fail("OLD and NEW give the same output: the test could not tell them apart")
    seen = set()
    for fraction in (0.1, 0.5, 0.85, 0.95, 1.0, 1.05):
        p = subprocess.Popen([qlcc, "compile", new, "-o", out, "-q"], cwd=src,
                             stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        time.sleep(duration * fraction)
        p.send_signal(signal.SIGKILL)
        p.wait()
        state = snapshot(out)
        if state == old_snapshot:
            seen.add("old")
        elif state == new_snapshot:
            seen.add("new")
        else:
            fail("after SIGKILL at %.0f %% of the run, %s is neither output: %s" % (100 * fraction, out, sorted(state)))
        # Put OLD back for the next round (after the cleaning a later run does).
        code, _, err = compile_spec(qlcc, src, old, out, "-q")
        if code != 0 or snapshot(out) != old_snapshot:
            fail("the run after a kill exited %d:\n%s" % (code, err))
        leftovers = [n for n in os.listdir(work) if ".qlcc-tmp-" in n or ".qlcc-old-" in n]
        if leftovers:
            fail("leftovers of the killed run not cleaned: %s" % leftovers)
    ok("SIGKILL at 6 moments: %s always complete (%s seen), leftovers cleaned by the next run"
       % (out, " and ".join(sorted(seen))))


def main(argv):
    if len(argv) < 2:
        fail(__doc__)
    what, args = argv[1], argv[2:]
    {"golden": golden, "variant": variant, "sanitize": sanitize, "deterministic": deterministic, "failed": failed,
     "stale": stale, "usage": usage, "force": force, "killed": killed, "load_steps": load_steps,
     "operating_range": operating_range}[what](*args)
    print("%d passed, 0 failed" % passed)


if __name__ == "__main__":
    main(sys.argv)
