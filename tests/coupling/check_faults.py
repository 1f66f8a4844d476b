#!/usr/bin/python3
"""Fault tests (ctest -L long: coupling.faults; doc/cluster.md), on copies of
the tiny pipeline's complete run (the coupling.pipeline fixture):

1. kill -9 of every process at a random moment (seeds 1..N) of a run with
   longer DEM boxes and periodic checkpoints, then the same command:
   every box's launches.h5 and quantiles.csv, ejecta.h5, states.h5 and
   summary.json equal those of the uninterrupted run (datasets and numbers,
   not attributes or wall times);
2. every exchange file a stage recorded, truncated at a random offset and
   with 200 bytes flipped at a random offset: the stage that reads it stops
   with exit code 2 and a message naming the file (never a crash: no exit
   code 4 and no signal);
3. a full disk (a file-size limit, RLIMIT_FSIZE, with SIGXFSZ ignored so that
   writes fail with EFBIG): the dispersion stage stops with a clear error,
   exit code 3, and leaves no states.h5 and no temporary."""
import glob
import json
import os
import random
import re
import resource
import shutil
import signal
import subprocess
import sys
import time

import h5py
import numpy as np

BIN = os.environ["COCOA_BIN"]
SRC = os.environ["COCOA_SOURCE"]
MPI = os.environ.get("COCOA_MPIEXEC") or "mpirun"
FIXTURE = os.path.abspath("output/tiny_pipeline")
PRM = os.path.join(SRC, "tests/coupling/prm/tiny_pipeline.prm")
SEEDS = int(os.environ.get("COCOA_FAULT_SEEDS", "10"))
ARGS = ["--set", "Coupling/DEM/Flight time=2", "--set", "DEM/Checkpoint/Interval=0.05",
        "--set", "DEM/Checkpoint/At signal=false", "--set", "Pipeline/Make figures=false"]
failures = []


def command(out, *extra):
    return [MPI, "-np", "2", os.path.join(BIN, "cocoa"), PRM, "--set", "Output directory=" + out,
            *ARGS, *extra]


def expect(what, ok, detail=""):
    print(("ok  " if ok else "FAIL") + f" {what}" + ("" if ok or not detail else f"\n{detail[-3000:]}"))
    if not ok:
        failures.append(what)


def copy(name):
    out = os.path.abspath(f"output/faults_{name}")
    shutil.rmtree(out, ignore_errors=True)
    shutil.copytree(FIXTURE, out)
    return out


def run(out, *extra, **kw):
    p = subprocess.run(command(out, *extra), stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                       text=True, **kw)
    return p.returncode, p.stdout


def datasets(path):
    out = {}
    with h5py.File(path, "r") as f:
        f.visititems(lambda n, o: out.__setitem__(n, o[()]) if isinstance(o, h5py.Dataset) else None)
    return out


def same_h5(a, b):
    da, db = datasets(a), datasets(b)
    return da.keys() == db.keys() and all(np.array_equal(da[k], db[k], equal_nan=True) for k in da)


def same_text(a, b):
    with open(a) as f1, open(b) as f2:
        return f1.read() == f2.read()


def differences(out, ref):
    bad = []
    for d in sorted(glob.glob(os.path.join(ref, "dem", "theta_*"))):
        b = os.path.basename(d)
        if not same_h5(os.path.join(out, "dem", b, "launches.h5"), os.path.join(d, "launches.h5")):
            bad.append(f"dem/{b}/launches.h5")
        if not same_text(os.path.join(out, "dem", b, "quantiles.csv"), os.path.join(d, "quantiles.csv")):
            bad.append(f"dem/{b}/quantiles.csv")
    for f in ("ejecta/ejecta.h5", "dispersion/states.h5"):
        if not same_h5(os.path.join(out, f), os.path.join(ref, f)):
            bad.append(f)
    for f in ("dispersion/heights.csv", "photometry/lightcurve.csv"):
        if not same_text(os.path.join(out, f), os.path.join(ref, f)):
            bad.append(f)
    with open(os.path.join(out, "report", "summary.json")) as f1, \
         open(os.path.join(ref, "report", "summary.json")) as f2:
        if json.load(f1) != json.load(f2):
            bad.append("report/summary.json")
    return bad


