#!/usr/bin/python3
"""Every app's declared defaults, pinned (issue 15, item 3).

  check_print_parameters.py BIN_DIR EXPECTED_DIR

Runs each app's --print-parameters and compares its entries (full path =
default, one a line, in the printed order) with EXPECTED_DIR/<app>.txt. A
default that moves (in a struct bound to its entry, or in a declare call)
fails here, naming the entries; the run hashes and stage identities hang on
these texts. A change meant to move a default: tools/update-references BUILD
-R tools.print_parameters (COCOA_UPDATE_REFERENCES=1 writes the files), and
commit them with the change.
"""
import os
import subprocess
import sys

APPS = ["cocoa", "cocoa-dem", "cocoa-wave", "cocoa-dispersion", "cocoa-photometry"]


def entries(exe):
    out = subprocess.run([exe, "--print-parameters"], capture_output=True, text=True, check=True).stdout
    path, rows = [], []
    for line in out.splitlines():
        s = line.strip()
        if s.startswith("subsection "):
            path.append(s[len("subsection "):])
        elif s == "end":
            path.pop()
        elif s.startswith("set "):
            name, _, value = s[4:].partition("=")
            rows.append("/".join(path + [name.strip()]) + " = " + value.strip())
    return rows


def main():
    bin_dir, expected_dir = sys.argv[1], sys.argv[2]
    update = os.environ.get("COCOA_UPDATE_REFERENCES") == "1"
    failed = False
    for app in APPS:
        got = entries(os.path.join(bin_dir, app))
        ref = os.path.join(expected_dir, app + ".txt")
        if update:
            with open(ref, "w") as f:
                f.write("\n".join(got) + "\n")
            print(f"{app}: {len(got)} entries written to {ref}")
            continue
        with open(ref) as f:
            want = f.read().splitlines()
        if got == want:
            print(f"{app}: {len(got)} entries, every default as pinned")
            continue
        failed = True
        gs, ws = set(got), set(want)
        for r in want:
            if r not in gs:
                print(f"{app}: pinned but not printed: {r}")
        for r in got:
            if r not in ws:
                print(f"{app}: printed but not pinned: {r}")
        if gs == ws:
            print(f"{app}: the same entries in another order")
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
