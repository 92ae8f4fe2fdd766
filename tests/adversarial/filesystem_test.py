#!/usr/bin/env python3
"""Lose nothing: what `qlcc` does to the file system around it, case by case.

    filesystem_test.py --qlcc BIN --work DIR [--time-scale S]

Every case sets up files, runs the real binary, and asserts its exit code,
its diagnostic, and what is on disk afterwards, byte for byte where an
earlier output must survive:

  ownership      -o at a user's folder holding a report.json among their own
                 files; a spec inside the output folder; the user's own
                 out.old-<date>/ and a file out.tmp-<digits> beside out/
                 (kept); -o . and -o newdir/ with a failing design (no
                 ./..failed, no newdir/.failed, and the next compile into
                 newdir works)
  full disk      a tmpfs just large enough for one output (where the test can
                 mount one in a user namespace; skipped with a message
                 otherwise) and `ulimit -f`: exit 3, the earlier output
                 byte-identical, no temporary left, no death by SIGXFSZ
  signals        SIGTERM, SIGINT and SIGHUP during the design and during the
                 write: death by the signal, no temporary left (the output
                 folder's, or the scratch folder in TMPDIR); SIGTERM while a
                 spawned tool runs: the tool is killed too
  spec input     the spec replaced during the compile (the output is that of
                 the first text); read from a pipe (the same C as from the
                 file); /dev/zero, a FIFO with no writer, bytes after a NUL:
                 exit 2 at once
  terminal       spec and output paths with a newline and escape bytes, and
                 100 kB paths and options: every echo escaped and bounded
  environment    TMPDIR naming no folder: exit 2 naming it; PLplot's drivers
                 missing with stdin an open pipe: exit 3 at once, nothing on
                 stdout (no device prompt), nothing written
The specs are small (a first-order plant compiles in a fraction of a second)
so that the sanitizer build runs every case too.
"""
import argparse
import hashlib
import json
import os
import resource
import shutil
import signal
import subprocess
import sys
import time

# A valid spec that meets its specs, and one whose step is outside the
# trackable domain (steady-state input 2 > the limit 1): exit 1 quickly.
GOOD = {
    "qlcc": 1, "name": "first-order",
    "plant": {"tf": {"num": [1], "den": [1, -1]}},
    "actuator": {"saturation": {"min": -3, "max": 3}},
    "reference": {"step": {"max": 1}},
    "specs": {"overshoot_pct": 5, "settling_time_s": 2},
    "controller": {"architecture": "servo"},
    "implementation": {"sample_time_s": 0.01, "numeric": "float64", "prefix": "plant_a"},
}
FAILING = {
    "qlcc": 1, "name": "infeasible",
    "plant": {"tf": {"num": [1], "den": [1, 1]}},
    "actuator": {"saturation": {"min": -1, "max": 1}},
    "reference": {"step": {"max": 2}},
    "specs": {"overshoot_pct": 5, "settling_time_s": 2},
    "controller": {"architecture": "servo"},
    "implementation": {"sample_time_s": 0.01, "numeric": "float64", "prefix": "plant_f"},
}

failures = []
time_scale = 1.0


def fail(case, message):
    failures.append("%s: %s" % (case, message))
    print("FAIL %s: %s" % (case, message))


def snapshot(folder):
    """{relative path: sha256} of every file under folder, None if absent."""
    if not os.path.lexists(folder):
        return None
    if not os.path.isdir(folder) or os.path.islink(folder):
        with open(folder, "rb") as f:
            return {"": hashlib.sha256(f.read()).hexdigest()}
    out = {}
    for root, dirs, names in os.walk(folder):
        for n in names + [d for d in dirs if os.path.islink(os.path.join(root, d))]:
            p = os.path.join(root, n)
            with open(p, "rb") as f:
                out[os.path.relpath(p, folder)] = hashlib.sha256(f.read()).hexdigest()
        out.update({os.path.relpath(os.path.join(root, d), folder) + "/": "dir" for d in dirs})
    return out