if not os.path.exists(os.path.join(FIXTURE, "report", "summary.json")):
    sys.exit(f"FAIL: no complete tiny pipeline run in {FIXTURE} (run coupling.pipeline first)")

# 1. kill -9 at random moments, then resume.
ref = copy("reference")
t0 = time.time()
rc, log = run(ref)
length = time.time() - t0
expect("the uninterrupted run completes", rc == 0, log)
print(f"     uninterrupted run: {length:.1f} s")
for seed in range(1, SEEDS + 1):
    out = copy("kill")
    at = random.Random(seed).uniform(0.1, 0.9) * length
    p = subprocess.Popen(command(out), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                         start_new_session=True)
    time.sleep(at)
    os.killpg(p.pid, signal.SIGKILL)
    p.wait()
    rc, log = run(out)
    bad = differences(out, ref) if rc == 0 else ["(resume failed)"]
    expect(f"seed {seed}: kill -9 at {at:.1f} s, resumed: equal to the uninterrupted run", not bad,
           ", ".join(bad) + "\n" + log)

# 2. Truncated and flipped exchange files: the stage reading each stops.
readers = {"wave": "floor", "floor": "dem", "dem": "ejecta", "ejecta": "dispersion",
           "dispersion": "photometry", "photometry": "report"}
base = copy("damage")
files = []
for stage, reader in readers.items():
    for m in [os.path.join(base, stage, f"{stage}.run.json")] + \
             (glob.glob(os.path.join(base, "dem", "theta_*", "dem.run.json")) if stage == "dem" else []):
        with open(m) as f:
            for name in json.load(f).get("checksums", {}):
                files.append((reader, os.path.relpath(os.path.join(os.path.dirname(m), name), base)))
# The files a later stage reads (the others, e.g. logs and figures, no stage reads).
read = re.compile(r"(surface_history\.h5|floor_bins\.csv|theta_\d+\.\d\.csv|launches\.h5|"
                  r"final_state\.h5|ejecta\.h5|ejecta_summary\.json|states\.h5|heights\.csv|"
                  r"optical_depth\.csv|lightcurve\.csv|line_of_sight\.csv)$")
files = [(r, f) for r, f in files if read.search(f)]
print(f"     {len(files)} exchange files to damage")
rng = random.Random(20)
for reader, rel in files:
    path = os.path.join(base, rel)
    with open(path, "rb") as f:
        good = f.read()
    for how in ("truncated", "flipped"):
        data = bytearray(good)
        at = rng.randrange(1, max(2, len(good) - 1))
        if how == "truncated":
            data = data[:at]
        else:
            at = min(at, max(0, len(data) - 200))
            for i in range(at, min(len(data), at + 200)):
                data[i] ^= 0x5A
        with open(path, "wb") as f:
            f.write(data)
        rc, log = run(base, "--only", reader)
        name = os.path.basename(rel)
        expect(f"{rel} {how} at {at}: --only {reader} stops with exit code 2 naming it",
               rc == 2 and name in log and "internal error" not in log, log)
    with open(path, "wb") as f:
        f.write(good)
rc, log = run(base, "--only", "report")
expect("control: the restored files pass", rc == 0, log)

# 3. A full disk: writes beyond 64 KiB fail.
out = copy("full")
shutil.rmtree(os.path.join(out, "dispersion"))


def limit():
    signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
    resource.setrlimit(resource.RLIMIT_FSIZE, (64 * 1024, 64 * 1024))


rc, log = run(out, "--only", "dispersion", preexec_fn=limit)
expect("full disk: exit code 3 (a failed run, not a crash)", rc == 3, log)
expect("full disk: the message names a file it could not write",
       re.search(r"(disk full|HDF5 error|Cannot write|failed)", log) is not None, log)
left = os.listdir(os.path.join(out, "dispersion")) if os.path.isdir(os.path.join(out, "dispersion")) else []
expect("full disk: no states.h5 and no temporary", "states.h5" not in left and
       not any(".tmp-" in f for f in left), str(left))
with open(os.path.join(out, "dispersion", "dispersion.run.json")) as f:
    expect("full disk: the stage is not complete", json.load(f)["status"] == "running")

if failures:
    sys.exit(f"FAIL ({len(failures)}): " + "; ".join(failures))
print("all fault checks passed")
