"""The JSON Schema of the spec language agrees with qlcc's validator.

1. dsl-spec/qlcc-spec.schema.json is a valid draft 2020-12 schema.
2. Every examples/**/*.json validates against it.
3. Every tests/golden/diagnostics/bad-*.json is rejected: by strict JSON
   reading (syntax errors, duplicate keys, numbers that overflow a double,
   which is what qlcc's reader rejects too) or by the schema, except the
   cases listed in schema-inexpressible.txt, which the schema must accept
   (so the list stays exact).

Usage: /usr/bin/python3 spec_schema_test.py SOURCE_DIR  (run by ctest)
"""
import glob
import json
import math
import os
import sys

import jsonschema


class StrictJsonError(ValueError):
    pass


def reject_duplicates(pairs):
    keys = [k for k, _ in pairs]
    for k in keys:
        if keys.count(k) > 1:
            raise StrictJsonError(f"duplicate key {k!r}")
    return dict(pairs)


def finite_float(text):
    v = float(text)
    if not math.isfinite(v):
        raise StrictJsonError(f"number {text} overflows a double")
    return v


def load_strict(path):
    with open(path, encoding="utf-8") as f:
        return json.load(f, object_pairs_hook=reject_duplicates, parse_float=finite_float,
                         parse_constant=lambda c: (_ for _ in ()).throw(StrictJsonError(c)))


def main():
    root = sys.argv[1]
    with open(os.path.join(root, "dsl-spec", "qlcc-spec.schema.json"), encoding="utf-8") as f:
        schema = json.load(f)
    jsonschema.Draft202012Validator.check_schema(schema)
    validator = jsonschema.Draft202012Validator(schema)
    failures = []
    passed = 0

    examples = sorted(glob.glob(os.path.join(root, "examples", "**", "*.json"), recursive=True))
    if not examples:
        failures.append("no examples found")
    for path in examples:
        errors = [f"{'/'.join(map(str, e.absolute_path))}: {e.message}"
                  for e in validator.iter_errors(load_strict(path))]
        if errors:
            failures.append(f"{os.path.relpath(path, root)} does not validate: {errors}")
        else:
            passed += 1

    golden = os.path.join(root, "tests", "golden", "diagnostics")
    inexpressible = set()
    with open(os.path.join(golden, "schema-inexpressible.txt"), encoding="utf-8") as f:
        for line in f:
            line = line.strip()
            if line and not line.startswith("#"):
                inexpressible.add(line.split()[0])
    bad = sorted(glob.glob(os.path.join(golden, "bad-*.json")))
    if len(bad) < 30:
        failures.append(f"only {len(bad)} bad-*.json cases, expected at least 30")
    for path in bad:
        name = os.path.basename(path)
        try:
            doc = load_strict(path)
            rejected = not validator.is_valid(doc)
            how = "schema"
        except (ValueError, StrictJsonError) as e:
            rejected = True
            how = f"strict JSON ({e.__class__.__name__})"
        if name in inexpressible:
            if rejected:
                failures.append(f"{name} is listed as schema-inexpressible but the {how} rejects it")
            else:
                passed += 1
        elif not rejected:
            failures.append(f"{name} is accepted by the schema; qlcc rejects it "
                            "(tighten the schema, or list it in schema-inexpressible.txt)")
        else:
            passed += 1
    missing = inexpressible - {os.path.basename(p) for p in bad}
    for name in sorted(missing):
        failures.append(f"schema-inexpressible.txt lists {name}, which does not exist")

    for f in failures:
        print("FAIL:", f)
    print(f"{passed} passed, {len(failures)} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
