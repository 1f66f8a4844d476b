#!/usr/bin/python3
"""Every JSON and HDF5 file of a pipeline run says which code made it
(issue 21, src/common/provenance.h): each .json is strict JSON (no NaN or
Infinity, which json.dump writes by default and other readers refuse), an
object whose member "provenance" holds cocoa_version, cocoa_revision,
parameters_hash and created_utc; each .h5 has these as root attributes.
The files written by tools/ (report/residuals.json) included. Fails if a
file lacks them, or if fewer files than MIN_FILES of each kind were found.
usage: check_provenance_files.py RUN_DIR [MIN_FILES]"""
import json
import os
import re
import sys

import h5py

KEYS = ("cocoa_version", "cocoa_revision", "parameters_hash", "created_utc")
UTC = re.compile(r"^\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ$")
root = sys.argv[1]
minimum = int(sys.argv[2]) if len(sys.argv) > 2 else 10
failures, counts = [], {"json": 0, "h5": 0}


def refuse(constant):
    raise ValueError(f"'{constant}' is not JSON")


def complete(p, where):
    missing = [k for k in KEYS if not str(p.get(k, "")).strip()]
    if missing:
        failures.append(f"{where}: no {', '.join(missing)}")
    elif not UTC.match(str(p["created_utc"])):
        failures.append(f"{where}: created_utc '{p['created_utc']}' is not YYYY-MM-DDTHH:MM:SSZ")


for d, _, files in os.walk(root):
    for name in sorted(files):
        path = os.path.join(d, name)
        rel = os.path.relpath(path, root)
        if name.endswith(".json"):
            counts["json"] += 1
            try:
                with open(path) as f:
                    j = json.load(f, parse_constant=refuse)
            except ValueError as e:
                failures.append(f"{rel}: not strict JSON ({e})")
                continue
            if not isinstance(j, dict) or not isinstance(j.get("provenance"), dict):
                failures.append(f"{rel}: no object 'provenance'")
                continue
            complete(j["provenance"], rel)
        elif name.endswith(".h5"):
            counts["h5"] += 1
            with h5py.File(path, "r") as f:
                attrs = {k: (v.decode() if isinstance(v, bytes) else v) for k, v in f.attrs.items()}
            complete(attrs, rel)

for f in failures:
    print("FAIL " + f)
for kind, n in counts.items():
    print(f"{'ok  ' if n >= minimum else 'FAIL'} {n} .{kind} files checked (at least {minimum})")
    if n < minimum:
        failures.append(kind)
print(f"{len(failures)} failure(s)" if failures else "ok: every JSON and HDF5 file carries its provenance")
sys.exit(1 if failures else 0)
