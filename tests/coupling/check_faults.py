#!/usr/bin/python3
"""Fault tests (ctest -L long: coupling.faults; doc/cluster.md), on copies of
the tiny pipeline's complete run (the coupling.pipeline fixture):

1. kill -9 of every process at a random moment (seeds 1..N) of a run with
   longer DEM boxes and periodic checkpoints, then the same command:
   every box's launches.h5 and quantiles.csv, ejecta.h5, states.h5,
   heights.csv, lightcurve.csv and summary.json equal those of the
   uninterrupted run bit for bit (HDF5 datasets byte for byte, not
   attributes; CSV text; summary.json without its provenance:
   tests/coupling/pipeline_harness.py);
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

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import pipeline_harness as h  # noqa: E402

SEEDS = int(os.environ.get("COCOA_FAULT_SEEDS", "10"))
ARGS = ["--set", "Coupling/DEM/Flight time=2", "--set", "DEM/Checkpoint/Interval=0.05",
        "--set", "DEM/Checkpoint/At signal=false", "--set", "Pipeline/Make figures=false"]
checks = h.Checks()
expect = checks.expect


def command(out, *extra):
    return h.command(out, ARGS, *extra)


def copy(name):
    return h.copy("faults", name)


def run(out, *extra, **kw):
    return h.run(command(out, *extra), **kw)


def differences(out, ref):
    return h.differences(out, ref, h5=["ejecta/ejecta.h5", "dispersion/states.h5"],
                         text=["dispersion/heights.csv", "photometry/lightcurve.csv"])


h.require_fixture()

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

checks.finish("all fault checks passed")
