"""Launches recorded without flying (issue 19): a box run with launch
removal (clusters that left the bed recorded and taken out, the run ended
once the floor's motion was over and the bed came to rest in the floor's
frame) gives the launch statistics of the same box flown to the end: lofted
fraction and the mass-weighted launch-speed quantiles p10, p50, p90 within
2 %, while it ends before the full flight's end time. Two boxes:

- "pulse": tests/dem/prm/removal_box.prm as it is (a sin^2 pulse that lofts
  the top of the bed, Dimorphos' gravity); with removal, 1 and 2 threads
  give bit-identical launches;
- "held table": the same box under g = 10 m/s^2 driven by a table that
  raises the floor, decelerates it to HOLD_SPEED (lofting the top of the
  bed, the rest landing back) and ends with the floor still moving at
  HOLD_SPEED, as a pulse cut by the end of the wave record does
  (`Truncated pulse end = hold`). In the box's frame the bed that stays
  keeps 1/2 M HOLD_SPEED^2 for ever; in the floor's frame it comes to rest,
  so the run must end within SOON s of the table's end (the full flight
  runs HELD_END - TABLE_END past it).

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

# The held table [s, m/s]: the floor accelerates to RISE_SPEED over RISE (sin^2
# in velocity), decelerates to HOLD_SPEED over BRAKE (cos^2; peak deceleration
# (RISE_SPEED - HOLD_SPEED) pi / (2 BRAKE) = 3.7 g), then moves uniformly until
# TABLE_END, where the table ends.
GRAVITY = 10.0
RISE, RISE_SPEED = 0.1, 1.5
BRAKE, HOLD_SPEED = 0.03, 0.8
TABLE_END = 0.2
HELD_END = 1.5
SOON = 0.5


def held_table(path, interval=1e-4):
    """Write the held table (time_s, displacement_m, velocity_m_s), exact
    integrals of the velocity."""
    t = np.arange(0, TABLE_END + 0.5 * interval, interval)
    u, h = np.empty_like(t), np.empty_like(t)
    a = t <= RISE
    u[a] = 0.5 * RISE_SPEED * (1 - np.cos(np.pi * t[a] / RISE))
    h[a] = 0.5 * RISE_SPEED * (t[a] - RISE / np.pi * np.sin(np.pi * t[a] / RISE))
    h1 = 0.5 * RISE_SPEED * RISE
    b = (t > RISE) & (t <= RISE + BRAKE)
    s = t[b] - RISE
    du = RISE_SPEED - HOLD_SPEED
    u[b] = HOLD_SPEED + 0.5 * du * (1 + np.cos(np.pi * s / BRAKE))
    h[b] = h1 + HOLD_SPEED * s + 0.5 * du * (s + BRAKE / np.pi * np.sin(np.pi * s / BRAKE))
    h2 = h1 + HOLD_SPEED * BRAKE + 0.5 * du * BRAKE
    c = t > RISE + BRAKE
    u[c] = HOLD_SPEED
    h[c] = h2 + HOLD_SPEED * (t[c] - RISE - BRAKE)
    with open(path, "w") as f:
        f.write("time_s,displacement_m,velocity_m_s\n")
        for row in zip(t, h, u):
            f.write("%.10g,%.10g,%.10g\n" % row)


def run(out, *sets):
    args = [BIN, PRM, "--set", f"Output directory={out}"]
    for s in sets:
        args += ["--set", s]
    t0 = time.time()
    r = subprocess.run(args, check=True, stdout=subprocess.PIPE, text=True)
    run.log = r.stdout
    return time.time() - t0


def compare(name, sets, threads):
    """Pack, fly to the end, run with removal (and with 2 threads if
    @p threads); the checks common to both boxes. Returns (ok, full, rem)."""
    work = os.path.join(WORK, name)
    os.makedirs(work)
    packing_dir = os.path.join(work, "packing")
    run(packing_dir, *sets, "DEM/Packing/Stop after packing=true")
    sets = list(sets) + ["DEM/Packing/File=" + os.path.join(packing_dir, "packing.h5")]
    full_dir, rem_dir, rem2_dir = (os.path.join(work, n) for n in ("full", "removal", "removal_2threads"))
    wall_full = run(full_dir, *sets)
    wall_rem = run(rem_dir, *sets, "DEM/Launch removal/Enabled=true")
    m = re.search(r"launch removal: (\d+) grains taken out", run.log)
    removed = int(m.group(1)) if m else 0
    full, rem = launch_statistics(full_dir), launch_statistics(rem_dir)
    ok = True
    print(f"[{name}] full flight: {full}\n[{name}] removal:     {rem}")
    print(f"[{name}] wall time: full flight {wall_full:.1f} s, removal {wall_rem:.1f} s "
          f"(simulated {full['end_time_s']:.3g} s and {rem['end_time_s']:.3g} s)")
    print(f"[{name}] lofted fraction of the full flight: {full['fraction']:.3f}; "
          f"{removed} grains taken out of the bed")
    for key in ("fraction", "speed_p10", "speed_p50", "speed_p90"):
        e = abs(rem[key] / full[key] - 1)
        good = e <= TOL
        ok &= good
        print(f"{'ok' if good else 'FAIL'}: [{name}] {key}: removal {rem[key]:.5g}, full flight "
              f"{full[key]:.5g}, relative difference {e:.4f} (tolerance {TOL})")
    if not rem["end_time_s"] < full["end_time_s"]:
        print(f"FAIL: [{name}] the run with removal did not end early")
        ok = False
    if threads:
        print(f"{'ok' if removed > 0 else 'FAIL'}: [{name}] {removed} grains taken out of the bed")
        ok &= removed > 0
        run(rem2_dir, *sets, "DEM/Launch removal/Enabled=true", "DEM/Threads=2")
        with h5py.File(os.path.join(rem_dir, "launches.h5")) as a, h5py.File(
                os.path.join(rem2_dir, "launches.h5")) as b:
            same = all(np.array_equal(a[k][()], b[k][()])
                       for k in ("grain_id", "velocity_m_s", "launch_time_s"))
        print(f"{'ok' if same else 'FAIL'}: [{name}] removal with 1 and 2 threads: "
              "bit-identical launches")
        ok &= same
    return ok, full, rem


shutil.rmtree(WORK, ignore_errors=True)
os.makedirs(WORK)
ok, _, _ = compare("pulse", [], True)

table = os.path.join(WORK, "held_table.csv")
held_table(table)
held_ok, full, rem = compare("held table", [f"DEM/Gravity=0, 0, -{GRAVITY}", "DEM/Floor/Driver=table",
                                            f"DEM/Floor/Table file={table}",
                                            f"DEM/Time/End time={HELD_END}"], False)
ok &= held_ok
# The bed that stays must matter: part of it lofted, not all (else the
# energy of what stays would be nothing in either frame).
partly = 0 < full["fraction"] < 0.9
print(f"{'ok' if partly else 'FAIL'}: [held table] the full flight lofts part of the bed "
      f"({full['fraction']:.3f}), the rest rides the floor at {HOLD_SPEED} m/s")
ok &= partly
soon = rem["end_time_s"] <= TABLE_END + SOON
print(f"{'ok' if soon else 'FAIL'}: [held table] the run with removal ended at "
      f"{rem['end_time_s']:.4g} s, {rem['end_time_s'] - TABLE_END:.3g} s after its table "
      f"(at most {SOON} s; the full flight ends at {HELD_END} s)")
ok &= soon
sys.exit(0 if ok else 1)
