#!/usr/bin/python3
"""qlcc's numbers do not depend on the BLAS/LAPACK the system selects.

  blas_lapack_pinned_test.py QLCC SOURCE_DIR WORK

1. The binary asks for the reference libraries by path: DT_RPATH (searched
   before LD_LIBRARY_PATH, and for every library the process loads by name)
   names Debian's blas/ and lapack/ folders, and there is no DT_RUNPATH.
2. `qlcc --version` reports LAPACK and BLAS loaded from those folders, and no
   OpenBLAS.
3. With OpenBLAS in reach (the system's openblas-pthread folder, or the
   Debian package libopenblas0-pthread unpacked into WORK by apt-get download,
   which changes nothing on the system) on LD_LIBRARY_PATH, where it would
   replace liblapack.so.3 for any library without the pin (checked on
   libslicot.so.0), qlcc still loads the reference files and compiles the
   maglev example into byte-identical files. Without any OpenBLAS in reach the
   test says so and is skipped (exit 77).
"""
import glob
import os
import shutil
import subprocess
import sys

SKIP = 77
ARCH = subprocess.run(["gcc", "-print-multiarch"], capture_output=True, text=True).stdout.strip() or "x86_64-linux-gnu"
BLAS_DIR = "/usr/lib/%s/blas" % ARCH
LAPACK_DIR = "/usr/lib/%s/lapack" % ARCH


def fail(message):
    print("FAIL: " + message)
    sys.exit(1)


def run(args, env=None, cwd=None):
    return subprocess.run(args, capture_output=True, text=True, env=env, cwd=cwd)


def check_dynamic_section(qlcc):
    d = run(["readelf", "-d", qlcc]).stdout
    rpath = [l for l in d.splitlines() if "(RPATH)" in l]
    if any("(RUNPATH)" in l for l in d.splitlines()):
        fail("qlcc has a DT_RUNPATH (it yields to LD_LIBRARY_PATH and does not apply to its libraries' lookups)")
    if not rpath or LAPACK_DIR not in rpath[0] or BLAS_DIR not in rpath[0]:
        fail("qlcc's DT_RPATH does not name %s and %s: %s" % (LAPACK_DIR, BLAS_DIR, rpath))
    needed = [l.split("[")[1].rstrip("]") for l in d.splitlines() if "(NEEDED)" in l]
    for soname in ("liblapack.so.3", "libblas.so.3"):
        if soname not in needed:
            fail("qlcc does not ask for %s itself (NEEDED: %s)" % (soname, needed))
    print("ok: DT_RPATH %s, NEEDED liblapack.so.3 and libblas.so.3" % rpath[0].split("[")[1].rstrip("]"))


def loaded_libraries(qlcc, env=None):
    out = run([qlcc, "--version"], env=env).stdout
    libraries = {}
    for line in out.splitlines()[1:]:
        parts = line.split()
        if len(parts) >= 3:
            libraries[parts[0]] = parts[2]
    return libraries


def check_loaded(qlcc, env, what):
    libraries = loaded_libraries(qlcc, env)
    if not libraries.get("LAPACK", "").startswith(LAPACK_DIR + "/"):
        fail("%s: LAPACK loaded from %s" % (what, libraries.get("LAPACK")))
    if not libraries.get("BLAS", "").startswith(BLAS_DIR + "/"):
        fail("%s: BLAS loaded from %s" % (what, libraries.get("BLAS")))
    if "OpenBLAS" in libraries:
        fail("%s: OpenBLAS loaded from %s" % (what, libraries["OpenBLAS"]))
    print("ok: %s: LAPACK %s, BLAS %s" % (what, libraries["LAPACK"], libraries["BLAS"]))


def openblas_folder(work):
    system = "/usr/lib/%s/openblas-pthread" % ARCH
    if os.path.isfile(os.path.join(system, "liblapack.so.3")):
        return system
    unpacked = os.path.join(work, "openblas")
    found = glob.glob(os.path.join(unpacked, "root", "usr", "lib", ARCH, "openblas-pthread"))
    if found:
        return found[0]
    shutil.rmtree(unpacked, ignore_errors=True)
    os.makedirs(unpacked)
    got = run(["apt-get", "download", "libopenblas0-pthread"], cwd=unpacked)
    debs = glob.glob(os.path.join(unpacked, "*.deb"))
    if got.returncode != 0 or not debs:
        return None
    if run(["dpkg-deb", "-x", debs[0], os.path.join(unpacked, "root")]).returncode != 0:
        return None
    found = glob.glob(os.path.join(unpacked, "root", "usr", "lib", ARCH, "openblas-pthread"))
    return found[0] if found else None


def compile_maglev(qlcc, source, out, env):
    shutil.rmtree(out, ignore_errors=True)
    r = run([qlcc, "compile", os.path.join(source, "examples", "maglev", "maglev.json"), "-o", out, "--quiet"], env=env)
    if r.returncode != 0:
        fail("qlcc compile exited %d:\n%s" % (r.returncode, r.stderr))
    return {name: open(os.path.join(out, name), "rb").read() for name in sorted(os.listdir(out))}


def main(argv):
    qlcc, source, work = argv[1], argv[2], argv[3]
    os.makedirs(work, exist_ok=True)
    check_dynamic_section(qlcc)
    check_loaded(qlcc, None, "plain")
    folder = openblas_folder(work)
    if folder is None:
        print("skipped: no OpenBLAS in reach (libopenblas0-pthread neither installed nor downloadable)")
        sys.exit(SKIP)
    env = dict(os.environ, LD_LIBRARY_PATH=folder)
    # The environment would switch an unpinned library to OpenBLAS.
    slicot = glob.glob("/usr/lib/%s/libslicot.so.0" % ARCH)
    if slicot:
        ldd = run(["ldd", slicot[0]], env=env).stdout
        if folder not in ldd:
            fail("LD_LIBRARY_PATH=%s does not reach libslicot's liblapack.so.3: the check would prove nothing" % folder)
        print("ok: LD_LIBRARY_PATH=%s gives an unpinned library OpenBLAS's liblapack.so.3" % folder)
    check_loaded(qlcc, env, "with OpenBLAS on LD_LIBRARY_PATH")
    reference = compile_maglev(qlcc, source, os.path.join(work, "reference"), None)
    other = compile_maglev(qlcc, source, os.path.join(work, "openblas-env"), env)
    if reference.keys() != other.keys():
        fail("different files: %s against %s" % (sorted(reference), sorted(other)))
    differing = [name for name in reference if reference[name] != other[name]]
    if differing:
        fail("files differ with OpenBLAS on LD_LIBRARY_PATH: %s" % differing)
    print("ok: the maglev compile's %d files are byte-identical with OpenBLAS on LD_LIBRARY_PATH" % len(reference))


if __name__ == "__main__":
    main(sys.argv)
