#!/usr/bin/env python3
"""One adversarial case of qlcc, run through the real binary.

    run_case.py --qlcc BIN --case CASE.json --work DIR [--source-dir DIR] [--time-scale S]

A case file (cases/*.json) holds:
  "what":     one line: the attack and the answer expected of qlcc
  "command":  "check" | "analyze" | "compile" (default "check")
  "args":     extra arguments after the spec path (e.g. ["--json"])
  the input, one of
    "spec":     the spec itself (an object), or
    "base" + "patch": an example (path under the source tree) with RFC 6901
                pointers set ({"/plant/tf/den": [1, 2]}; a null value removes
                the member), or
    "text":     the file's text verbatim (for what JSON objects cannot say:
                duplicate keys, bad syntax), or
    "generate": {"kind": ..., ...}: made here at run time in DIR (huge files
                are never committed; see GENERATORS below)
  "expect":
    "exit":              the exit code (a crash or signal always fails)
    "stderr":            the full expected stderr (optional)
    "stderr_contains":   substrings stderr must contain
    "stderr_lacks":      substrings stderr must not contain
    "stdout_contains":   substrings stdout must contain
    "seconds":           time bound, multiplied by --time-scale (the
                         sanitizer build runs slower): the CPU time (user +
                         sys) of qlcc must stay within it, and the wall time
                         within it times --wall-factor (default 10: shared,
                         loaded machines; a blocked process is caught there)
    "max_stderr_bytes":  default 65536: a diagnostic never echoes megabytes
    "output_lacks":      (compile) strings no C file (.c, .h) of the output
                         folder may contain (injected C, paths, spec text
                         that is not a validated identifier)
The spec is written to DIR/spec.json and qlcc runs in DIR as
`qlcc COMMAND spec.json ARGS...`, so diagnostics start with "spec.json:".
Compile writes DIR/out. Every stderr line must start with "spec.json" or
"qlcc" (a spec string must not forge a line of its own).
Exit 0 when every expectation holds, 1 otherwise (with what differed).
"""
import argparse
import copy
import json
import os
import resource
import shutil
import subprocess
import sys
import time


def set_pointer(doc, pointer, value):
    tokens = [t.replace("~1", "/").replace("~0", "~") for t in pointer.split("/")[1:]]
    node = doc
    for t in tokens[:-1]:
        node = node[int(t)] if isinstance(node, list) else node.setdefault(t, {})
    last = tokens[-1]
    if isinstance(node, list):
        node[int(last)] = value
    elif value is None:
        node.pop(last, None)
    else:
        node[last] = value


def maglev(source_dir):
    with open(os.path.join(source_dir, "examples/maglev/maglev.json")) as f:
        return json.load(f)


def gen_deep_brackets(g, source_dir):
    n = g["depth"]
    return "[" * n + "]" * n


def gen_deep_objects(g, source_dir):
    n = g["depth"]
    return '{"a":' * n + "1" + "}" * n


def gen_long_string(g, source_dir):
    spec = maglev(source_dir)
    set_pointer(spec, g["pointer"], g.get("fill", "a") * g["bytes"])
    return json.dumps(spec)


def gen_padded_file(g, source_dir):
    # A valid spec followed by whitespace up to "bytes" bytes.
    text = json.dumps(maglev(source_dir))
    return text + " " * (g["bytes"] - len(text))


def gen_polynomial(g, source_dir):
    spec = maglev(source_dir)
    degree = g["degree"]
    # (s + 1)^degree would overflow; a sparse s^degree + c keeps the numbers finite.
    den = [1.0] + [0.0] * (degree - 1) + [g.get("constant", 1.0)]
    set_pointer(spec, g.get("pointer", "/plant/tf/den"), den)
    if "num_degree" in g:
        set_pointer(spec, "/plant/tf/num", [1.0] + [0.0] * (g["num_degree"] - 1) + [2.0])
    for pointer, value in g.get("patch", {}).items():
        set_pointer(spec, pointer, value)
    return json.dumps(spec)


def gen_deep_value(g, source_dir):
    # The example's text with the first occurrence of "find" replaced by
    # "prefix" and "depth" nested empty arrays.
    with open(os.path.join(source_dir, "examples/maglev/maglev.json")) as f:
        text = f.read()
    n = g["depth"]
    return text.replace(g["find"], g.get("prefix", "") + "[" * n + "]" * n, 1)


def gen_many_keys(g, source_dir):
    spec = maglev(source_dir)
    text = json.dumps(spec)
    extra = ",".join('"k%d": %d' % (i, i) for i in range(g["count"]))
    return text[:-1] + "," + extra + "}"


def gen_long_key(g, source_dir):
    text = json.dumps(maglev(source_dir))
    return text[:-1] + ', "' + "k" * g["bytes"] + '": 1}'


def gen_invalid_utf8(g, source_dir):
    # 0xC3 0x28 is an invalid two-byte sequence, 0xFF never appears in UTF-8.
    return json.dumps(maglev(source_dir)).replace('"maglev",', '"mag\xc3\x28\xfflev",', 1).encode(
        "latin-1")


def gen_nested_expression(g, source_dir):
    spec = maglev(source_dir)
    n = g["depth"]
    spec["plant"] = {"nonlinear": {"states": ["x"], "input": "v", "output": "x",
                                   "equations": ["(" * n + "-x + v" + ")" * n],
                                   "operating_point": {"x": 0}}}
    return json.dumps(spec)


