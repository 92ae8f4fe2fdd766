#!/usr/bin/python3
"""The stages of compiler/ follow docs/architecture.md: every #include
"compiler/<stage>/..." of a stage's sources names that stage or one above it
in the document's table, and compiler/CMakeLists.txt links a stage only to
stages above it. A stage folder missing from the table, or a table row with no
folder, fails too.

  include_graph_test.py SOURCE_DIR
"""
import os
import re
import sys


def fail(message):
    print("FAIL: " + message)
    sys.exit(1)


def stage_order(source):
    """The stages in the order of docs/architecture.md's table (| N | `stage` | ...)."""
    order = []
    with open(os.path.join(source, "docs", "architecture.md"), encoding="utf-8") as f:
        for line in f:
            m = re.match(r"\|\s*(\d+)\s*\|\s*`([a-z_]+)`\s*\|", line)
            if m:
                if int(m.group(1)) != len(order) + 1:
                    fail("docs/architecture.md: stage %s is numbered %s, expected %d" % (m.group(2), m.group(1), len(order) + 1))
                order.append(m.group(2))
    if not order:
        fail("docs/architecture.md has no stage table")
    return order


def check_includes(source, order):
    rank = {s: i for i, s in enumerate(order)}
    compiler = os.path.join(source, "compiler")
    folders = sorted(d for d in os.listdir(compiler) if os.path.isdir(os.path.join(compiler, d)))
    for d in folders:
        if d not in rank:
            fail("compiler/%s is not a stage of docs/architecture.md" % d)
    for s in order:
        if s not in folders:
            fail("docs/architecture.md names the stage %s, but compiler/%s does not exist" % (s, s))
    violations = []
    checked = 0
    for stage in order:
        folder = os.path.join(compiler, stage)
        for name in sorted(os.listdir(folder)):
            if not name.endswith((".h", ".cc")):
                continue
            with open(os.path.join(folder, name), encoding="utf-8") as f:
                for number, line in enumerate(f, 1):
                    m = re.match(r'\s*#\s*include\s+"compiler/([a-z_]+)/', line)
                    if not m:
                        continue
                    checked += 1
                    used = m.group(1)
                    if used not in rank:
                        violations.append("compiler/%s/%s:%d includes an unknown stage %s" % (stage, name, number, used))
                    elif rank[used] > rank[stage]:
                        violations.append("compiler/%s/%s:%d includes compiler/%s, a later stage" % (stage, name, number, used))
    if violations:
        fail("\n  ".join(["includes against docs/architecture.md:"] + violations))
    print("ok: %d includes of %d stages follow docs/architecture.md" % (checked, len(order)))


def check_links(source, order):
    rank = {s: i for i, s in enumerate(order)}
    with open(os.path.join(source, "compiler", "CMakeLists.txt"), encoding="utf-8") as f:
        text = f.read()
    text = re.sub(r"#[^\n]*", "", text)
    seen = 0
    for m in re.finditer(r"qlcc_stage\(\s*([a-z_]+)([^)]*)\)", text):
        stage, args = m.group(1), m.group(2)
        if stage not in rank:
            fail("compiler/CMakeLists.txt: qlcc_stage(%s) is not a stage of docs/architecture.md" % stage)
        for used in re.findall(r"qlcc::([a-z_]+)", args):
            if used not in rank or rank[used] >= rank[stage]:
                fail("compiler/CMakeLists.txt: %s links qlcc::%s, not a stage above it" % (stage, used))
        seen += 1
    libraries = [s for s in order if s != "cli"]
    if seen != len(libraries):
        fail("compiler/CMakeLists.txt declares %d stages, docs/architecture.md %d libraries" % (seen, len(libraries)))
    print("ok: the links of %d stage libraries follow docs/architecture.md" % seen)


def main(argv):
    source = argv[1]
    order = stage_order(source)
    check_includes(source, order)
    check_links(source, order)


if __name__ == "__main__":
    main(sys.argv)