def write_json(path, doc):
    with open(path, "w") as f:
        json.dump(doc, f, indent=1)


def run(qlcc, args, cwd, timeout=120, **kw):
    return subprocess.run([qlcc] + args, cwd=cwd, capture_output=True, timeout=timeout * time_scale, **kw)


def fresh(work, name):
    d = os.path.join(work, name)
    shutil.rmtree(d, ignore_errors=True)
    os.makedirs(d)
    return d


def temporaries(folder):
    return sorted(n for n in os.listdir(folder) if ".qlcc-tmp-" in n or ".qlcc-old-" in n)


def expect(case, r, code, stderr_has=()):
    err = r.stderr.decode("utf-8", "replace")
    if r.returncode != code:
        fail(case, "exit %d, expected %d; stderr: %s" % (r.returncode, code, err[:400]))
    for s in stderr_has:
        if s not in err:
            fail(case, "stderr lacks %r: %s" % (s, err[:400]))


def ownership(qlcc, work):
    d = fresh(work, "ownership")
    write_json(os.path.join(d, "good.json"), GOOD)
    write_json(os.path.join(d, "failing.json"), FAILING)
    # A user's folder with a report.json among their files.
    os.makedirs(os.path.join(d, "docs"))
    for name, text in (("thesis.tex", "\\documentclass{book}"), ("report.json", "{}")):
        with open(os.path.join(d, "docs", name), "w") as f:
            f.write(text)
    before = snapshot(os.path.join(d, "docs"))
    r = run(qlcc, ["compile", "good.json", "-o", "docs", "-q"], d)
    expect("user's folder", r, 2, ["will not write docs", "did not write"])
    if snapshot(os.path.join(d, "docs")) != before:
        fail("user's folder", "docs/ changed")
    # The spec inside the output folder (an earlier output of qlcc's).
    r = run(qlcc, ["compile", "good.json", "-o", "out", "-q"], d)
    expect("first output", r, 0)
    shutil.copy(os.path.join(d, "good.json"), os.path.join(d, "out", "spec.json"))
    before = snapshot(os.path.join(d, "out"))
    r = run(qlcc, ["compile", "out/spec.json", "-o", "out", "-q"], d)
    expect("spec inside the output", r, 2, ["inside the output folder"])
    if snapshot(os.path.join(d, "out")) != before:
        fail("spec inside the output", "out/ changed (the spec is %s)"
             % ("gone" if not os.path.exists(os.path.join(d, "out", "spec.json")) else "there"))
    os.remove(os.path.join(d, "out", "spec.json"))
    # The user's own names beside out/: kept.
    os.makedirs(os.path.join(d, "out.old-20231216"))
    with open(os.path.join(d, "out.old-20231216", "notes.txt"), "w") as f:
        f.write("mine")
    with open(os.path.join(d, "out.tmp-99999999"), "w") as f:
        f.write("mine too")
    r = run(qlcc, ["compile", "good.json", "-o", "out", "-q"], d)
    expect("look-alike names", r, 0)
    for n in ("out.old-20231216/notes.txt", "out.tmp-99999999"):
        if not os.path.exists(os.path.join(d, n)):
            fail("look-alike names", "%s was deleted" % n)
    # -o . and -o newdir/ with a failing design.
    r = run(qlcc, ["compile", "failing.json", "-o", ".", "-q"], d)
    expect("-o .", r, 2, ["cannot be the output folder"])
    if os.path.exists(os.path.join(d, "..failed")) or os.path.exists(os.path.join(work, "..failed")):
        fail("-o .", "a ..failed folder was written")
    r = run(qlcc, ["compile", "failing.json", "-o", "newdir/", "-q"], d)
    expect("-o newdir/", r, 1)
    if not os.path.isfile(os.path.join(d, "newdir.failed", "report.md")):
        fail("-o newdir/", "no newdir.failed/report.md")
    if os.path.exists(os.path.join(d, "newdir")):
        fail("-o newdir/", "newdir/ was created for a failing design")
    r = run(qlcc, ["compile", "good.json", "-o", "newdir", "-q"], d)
    expect("-o newdir after a failure", r, 0)
    if os.path.exists(os.path.join(d, "newdir.failed")):
        fail("-o newdir after a failure", "the outdated newdir.failed/ was kept")
    if temporaries(d):
        fail("ownership", "temporaries left: %s" % temporaries(d))
    print("ownership: user folders, specs and look-alike names kept; failed folders beside DIR")