GENERATORS = {
    "long_key": gen_long_key,
    "invalid_utf8": gen_invalid_utf8,
    "nested_expression": gen_nested_expression,
    "deep_brackets": gen_deep_brackets,
    "deep_objects": gen_deep_objects,
    "long_string": gen_long_string,
    "padded_file": gen_padded_file,
    "polynomial": gen_polynomial,
    "many_keys": gen_many_keys,
    "deep_value": gen_deep_value,
}


def spec_text(case, source_dir):
    if "text" in case:
        return case["text"]
    if "spec" in case:
        return json.dumps(case["spec"], indent=2)
    if "base" in case:
        with open(os.path.join(source_dir, case["base"])) as f:
            spec = json.load(f)
        for pointer, value in case.get("patch", {}).items():
            set_pointer(spec, pointer, copy.deepcopy(value))
        return json.dumps(spec, indent=2)
    if "generate" in case:
        g = case["generate"]
        return GENERATORS[g["kind"]](g, source_dir)
    raise SystemExit("case has no input (spec, base, text or generate)")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--qlcc", required=True)
    ap.add_argument("--case", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--source-dir", default=os.path.dirname(os.path.dirname(os.path.dirname(
        os.path.abspath(__file__)))))
    ap.add_argument("--time-scale", type=float,
                    default=float(os.environ.get("QLCC_TIME_SCALE", "1")))
    ap.add_argument("--wall-factor", type=float,
                    default=float(os.environ.get("QLCC_WALL_FACTOR", "10")))
    a = ap.parse_args()

    with open(a.case) as f:
        case = json.load(f)
    expect = case["expect"]
    name = os.path.splitext(os.path.basename(a.case))[0]

    if os.path.isdir(a.work):
        shutil.rmtree(a.work)
    os.makedirs(a.work)
    spec_path = os.path.join(a.work, "spec.json")
    data = spec_text(case, a.source_dir)
    with open(spec_path, "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode("utf-8"))

    command = case.get("command", "check")
    argv = [os.path.abspath(a.qlcc), command, "spec.json"] + case.get("args", [])
    if command == "compile":
        argv += ["-o", "out"]
    bound = expect["seconds"] * a.time_scale
    wall_bound = bound * a.wall_factor
    failures = []
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.monotonic()
    try:
        p = subprocess.run(argv, cwd=a.work, capture_output=True, timeout=wall_bound + 5)
        elapsed = time.monotonic() - start
        code, out, err = p.returncode, p.stdout, p.stderr
    except subprocess.TimeoutExpired as e:
        elapsed = time.monotonic() - start
        code, out, err = None, e.stdout or b"", e.stderr or b""
        failures.append("hang: killed after %.1f s wall (bound %.1f s)" % (elapsed, wall_bound))
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    err_text = err.decode("utf-8", "replace")
    out_text = out.decode("utf-8", "replace")

    if code is not None and code < 0:
        failures.append("crashed with signal %d" % -code)
    if code is not None and code != expect["exit"]:
        failures.append("exit code %s, expected %s" % (code, expect["exit"]))
    if cpu > bound:
        failures.append("took %.2f s of CPU, bound %.2f s (%.2f s x time scale %g)" %
                        (cpu, bound, expect["seconds"], a.time_scale))
    if elapsed > wall_bound:
        failures.append("took %.2f s wall, bound %.2f s" % (elapsed, wall_bound))
    max_err = expect.get("max_stderr_bytes", 65536)
    if len(err) > max_err:
        failures.append("stderr is %d bytes, bound %d" % (len(err), max_err))
    if "stderr" in expect and err_text != expect["stderr"]:
        failures.append("stderr differs:\n--- expected\n%s--- actual\n%s" % (expect["stderr"], err_text))
    for s in expect.get("stderr_contains", []):
        if s not in err_text:
            failures.append("stderr lacks %r" % s)
    for s in expect.get("stderr_lacks", []):
        if s in err_text:
            failures.append("stderr contains %r" % s)
    for s in expect.get("stdout_contains", []):
        if s not in out_text:
            failures.append("stdout lacks %r" % s)
    for line in err_text.splitlines():
        if not (line.startswith("spec.json") or line.startswith("qlcc")):
            failures.append("stderr line forged by spec text: %r" % line[:200])
            break
    if command == "compile":
        out_dir = os.path.join(a.work, "out")
        files = []
        if os.path.isdir(out_dir):
            for root, _, names in os.walk(out_dir):
                files += [os.path.join(root, n) for n in names]
        c_files = [f for f in files if f.endswith((".c", ".h"))]
        if code != 0 and c_files and "--force" not in case.get("args", []):
            failures.append("a failed compile left C files: %s" % c_files)
        for f in c_files:
            with open(f, "rb") as fh:
                data = fh.read()
            for s in expect.get("output_lacks", []):
                if s.encode() in data:
                    failures.append("%s contains %r" % (os.path.relpath(f, a.work), s))

    print("%s: %s; exit %s in %.2f s CPU, %.2f s wall (bounds %.2f s, %.2f s); stderr %d bytes" %
          (name, case.get("what", ""), code, cpu, elapsed, bound, wall_bound, len(err)))
    print(err_text[:2000], end="" if err_text[:2000].endswith("\n") or not err_text else "\n")
    if failures:
        for f in failures:
            print("FAIL: " + f)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
