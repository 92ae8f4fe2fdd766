#!/usr/bin/env python3
"""Fail closed: a killed or failing `qlcc compile` never damages an
earlier good output folder and never leaves C behind.

    fail_closed_test.py --qlcc BIN --work DIR --source-dir SRC [--oom] [--time-scale S]

1. kill: compile examples/maglev/maglev.json into DIR/out (the earlier good
   output), then compile a different spec (prefix "maglev_b") into the same
   folder and SIGKILL it: at fixed fractions of an uninterrupted run's
   duration, and as soon as the temporary folder DIR/out.qlcc-tmp-<pid>-<hex> appears
   (the write itself). After every kill DIR/out must be byte-identical to the
   earlier output, or (killed after the final rename) byte-identical to the
   new spec's complete output -- never a mixture, never missing. A last
   uninterrupted run must succeed and remove what the killed runs left
   (out.qlcc-tmp-* siblings).
   SIGTERM, SIGINT and SIGHUP, during the design and during the write: the
   process dies by the signal and leaves no temporary (output folder, or its
   scratch folder in TMPDIR) behind.
2. --oom (not under ASan, which reserves terabytes of address space): the
   same compile under address-space limits from 24 MB up, so that an
   allocation fails somewhere in the pipeline. Every run must exit 0 or 3;
   exit 3 must say "qlcc: internal error:" and leave DIR/out identical to the
   earlier output, with no C anywhere in DIR but there. At least one run must
   exit 3 (the path is exercised).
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


def snapshot(folder):
    """{relative path: sha256} of every file under folder (None if absent)."""
    if not os.path.isdir(folder):
        return None
    out = {}
    for root, _, names in os.walk(folder):
        for n in names:
            p = os.path.join(root, n)
            with open(p, "rb") as f:
                out[os.path.relpath(p, folder)] = hashlib.sha256(f.read()).hexdigest()
    return out


def c_files_outside(work, allowed):
    found = []
    for root, _, names in os.walk(work):
        if os.path.abspath(root).startswith(os.path.abspath(allowed)):
            continue
        found += [os.path.join(root, n) for n in names if n.endswith((".c", ".h"))]
    return found


def temporary_of(work, pid):
    """The output temporary DIR/out.qlcc-tmp-<pid>-<16 hex> of process pid, or None."""
    prefix = "out.qlcc-tmp-%d-" % pid
    for n in os.listdir(work):
        if n.startswith(prefix):
            return os.path.join(work, n)
    return None


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--qlcc", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--source-dir", required=True)
    ap.add_argument("--oom", action="store_true")
    ap.add_argument("--time-scale", type=float, default=1.0)
    a = ap.parse_args()
    qlcc = os.path.abspath(a.qlcc)
    failures = []

    if os.path.isdir(a.work):
        shutil.rmtree(a.work)
    os.makedirs(a.work)
    with open(os.path.join(a.source_dir, "examples/maglev/maglev.json")) as f:
        spec = json.load(f)
    with open(os.path.join(a.work, "a.json"), "w") as f:
        json.dump(spec, f)
    spec["implementation"]["prefix"] = "maglev_b"
    with open(os.path.join(a.work, "b.json"), "w") as f:
        json.dump(spec, f)

    def compile_(spec_name, out, **kw):
        return subprocess.run([qlcc, "compile", spec_name, "-o", out, "-q"], cwd=a.work,
                              capture_output=True, **kw)

    # The two complete outputs, each from an uninterrupted run.
    start = time.monotonic()
    r = compile_("b.json", "ref_b")
    duration = time.monotonic() - start
    if r.returncode != 0:
        print("FAIL: the reference compile of b.json exited %d:\n%s" % (r.returncode, r.stderr.decode()))
        return 1
    ref_b = snapshot(os.path.join(a.work, "ref_b"))
    r = compile_("a.json", "out")
    if r.returncode != 0:
        print("FAIL: the compile of a.json exited %d:\n%s" % (r.returncode, r.stderr.decode()))
        return 1
    out = os.path.join(a.work, "out")
    good = snapshot(out)
    print("uninterrupted compile: %.2f s; earlier output: %d files" % (duration, len(good)))

    def restore_good():
        if snapshot(out) != good:
            shutil.rmtree(out, ignore_errors=True)
            r = compile_("a.json", "out")
            assert r.returncode == 0, r.stderr

    def check_after_kill(label):
        now = snapshot(out)
        if now == good:
            state = "earlier output intact"
        elif now == ref_b:
            state = "new output complete (killed after the rename)"
        else:
            state = "DAMAGED"
            failures.append("%s: DIR/out is neither the earlier nor the new output: %s" %
                            (label, sorted((now or {}).keys())))
        stray = c_files_outside(a.work, out)
        stray = [s for s in stray if "/ref_b/" not in s and ".qlcc-tmp-" not in s]
        if stray:
            failures.append("%s: C files outside DIR/out: %s" % (label, stray))
        print("%-34s %s" % (label, state))
        restore_good()

    # 1a. SIGKILL at fractions of the run.
    for fraction in (0.1, 0.4, 0.7, 0.9, 1.0):
        p = subprocess.Popen([qlcc, "compile", "b.json", "-o", "out", "-q"], cwd=a.work,
                             stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        time.sleep(duration * fraction)
        p.send_signal(signal.SIGKILL)
        p.wait()
        check_after_kill("kill at %.2f of the run (%.2f s)" % (fraction, duration * fraction))

    # 1b. SIGKILL as soon as the temporary folder appears, and once a file is in it.
    for wait_for_file in (False, True):
        p = subprocess.Popen([qlcc, "compile", "b.json", "-o", "out", "-q"], cwd=a.work,
                             stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        deadline = time.monotonic() + duration * 5 + 30
        hit = False
        while p.poll() is None and time.monotonic() < deadline:
            tmp = temporary_of(a.work, p.pid)
            if tmp and os.path.isdir(tmp) and (not wait_for_file or len(os.listdir(tmp)) > 1):
                p.send_signal(signal.SIGKILL)
                hit = True
                break
            time.sleep(0.0005)
        p.wait()
        check_after_kill("kill during the write (%s)" % ("a file written" if wait_for_file else "folder created")
                         + ("" if hit else " [missed: run ended first]"))

    # 1c. SIGTERM, SIGINT and SIGHUP: during the design and during the write.
    # The process ends by the signal, having removed its temporaries: the
    # output folder's and its scratch folder in TMPDIR, a private one here.
    tmpdir = os.path.join(a.work, "tmpdir")
    os.makedirs(tmpdir, exist_ok=True)
    env = dict(os.environ, TMPDIR=tmpdir)
    for sig in (signal.SIGTERM, signal.SIGINT, signal.SIGHUP):
        for during_write in (False, True):
            p = subprocess.Popen([qlcc, "compile", "b.json", "-o", "out", "-q"], cwd=a.work, env=env,
                                 stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            hit = False
            if during_write:
                deadline = time.monotonic() + duration * 5 + 30
                while p.poll() is None and time.monotonic() < deadline:
                    tmp = temporary_of(a.work, p.pid)
                    if tmp and os.path.isdir(tmp) and len(os.listdir(tmp)) > 1:
                        p.send_signal(sig)
                        hit = True
                        break
                    time.sleep(0.0005)
            else:
                time.sleep(duration * 0.5)
                hit = p.poll() is None
                p.send_signal(sig)
            p.wait()
            label = "%s %s" % (signal.Signals(sig).name, "during the write" if during_write else "at 0.5 of the run")
            if hit and p.returncode != -sig:
                failures.append("%s: exit %d, expected death by the signal" % (label, p.returncode))
            left = [n for n in os.listdir(a.work) if n.startswith("out.qlcc-")] + os.listdir(tmpdir)
            if left:
                failures.append("%s left temporaries behind: %s" % (label, left))
            check_after_kill(label + ("" if hit else " [missed: run ended first]"))

    # The next good run cleans what killed runs left behind.
    r = compile_("a.json", "out")
    if r.returncode != 0:
        failures.append("the run after the kills exited %d: %s" % (r.returncode, r.stderr.decode()))
    left = [n for n in os.listdir(a.work) if n.startswith("out.qlcc-tmp-") or n.startswith("out.qlcc-old-")]
    if left:
        failures.append("killed runs' folders not cleaned by the next run: %s" % left)
    if snapshot(out) != good:
        failures.append("the run after the kills did not reproduce the earlier output byte for byte")

    # 2. Allocation failures: exit 3, nothing written.
    if a.oom:
        internal = 0
        for mb in range(30, 120, 3):
            def limit(mb=mb):
                resource.setrlimit(resource.RLIMIT_AS, (mb << 20, mb << 20))
            r = subprocess.run([qlcc, "compile", "b.json", "-o", "out", "-q"], cwd=a.work,
                               capture_output=True, preexec_fn=limit)
            err = r.stderr.decode("utf-8", "replace")
            label = "address space %d MB: exit %d" % (mb, r.returncode)
            if r.returncode == 127 and "error while loading shared libraries" in err:
                print(label + ": the loader cannot map the libraries (qlcc never ran)")
                continue
            # Just above the limit at which the loader maps the libraries,
            # the process can die before qlcc's main runs, where qlcc cannot
            # catch anything: a library's static initializer (GiNaC's CLN
            # allocates its tables) throws bad_alloc into std::terminate, or
            # the dynamic loader's own set-up faults (SIGSEGV, no message).
            # That needs less memory than any failure inside main, so it is
            # accepted only below the first limit at which qlcc itself
            # reported one (exit 3), with the output intact, and only when
            # `qlcc --version` (whose main does next to nothing) dies the
            # same way under the same limit.
            bad_alloc = "terminate called after throwing an instance of 'St9bad_alloc'"
            before_main = (r.returncode == -signal.SIGABRT and err.startswith(bad_alloc)) or \
                (r.returncode == -signal.SIGSEGV and err == "")
            if before_main and internal == 0:
                v = subprocess.run([qlcc, "--version"], capture_output=True, preexec_fn=limit)
                if v.returncode != r.returncode or v.stderr.decode("utf-8", "replace")[:len(bad_alloc)] != \
                        err[:len(bad_alloc)]:
                    failures.append("%s, but qlcc --version under the same limit exits %d: the death is inside "
                                    "qlcc" % (label, v.returncode))
                if snapshot(out) != good:
                    failures.append("%s changed the earlier output" % label)
                print(label + ": the process died before main (the loader or a library's initializer; qlcc "
                      "never ran)")
                continue
            if r.returncode == 3:
                internal += 1
                if "qlcc: internal error:" not in err:
                    failures.append("%s without 'qlcc: internal error:': %r" % (label, err[:300]))
                if snapshot(out) != good:
                    failures.append("%s changed the earlier output" % label)
                stray = [s for s in c_files_outside(a.work, out) if "/ref_b/" not in s]
                if stray:
                    failures.append("%s left C files: %s" % (label, stray))
            elif r.returncode == 0:
                if snapshot(out) != ref_b:
                    failures.append("%s but the output is not the complete new one" % label)
            else:
                failures.append("%s (expected 0 or 3): %r" % (label, err[:300]))
            print(label + ("  " + err.splitlines()[0] if err else ""))
            restore_good()
            if r.returncode == 0:
                break  # enough memory from here on
        if internal == 0:
            failures.append("no allocation failure was provoked (exit 3 never seen)")

    for f in failures:
        print("FAIL: " + f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
