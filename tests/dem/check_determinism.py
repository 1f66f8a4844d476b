"""Verification 5 (issue 5): the same run gives bit-identical results with 1
and 2 threads, and a run killed after a checkpoint and started again ends
exactly as an uninterrupted run.

Run by ctest with COCOA_BIN and COCOA_SOURCE set."""
import os
import shutil
import subprocess
import sys

import h5py
import numpy as np
sys.path.insert(0, os.path.join(os.environ["COCOA_SOURCE"], "tests", "tools"))
from mpi_kill import kill_after_first_checkpoint  # noqa: E402

BIN = os.path.join(os.environ["COCOA_BIN"], "cocoa-dem")
PRM = os.path.join(os.environ["COCOA_SOURCE"], "tests/dem/prm/tiny_box.prm")
WORK = os.path.abspath("determinism")


def command(out, *sets):
    args = [BIN, PRM, "--set", f"Output directory={out}"]
    for s in sets:
        args += ["--set", s]
    return args


def run(out, *sets):
    subprocess.run(command(out, *sets), check=True, stdout=subprocess.DEVNULL)


def same(a, b, what):
    qa = open(os.path.join(a, "quantiles.csv")).read()
    qb = open(os.path.join(b, "quantiles.csv")).read()
    ok = qa == qb
    with h5py.File(os.path.join(a, "final_state.h5")) as fa, h5py.File(
        os.path.join(b, "final_state.h5")
    ) as fb:
        for k in fa:
            if not np.array_equal(fa[k][()], fb[k][()]):
                print(f"FAIL {what}: final_state.h5 '{k}' differs")
                ok = False
    with h5py.File(os.path.join(a, "launches.h5")) as fa, h5py.File(
        os.path.join(b, "launches.h5")
    ) as fb:
        if not np.array_equal(fa["velocity_m_s"][()], fb["velocity_m_s"][()]):
            print(f"FAIL {what}: launches differ")
            ok = False
        n = fa["radius_m"].shape[0]
    print(("ok" if ok else "FAIL") + f": {what} ({len(qa.splitlines())} quantile rows, {n} launches)")
    return ok, n


shutil.rmtree(WORK, ignore_errors=True)
os.makedirs(WORK)
packing_dir = os.path.join(WORK, "packing")
run(packing_dir, "DEM/Packing/Stop after packing=true")
packing = "DEM/Packing/File=" + os.path.join(packing_dir, "packing.h5")

ok = True
one, two = os.path.join(WORK, "t1"), os.path.join(WORK, "t2")
run(one, packing, "DEM/Threads=1")
run(two, packing, "DEM/Threads=2")
r, n = same(one, two, "1 thread vs 2 threads")
ok &= r and n > 0

# Restart: checkpoints every 1e-4 s; kill the run after its first checkpoint.
ck = "DEM/Checkpoint/Interval=1e-4"
full, killed = os.path.join(WORK, "full"), os.path.join(WORK, "killed")
run(full, packing, ck)
# It and every process it started killed once it wrote a checkpoint.
if not kill_after_first_checkpoint(command(killed, packing, ck), killed):
    print("FAIL: the run finished before it could be killed; the test proves nothing")
    ok = False
else:
    print("ok: run killed after its first checkpoint")
    run(killed, packing, ck)
    r, _ = same(full, killed, "restarted vs uninterrupted")
    ok &= r
sys.exit(0 if ok else 1)
