"""The DEM aggregate stops cleanly at SIGTERM (issue 20, item 2), on
tests/dem/prm/tiny_aggregate.prm run to 3 s with a checkpoint every 0.5 s:

1. SIGTERM after the first periodic checkpoint (so at a non-periodic point):
   exit code 143, the message names the checkpoint written at the signal,
   no temporary (*.tmp-*) is left and no result file (final_state.h5) is
   written (interrupted.json is the pipeline's, `cocoa`: not written by
   cocoa-dem);
2. the same command completes (exit 0) from that checkpoint;
3. its outputs equal the uninterrupted run's. The checkpoint at the signal
   makes the resumed run rebuild its neighbour list at another step than
   the uninterrupted run (as for the DEM box, doc/cluster.md), which moves
   the grains at round-off at most; measured: bit for bit (every dataset of
   surface_history.h5, final_state.h5, cross_section.h5 and projectile.csv).
   Should a change make them differ, they must agree to RTOL relative (of
   each dataset's largest magnitude; the rubble pile is not chaotic over
   3 s), and the difference is printed.

Run by ctest: check_aggregate_signal.py (COCOA_BIN, COCOA_SOURCE set)."""
import glob
import os
import shutil
import signal
import subprocess
import sys
import time

import h5py
import numpy as np

import dem_harness as h

SRC = os.environ["COCOA_SOURCE"]
PRM = os.path.join(SRC, "tests/dem/prm/tiny_aggregate.prm")
WORK = os.path.abspath("aggregate_signal")
RTOL = 1e-9
check = h.check


def command(out, *sets):
    return h.command(PRM, out, *sets)


def run(out, *sets):
    return h.run(PRM, out, *sets)


shutil.rmtree(WORK, ignore_errors=True)
os.makedirs(WORK)
pack_dir = os.path.join(WORK, "packing")
run(pack_dir, "DEM/Packing/Stop after packing=true")
sets = ["DEM/Packing/File=" + os.path.join(pack_dir, "packing.h5"),
        "DEM/Checkpoint/Interval=0.5", "DEM/Aggregate/Time/End time=3"]
full, sig = os.path.join(WORK, "full"), os.path.join(WORK, "signalled")
run(full, *sets)

# 1. SIGTERM mid-run.
proc = subprocess.Popen(command(sig, *sets), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
deadline = time.time() + 300
while not os.path.exists(os.path.join(sig, "checkpoint.h5")) and time.time() < deadline:
    time.sleep(0.005)
time.sleep(0.2)
proc.send_signal(signal.SIGTERM)
out, err = proc.communicate()
if proc.returncode == 0:
    check(False, "the run finished before the signal; the test proves nothing")
    sys.exit(1)
print(err.strip()[-1000:])
check(proc.returncode == 143, f"exit code {proc.returncode} = 143 at SIGTERM")
check(("checkpoint written to " + os.path.join(sig, "checkpoint.h5")) in err,
      "the message names the checkpoint written at the signal")
left = glob.glob(os.path.join(sig, "**", "*.tmp-*"), recursive=True)
check(not left, f"no temporary left ({left})")
check(not os.path.exists(os.path.join(sig, "final_state.h5")), "no result file written")

# 2. The same command completes.
log = run(sig, *sets)
check("resuming from" in log, "the rerun resumes from the checkpoint")

# 3. Its outputs against the uninterrupted run's.
identical, worst = True, 0.0
for name in ["surface_history.h5", "final_state.h5", "cross_section.h5"]:
    with h5py.File(os.path.join(full, name)) as fa, h5py.File(os.path.join(sig, name)) as fb:
        def visit(key, obj):
            global identical, worst
            if not isinstance(obj, h5py.Dataset) or obj.dtype.kind not in "fiu":
                return
            a, b = np.asarray(obj[()], dtype=float), np.asarray(fb[key][()], dtype=float)
            if a.shape != b.shape or not np.array_equal(np.isnan(a), np.isnan(b)):
                print(f"  {name} '{key}': shape or NaNs differ")
                identical, worst = False, np.inf
                return
            if not np.array_equal(a, b, equal_nan=True):
                identical = False
                m = np.isfinite(a)
                scale = max(np.max(np.abs(a[m])), 1e-300) if m.any() else 1
                d = float(np.max(np.abs(a[m] - b[m]))) / scale if m.any() else 0
                print(f"  {name} '{key}' differs by {d:.3e} of its largest magnitude")
                worst = max(worst, d)
        fa.visititems(visit)
with open(os.path.join(full, "projectile.csv")) as f1, open(os.path.join(sig, "projectile.csv")) as f2:
    pa, pb = np.loadtxt(f1, delimiter=",", skiprows=1), np.loadtxt(f2, delimiter=",", skiprows=1)
if not np.array_equal(pa, pb):
    identical = False
    d = float(np.max(np.abs(pa - pb) / np.maximum(np.max(np.abs(pa), axis=0), 1e-300)))
    print(f"  projectile.csv differs by {d:.3e} of a column's largest magnitude")
    worst = max(worst, d)
if identical:
    check(True, "resumed after the signal vs uninterrupted: bit for bit")
else:
    check(worst <= RTOL, f"resumed after the signal vs uninterrupted: within {worst:.3e} <= {RTOL:g} "
          "relative (the neighbour-list rebuild at the signal's checkpoint)")
sys.exit(0 if h.ok else 1)
