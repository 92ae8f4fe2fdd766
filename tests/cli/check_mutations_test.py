"""`qlcc check` never crashes: mutated specs (fixed seed) exit with 0, 1 or 2,
never 3 (internal error) or a signal, and every error line has the form
`FILE: /pointer: error: ...`, `FILE: error: ...` or `FILE:L:C: error: ...`.

Usage: /usr/bin/python3 check_mutations_test.py SOURCE_DIR QLCC [COUNT]
"""
import copy
import json
import os
import random
import re
import subprocess
import sys
import tempfile

VALUES = [None, True, False, 0, -1, 1e308, -1e-308, 2.5, "", "x", "1", [], [0], [1, 2],
          [[1]], {}, {"a": 1}, 10**30]


def paths(doc, prefix=()):
    yield prefix
    if isinstance(doc, dict):
        for k, v in doc.items():
            yield from paths(v, prefix + (k,))
    elif isinstance(doc, list):
        for i, v in enumerate(doc):
            yield from paths(v, prefix + (i,))


def mutate(doc, rng):
    doc = copy.deepcopy(doc)
    for _ in range(rng.randint(1, 3)):
        all_paths = [p for p in paths(doc) if p]
        if not all_paths:
            break
        p = rng.choice(all_paths)
        parent = doc
        for k in p[:-1]:
            parent = parent[k]
        op = rng.random()
        if op < 0.5:
            parent[p[-1]] = copy.deepcopy(rng.choice(VALUES))
        elif op < 0.75:
            del parent[p[-1]]
        elif isinstance(parent, dict):
            parent[p[-1] + rng.choice(["_", "s", "x"])] = 1  # a near-miss unknown key
    return doc


LINE = re.compile(r"^[^:]+(: /[^:]*| ?|:\d+:\d+): (error|note|warning): .+$")


def main():
    root, qlcc = sys.argv[1], sys.argv[2]
    count = int(sys.argv[3]) if len(sys.argv) > 3 else 300
    rng = random.Random(20240611)
    bases = []
    for sub in ("maglev", "seed"):
        d = os.path.join(root, "examples", sub)
        for name in sorted(os.listdir(d)):
            with open(os.path.join(d, name), encoding="utf-8") as f:
                bases.append(json.load(f))
    failures = 0
    exits = {}
    with tempfile.TemporaryDirectory() as tmp:
        spec = os.path.join(tmp, "m.json")
        for i in range(count):
            doc = mutate(rng.choice(bases), rng)
            text = json.dumps(doc)
            if rng.random() < 0.1:
                text = text[: rng.randint(0, len(text))]  # truncated: a syntax error
            with open(spec, "w", encoding="utf-8") as f:
                f.write(text)
            r = subprocess.run([qlcc, "check", "m.json"], cwd=tmp, capture_output=True, text=True)
            exits[r.returncode] = exits.get(r.returncode, 0) + 1
            bad_lines = [l for l in r.stderr.splitlines() if not LINE.match(l)]
            if r.returncode not in (0, 1, 2) or bad_lines:
                failures += 1
                print(f"FAIL case {i}: exit {r.returncode}\n{text}\n{r.stderr}")
    print("exit codes:", dict(sorted(exits.items())))
    print(f"{count - failures} passed, {failures} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
