#!/usr/bin/python3
"""The installed CMake package, used as a firmware project would.

    cmake_package_test.py CMAKE BUILD_DIR SOURCE_DIR WORK_DIR GENERATOR

Installs BUILD_DIR's qlcc into WORK_DIR/prefix (`cmake --install`), checks
that the installed qlcc still loads the pinned reference BLAS and LAPACK,
then configures tests/cmake_package/project/ from scratch against that
prefix (find_package(qlcc) and qlcc_add_controller() on a copy of the maglev
example's spec), builds it and runs its program, whose own checks are the
spec's operating point and limits (project/main.c). Then, as a user editing
the spec would:
  - numeric q31 -> float32: the build must re-run CMake (the spec is a
    configure dependency, the file list and the flags change), compile the
    spec again (the header says float32, qlcc_fixed.h is gone), rebuild and
    run the program again;
  - numeric float32 -> q15 and implementation.force: the q15 loop misses
    the specs, qlcc exits 1 having written the C (its first line says so),
    and the build must go on (cmake/qlccForcedCompile.cmake);
  - no change: a second build must not compile the spec again.
Exit 0 when all hold.
"""
import json
import os
import shutil
import subprocess
import sys
import time


def run(args, what, **kwargs):
    started = time.monotonic()
    result = subprocess.run(args, capture_output=True, text=True, **kwargs)
    print("%-40s %5.1f s" % (what, time.monotonic() - started))
    if result.returncode:
        raise Failure("%s failed (exit %d): %s\n%s%s" % (what, result.returncode, " ".join(args), result.stdout,
                                                          result.stderr))
    return result


class Failure(Exception):
    pass


def write_spec(spec, path):
    with open(path, "w", encoding="utf-8") as f:
        json.dump(spec, f, indent=2)
        f.write("\n")


def check(cmake, build_dir, source_dir, work, generator):
    if os.path.exists(work):
        shutil.rmtree(work)
    os.makedirs(work)
    prefix = os.path.join(work, "prefix")
    run([cmake, "--install", build_dir, "--prefix", prefix], "install")
    qlcc = os.path.join(prefix, "bin", "qlcc")
    version = run([qlcc, "--version"], "installed qlcc --version").stdout
    for lib in ("/lapack/liblapack.so.3", "/blas/libblas.so.3"):
        if lib not in version:
            raise Failure("the installed qlcc does not load the reference %s (its RPATH):\n%s" % (lib, version))

    spec = json.load(open(os.path.join(source_dir, "examples", "maglev", "maglev.json"), encoding="utf-8"))
    spec_path = os.path.join(work, "maglev.json")
    write_spec(spec, spec_path)

    build = os.path.join(work, "build")
    run([cmake, "-S", os.path.join(source_dir, "tests", "cmake_package", "project"), "-B", build, "-G", generator,
         "-DCMAKE_BUILD_TYPE=Release", "-DCMAKE_PREFIX_PATH=" + prefix, "-DMAGLEV_SPEC=" + spec_path],
        "configure the project")
    out = os.path.join(build, "maglev_controller")
    header = os.path.join(out, "maglev.h")
    demo = os.path.join(build, "maglev_demo")
    run([cmake, "--build", build], "build (qlcc compile, q31)")
    if not os.path.exists(os.path.join(out, "qlcc_fixed.h")):
        raise Failure("the q31 controller's folder has no qlcc_fixed.h")
    first = open(header, encoding="utf-8").read()
    first_mtime = os.stat(header).st_mtime_ns
    print(run([demo], "run (q31)").stdout, end="")

    spec["implementation"]["numeric"] = "float32"
    write_spec(spec, spec_path)
    rebuilt = run([cmake, "--build", build], "rebuild after the edit (float32)")
    if "Build files have been written" not in rebuilt.stdout + rebuilt.stderr:
        raise Failure("editing the spec did not re-run CMake:\n" + rebuilt.stdout)
    second = open(header, encoding="utf-8").read()
    if os.stat(header).st_mtime_ns <= first_mtime or second == first:
        raise Failure("editing the spec did not compile it again: maglev.h is unchanged")
    if "float32 (float)" not in second:
        raise Failure("the regenerated maglev.h is not the float32 controller:\n" + second[:600])
    if os.path.exists(os.path.join(out, "qlcc_fixed.h")):
        raise Failure("the float32 controller's folder still has the q31 controller's qlcc_fixed.h")
    print(run([demo], "run (float32)").stdout, end="")

    # The q15 maglev loop misses the specs (tests/compile/failing/maglev-servo-q15.json).
    spec["implementation"]["numeric"] = "q15"
    spec["implementation"]["force"] = True
    write_spec(spec, spec_path)
    run([cmake, "--build", build], "rebuild after the edit (q15, forced)")
    third = open(header, encoding="utf-8").read()
    if not third.startswith("/* WARNING: FORCED EMISSION") or "servo, q15 fixed point" not in third:
        raise Failure("the regenerated maglev.h is not the forced q15 controller:\n" + third[:600])

    third_mtime = os.stat(header).st_mtime_ns
    run([cmake, "--build", build], "build without a change")
    if os.stat(header).st_mtime_ns != third_mtime:
        raise Failure("a build without a change compiled the spec again")


def main():
    if len(sys.argv) != 6:
        print(__doc__)
        return 2
    started = time.monotonic()
    try:
        check(*sys.argv[1:])
    except Failure as e:
        print("FAIL: %s" % e)
        return 1
    print("ok: installed, configured, built, ran, regenerated after edits of the spec (%.1f s)"
          % (time.monotonic() - started))
    return 0


if __name__ == "__main__":
    sys.exit(main())