def full_disk_inside(qlcc, folder):
    """Run inside a user namespace with a tmpfs mounted at `folder`: one good
    compile that fits, then one that cannot (the new output beside the old)."""
    r1 = run(qlcc, ["compile", "good.json", "-o", "%s/out" % folder, "-q"], os.path.dirname(folder))
    good = snapshot(os.path.join(folder, "out"))
    spec = dict(GOOD, implementation=dict(GOOD["implementation"], prefix="plant_b"))
    write_json(os.path.join(os.path.dirname(folder), "b.json"), spec)
    r2 = run(qlcc, ["compile", "b.json", "-o", "%s/out" % folder, "-q"], os.path.dirname(folder))
    return {"first": r1.returncode, "second": r2.returncode, "stderr": r2.stderr.decode("utf-8", "replace"),
            "intact": snapshot(os.path.join(folder, "out")) == good and good is not None,
            "left": temporaries(folder)}


def full_disk(qlcc, work):
    d = fresh(work, "full")
    write_json(os.path.join(d, "good.json"), GOOD)
    r = run(qlcc, ["compile", "good.json", "-o", "ref", "-q"], d)
    expect("reference output", r, 0)
    ref = os.path.join(d, "ref")
    pages = sum((os.path.getsize(os.path.join(ref, n)) + 4095) // 4096 for n in os.listdir(ref))
    # `ulimit -f`: the largest file of the output cannot be written.
    largest = max(os.path.getsize(os.path.join(ref, n)) for n in os.listdir(ref))
    good = snapshot(ref)
    r = run(qlcc, ["compile", "good.json", "-o", "ref", "-q"], d,
            preexec_fn=lambda: resource.setrlimit(resource.RLIMIT_FSIZE, (largest // 2, largest // 2)))
    expect("ulimit -f", r, 3, ["File too large", "nothing was changed"])
    if snapshot(ref) != good:
        fail("ulimit -f", "the earlier output changed")
    if temporaries(d):
        fail("ulimit -f", "temporaries left: %s" % temporaries(d))
    # A tmpfs with room for one output and a half.
    size_kib = (pages * 3 // 2 + 4) * 4
    mnt = os.path.join(d, "tmpfs")
    os.makedirs(mnt)
    script = ("import json, sys; sys.path.insert(0, %r); import filesystem_test as t; "
              "print(json.dumps(t.full_disk_inside(%r, %r)))" % (os.path.dirname(os.path.abspath(__file__)),
                                                                   qlcc, mnt))
    probe = subprocess.run(["unshare", "-rm", "sh", "-c",
                            "mount -t tmpfs -o size=%dk tmpfs %s && exec %s -c \"$0\"" % (size_kib, mnt, sys.executable),
                            script], capture_output=True, timeout=300 * time_scale)
    if probe.returncode != 0 or not probe.stdout.strip():
        print("full disk (tmpfs): SKIPPED: cannot mount a tmpfs in a user namespace here (%s)"
              % probe.stderr.decode("utf-8", "replace").strip().splitlines()[-1:])
    else:
        res = json.loads(probe.stdout.decode().strip().splitlines()[-1])
        if res["first"] != 0:
            fail("tmpfs", "the first compile (which fits) exited %d" % res["first"])
        if res["second"] != 3 or "No space left" not in res["stderr"]:
            fail("tmpfs", "the second compile exited %d: %s" % (res["second"], res["stderr"][:300]))
        if not res["intact"]:
            fail("tmpfs", "the earlier output changed")
        if res["left"]:
            fail("tmpfs", "temporaries left: %s" % res["left"])
        print("full disk: tmpfs of %d KiB and ulimit -f: exit 3, earlier output intact" % size_kib)


def signals(qlcc, work):
    d = fresh(work, "signals")
    tmpdir = os.path.join(d, "tmpdir")
    os.makedirs(tmpdir)
    env = dict(os.environ, TMPDIR=tmpdir)
    write_json(os.path.join(d, "a.json"), GOOD)
    write_json(os.path.join(d, "b.json"), dict(GOOD, implementation=dict(GOOD["implementation"], prefix="plant_b")))
    r = run(qlcc, ["compile", "a.json", "-o", "out", "-q"], d, env=env)
    expect("signals: first output", r, 0)
    good = snapshot(os.path.join(d, "out"))
    start = time.monotonic()
    run(qlcc, ["compile", "b.json", "-o", "ref_b", "-q"], d, env=env)
    duration = time.monotonic() - start
    new = snapshot(os.path.join(d, "ref_b"))
    hits = 0
    for sig in (signal.SIGTERM, signal.SIGINT, signal.SIGHUP):
        for during_write in (False, True):
            p = subprocess.Popen([qlcc, "compile", "b.json", "-o", "out", "-q"], cwd=d, env=env,
                                 stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            hit = False
            if during_write:
                deadline = time.monotonic() + duration * 20 + 30
                while p.poll() is None and time.monotonic() < deadline:
                    tmp = [n for n in os.listdir(d) if n.startswith("out.qlcc-tmp-%d-" % p.pid)]
                    if tmp and len(os.listdir(os.path.join(d, tmp[0]))) > 1:
                        p.send_signal(sig)
                        hit = True
                        break
            else:
                # The scratch folder exists from before the design to the end.
                deadline = time.monotonic() + duration * 20 + 30
                while p.poll() is None and time.monotonic() < deadline and not os.listdir(tmpdir):
                    time.sleep(0.001)
                hit = p.poll() is None
                p.send_signal(sig)
            p.wait()
            case = "%s %s" % (signal.Signals(sig).name, "during the write" if during_write else "during the design")
            if hit:
                hits += 1
                if p.returncode != -sig:
                    fail(case, "exit %d, expected death by the signal" % p.returncode)
            left = temporaries(d) + os.listdir(tmpdir)
            if left:
                fail(case, "temporaries left: %s" % left)
            now = snapshot(os.path.join(d, "out"))
            if now != good and now != new:
                fail(case, "out/ is neither the earlier nor the new output")
            if now != good:
                write_json(os.path.join(d, "a.json"), GOOD)
                run(qlcc, ["compile", "a.json", "-o", "out", "-q"], d, env=env)
    if hits < 3:
        fail("signals", "only %d of 6 signals arrived before the compile ended" % hits)
    # A signal while a spawned tool runs (a stand-in arm-none-eabi-gcc first on
    # PATH that sleeps in the scratch folder): the tool's process group is
    # killed, the scratch folder removed.
    bin_dir = os.path.join(d, "bin")
    os.makedirs(bin_dir)
    pid_file = os.path.join(d, "tool.pid")
    with open(os.path.join(bin_dir, "arm-none-eabi-gcc"), "w") as f:
        f.write("#!/bin/sh\nif [ \"$1\" = --version ]; then echo 'stand-in 1.0'; exit 0; fi\n"
                "echo $$ > %s\nexec sleep 60\n" % pid_file)
    os.chmod(os.path.join(bin_dir, "arm-none-eabi-gcc"), 0o755)
    tool_env = dict(env, PATH=bin_dir + os.pathsep + os.environ.get("PATH", "/usr/bin:/bin"))
    p = subprocess.Popen([qlcc, "compile", "b.json", "-o", "out", "-q"], cwd=d, env=tool_env,
                         stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 120 * time_scale
    while p.poll() is None and time.monotonic() < deadline and not os.path.exists(pid_file):
        time.sleep(0.01)
    time.sleep(0.1)
    if not os.path.exists(pid_file):
        fail("signal during a tool", "the stand-in compiler never ran")
        p.kill()
    else:
        p.send_signal(signal.SIGTERM)
    p.wait()
    if os.path.exists(pid_file):
        tool = int(open(pid_file).read().strip() or 0)
        alive = os.path.exists("/proc/%d" % tool) and "zombie" not in open("/proc/%d/status" % tool).read().lower()
        if alive:
            fail("signal during a tool", "the tool (pid %d) outlived qlcc" % tool)
            os.kill(tool, signal.SIGKILL)
    if p.returncode != -signal.SIGTERM:
        fail("signal during a tool", "exit %d, expected death by SIGTERM" % p.returncode)
    if os.listdir(tmpdir) or temporaries(d):
        fail("signal during a tool", "temporaries left: %s" % (os.listdir(tmpdir) + temporaries(d)))
    print("signals: %d of 6 delivered mid-compile, each left no temporary" % hits)


def spec_input(qlcc, work):
    d = fresh(work, "input")
    write_json(os.path.join(d, "a.json"), GOOD)
    r = run(qlcc, ["compile", "a.json", "-o", "ref", "-q"], d)
    expect("spec input: reference", r, 0)
    ref = snapshot(os.path.join(d, "ref"))
    # Replaced during the compile: the output is one text's, whole (the C
    # designed from one text never carries the other's hash or prefix).
    b = dict(GOOD, implementation=dict(GOOD["implementation"], prefix="plant_b"))
    write_json(os.path.join(d, "b.json"), b)
    r = run(qlcc, ["compile", "b.json", "-o", "ref_b", "-q"], d)
    expect("spec input: reference b", r, 0)
    ref_b = snapshot(os.path.join(d, "ref_b"))
    with open(os.path.join(d, "a.json")) as f:
        a_text = f.read()
    p = subprocess.Popen([qlcc, "compile", "a.json", "-o", "out", "-q"], cwd=d,
                         stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    time.sleep(0.05 * time_scale)
    write_json(os.path.join(d, "a.json.new"), b)
    os.replace(os.path.join(d, "a.json.new"), os.path.join(d, "a.json"))
    _, err = p.communicate(timeout=120 * time_scale)
    got = snapshot(os.path.join(d, "out"))
    if p.returncode != 0 or got not in (ref, ref_b):
        fail("spec replaced", "exit %d; the output is neither text's whole output" % p.returncode)
    # From a pipe: the same C (the banner hash included).
    r = run(qlcc, ["compile", "/dev/stdin", "-o", "piped", "-q"], d, input=a_text.encode())
    expect("spec from a pipe", r, 0)
    for n in ("plant_a.c", "plant_a.h"):
        if snapshot(os.path.join(d, "piped", n)) != snapshot(os.path.join(d, "ref", n)):
            fail("spec from a pipe", "%s differs from the file's" % n)
    # Not regular files.
    os.mkfifo(os.path.join(d, "fifo"))
    with open(os.path.join(d, "nul.json"), "w") as f:
        f.write(a_text + "\0trailing")
    for case, path, message in (("/dev/zero", "/dev/zero", "character device"),
                                ("a FIFO with no writer", "fifo", "the pipe gave no bytes"),
                                ("bytes after a NUL", "nul.json", "NUL byte at line")):
        start = time.monotonic()
        r = run(qlcc, ["check", path], d, timeout=30)
        expect(case, r, 2, [message])
        if time.monotonic() - start > 10 * time_scale:
            fail(case, "took %.1f s" % (time.monotonic() - start))
    print("spec input: read once, pipes read, devices and FIFOs refused at once")


def environment(qlcc, work):
    d = fresh(work, "environment")
    write_json(os.path.join(d, "a.json"), GOOD)
    r = run(qlcc, ["compile", "a.json", "-o", "out", "-q"], d, env=dict(os.environ, TMPDIR=os.path.join(d, "none")))
    expect("TMPDIR missing", r, 2, ["TMPDIR is %s" % os.path.join(d, "none"), "not a folder"])
    if os.path.exists(os.path.join(d, "out")):
        fail("TMPDIR missing", "out/ was written")
    tmpdir = os.path.join(d, "tmpdir")
    os.makedirs(tmpdir)
    p = subprocess.Popen([qlcc, "compile", "a.json", "-o", "out", "-q"], cwd=d, stdin=subprocess.PIPE,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         env=dict(os.environ, PLPLOT_DRV_DIR=os.path.join(d, "no-drivers"), TMPDIR=tmpdir))
    try:
        out, err = p.communicate(timeout=120 * time_scale)  # stdin stays open: a prompt would block
    except subprocess.TimeoutExpired:
        p.kill()
        out, err = p.communicate()
        fail("PLplot drivers missing", "the compile blocked (a prompt on stdin?)")
    if p.returncode != 3 or b'"svg" device' not in err:
        fail("PLplot drivers missing", "exit %d: %s" % (p.returncode, err.decode("utf-8", "replace")[:300]))
    if out:
        fail("PLplot drivers missing", "stdout: %r" % out[:200])
    if os.path.exists(os.path.join(d, "out")) or temporaries(d) or os.listdir(tmpdir):
        fail("PLplot drivers missing", "something was written")
    print("environment: a missing TMPDIR and missing PLplot drivers are named, nothing written")


def terminal(qlcc, work):
    """Paths echoed in diagnostics are one escaped, bounded line each."""
    d = fresh(work, "terminal")
    forged = "evil\nqlcc: error: forged\x1b[2J\x07.json"
    write_json(os.path.join(d, forged), GOOD)
    write_json(os.path.join(d, "failing.json"), FAILING)
    runs = [("a spec path with a newline and escapes", ["check", forged]),
            ("an output path with a newline", ["compile", "failing.json", "-o", "out\nqlcc: error: forged"]),
            ("a 100 kB path", ["check", "x" * 100000]),
            ("a 100 kB output path", ["compile", forged, "-o", "/" + "y" * 100000, "-q"]),
            ("a 100 kB unknown option", ["check", "--" + "z" * 100000])]
    for case, args in runs:
        r = run(qlcc, args, d)
        err = r.stderr.decode("utf-8", "replace")
        if r.returncode not in (0, 1, 2):
            fail(case, "exit %d: %s" % (r.returncode, err[:300]))
        if "qlcc: error: forged" in err.splitlines()[0:1] or any(l.startswith("qlcc: error: forged") for l in err.splitlines()):
            fail(case, "a forged diagnostic line: %r" % err[:300])
        if any(ord(c) < 0x20 and c != "\n" for c in err):
            fail(case, "raw control characters on stderr: %r" % err[:300])
        if len(r.stderr) > 4096:
            fail(case, "%d bytes of stderr" % len(r.stderr))
    if not os.path.isdir(os.path.join(d, "out\nqlcc: error: forged.failed")):
        fail("an output path with a newline", "the failed report was not written under the name given")
    print("terminal: paths and arguments echoed escaped and bounded")


def main():
    global time_scale
    ap = argparse.ArgumentParser()
    ap.add_argument("--qlcc", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--time-scale", type=float, default=1.0)
    a = ap.parse_args()
    time_scale = a.time_scale
    qlcc = os.path.abspath(a.qlcc)
    work = os.path.abspath(a.work)
    os.makedirs(work, exist_ok=True)
    for case in (ownership, full_disk, signals, spec_input, environment, terminal):
        case(qlcc, work)
    if failures:
        print("%d failure(s)" % len(failures))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
