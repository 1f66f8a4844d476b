#!/usr/bin/python3
"""Compare a JSON result with its reference file: the same keys, equal
strings and booleans, numbers within a relative OR an absolute tolerance
(as numdiff -r/-a). Keys named by --ignore (at any depth) are left out (the
provenance: version, revision, creation time).

    compare_json.py EXPECTED ACTUAL [-r REL] [-a ABS] [--ignore KEY]...

With COCOA_UPDATE_REFERENCES=1 (tools/update-references) ACTUAL is copied
over EXPECTED if they differ beyond the tolerance (or EXPECTED is missing)
instead of failing. Exit 0 if they agree, 1 with every difference listed."""
import argparse
import json
import os
import shutil
import sys


def differences(want, got, rel, abs_, ignore, where=""):
    """Yield a line for each difference between two decoded JSON values."""
    if isinstance(want, dict) and isinstance(got, dict):
        for k in sorted(set(want) | set(got)):
            if k in ignore:
                continue
            path = f"{where}/{k}"
            if k not in got:
                yield f"{path}: missing (expected {want[k]!r})"
            elif k not in want:
                yield f"{path}: not in the reference (got {got[k]!r})"
            else:
                yield from differences(want[k], got[k], rel, abs_, ignore, path)
    elif isinstance(want, list) and isinstance(got, list):
        if len(want) != len(got):
            yield f"{where}: {len(got)} items, expected {len(want)}"
        for i, (a, b) in enumerate(zip(want, got)):
            yield from differences(a, b, rel, abs_, ignore, f"{where}[{i}]")
    elif (isinstance(want, (int, float)) and isinstance(got, (int, float))
          and not isinstance(want, bool) and not isinstance(got, bool)):
        d = abs(got - want)
        if not (d <= abs_ or d <= rel * abs(want)):
            r = d / abs(want) if want else float("inf")
            yield f"{where}: {got!r}, expected {want!r} (relative difference {r:.3g})"
    elif want != got:
        yield f"{where}: {got!r}, expected {want!r}"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("expected")
    ap.add_argument("actual")
    ap.add_argument("-r", type=float, default=0.0, help="relative tolerance")
    ap.add_argument("-a", type=float, default=0.0, help="absolute tolerance")
    ap.add_argument("--ignore", action="append", default=[], help="key left out")
    a = ap.parse_args()
    try:
        got = json.load(open(a.actual))
    except (OSError, ValueError) as e:
        sys.exit(f"FAIL: cannot read {a.actual}: {e}")
    update = os.environ.get("COCOA_UPDATE_REFERENCES") == "1"
    try:
        want = json.load(open(a.expected))
    except (OSError, ValueError) as e:
        if not update:
            sys.exit(f"FAIL: cannot read the reference {a.expected}: {e}")
        want = None
    diff = list(differences(want, got, a.r, a.a, set(a.ignore))) if want is not None else ["new"]
    if update and diff:
        os.makedirs(os.path.dirname(os.path.abspath(a.expected)), exist_ok=True)
        shutil.copyfile(a.actual, a.expected)
        print(f"updated: {a.expected}")
        return
    for line in diff:
        print("differs: " + line)
    if diff:
        sys.exit(f"FAIL: {a.actual} differs from {a.expected} beyond -r {a.r} -a {a.a} "
                 f"({len(diff)} values); if a physics change is meant to move it, "
                 "run tools/update-references")
    print(f"ok: {a.actual} matches {a.expected} within -r {a.r} -a {a.a}")


if __name__ == "__main__":
    main()
