"""Launches recorded without flying (issue 19): a box run with launch
removal (clusters that left the bed recorded and taken out, the run ended
once the floor stopped and the bed came to rest) gives the launch statistics
of the same box flown to the end: lofted fraction and the mass-weighted
launch-speed quantiles p10, p50, p90 within 2 %, while it ends before the
full flight's end time; and
with removal, 1 and 2 threads give bit-identical launches.

Run by ctest with COCOA_BIN and COCOA_SOURCE set."""
import os
import re
import shutil
import subprocess
import sys
import time

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.environ["COCOA_SOURCE"], "tools"))
from dem_launch_stats import launch_statistics  # noqa: E402

BIN = os.path.join(os.environ["COCOA_BIN"], "cocoa-dem")
PRM = os.path.join(os.environ["COCOA_SOURCE"], "tests/dem/prm/removal_box.prm")
WORK = os.path.abspath("launch_removal")
TOL = 0.02


def run(out, *sets):
    args = [BIN, PRM, "--set", f"Output directory={out}"]
    for s in sets:
        args += ["--set", s]
    t0 = time.time()
    r = subprocess.run(args, check=True, stdout=subprocess.PIPE, text=True)
    run.log = r.stdout
    return time.time() - t0


shutil.rmtree(WORK, ignore_errors=True)
os.makedirs(WORK)
packing_dir = os.path.join(WORK, "packing")
run(packing_dir, "DEM/Packing/Stop after packing=true")
packing = "DEM/Packing/File=" + os.path.join(packing_dir, "packing.h5")

full_dir, rem_dir, rem2_dir = (os.path.join(WORK, n) for n in ("full", "removal", "removal_2threads"))
wall_full = run(full_dir, packing)
wall_rem = run(rem_dir, packing, "DEM/Launch removal/Enabled=true")
m = re.search(r"launch removal: (\d+) grains taken out", run.log)
removed = int(m.group(1)) if m else 0
run(rem2_dir, packing, "DEM/Launch removal/Enabled=true", "DEM/Threads=2")
full, rem = launch_statistics(full_dir), launch_statistics(rem_dir)
ok = True
print(f"full flight: {full}\nremoval:     {rem}")
print(f"wall time: full flight {wall_full:.1f} s, removal {wall_rem:.1f} s "
      f"(simulated {full['end_time_s']:.3g} s and {rem['end_time_s']:.3g} s)")
print(f"lofted fraction of the full flight: {full['fraction']:.3f}")
for key in ("fraction", "speed_p10", "speed_p50", "speed_p90"):
    e = abs(rem[key] / full[key] - 1)
    good = e <= TOL
    ok &= good
    print(f"{'ok' if good else 'FAIL'}: {key}: removal {rem[key]:.5g}, full flight "
          f"{full[key]:.5g}, relative difference {e:.4f} (tolerance {TOL})")
print(f"{'ok' if removed > 0 else 'FAIL'}: {removed} grains taken out of the bed")
ok &= removed > 0
if not rem["end_time_s"] < full["end_time_s"]:
    print("FAIL: the run with removal did not end early")
    ok = False
with h5py.File(os.path.join(rem_dir, "launches.h5")) as a, h5py.File(
        os.path.join(rem2_dir, "launches.h5")) as b:
    same = all(np.array_equal(a[k][()], b[k][()]) for k in ("grain_id", "velocity_m_s", "launch_time_s"))
print(f"{'ok' if same else 'FAIL'}: removal with 1 and 2 threads: bit-identical launches")
ok &= same
sys.exit(0 if ok else 1)
