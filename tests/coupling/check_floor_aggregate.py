#!/usr/bin/python3
"""Coupling/Floor/Source = aggregate (issue 17, item 6; ctest
coupling.floor_aggregate): the tiny pipeline fed by a tiny DEM aggregate
(tests/dem/prm/tiny_aggregate.prm) instead of its wave stage.

1. the pipeline runs without its wave stage and writes floor tables in the
   wave source's format: one bin per 30 deg band, each with the grains whose
   theta falls in it (counted; they add up to the aggregate's shallow
   receivers), its peak time that of the pointwise median computed here from
   surface_history.h5, tables that start at rest;
2. the DEM stage reads them (every bin marked run_dem has its box);
3. the aggregate rerun with other content makes the floor stage out of
   date (its identity covers the aggregate's files), and it reruns;
4. before any work, the pipeline refuses an aggregate run with missing
   receivers, of another body, a missing folder, or a band without a
   grain, naming the file; --only wave is refused.
The tiny aggregate's floor pulses (1 mm/s at most, cut by its 0.3 s record
and held) launch no grain from the tiny DEM boxes, so the chain is not run
past the DEM here (doc/cross_validation.md has a run to the light curve)."""
import glob
import json
import os
import re
import shutil
import subprocess
import sys

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.environ["COCOA_SOURCE"], "tools"))
from cocoapy import read_csv  # noqa: E402

BIN = os.environ["COCOA_BIN"]
SRC = os.environ["COCOA_SOURCE"]
MPI = os.environ.get("COCOA_MPIEXEC") or "mpirun"
WORK = os.path.abspath("floor_aggregate")
AGG = os.path.join(WORK, "aggregate")
OUT = os.path.join(WORK, "pipeline")
DEPTH, WIDTH = 14, 30
failures = []


def check(cond, what):
    print(("ok  " if cond else "FAIL") + " " + what)
    if not cond:
        failures.append(what)


def aggregate(*sets):
    cmd = [os.path.join(BIN, "cocoa-dem"), os.path.join(SRC, "tests/dem/prm/tiny_aggregate.prm"),
           "--overwrite", "--set", "Output directory=" + AGG,
           "--set", f"DEM/Aggregate/Receivers/Depth={DEPTH}"]
    for s in sets:
        cmd += ["--set", s]
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if p.returncode != 0:
        print(p.stdout[-3000:])
        sys.exit("FAIL: the tiny aggregate did not run")


def pipeline(*args, run=AGG, ok=True):
    cmd = [MPI, "-np", "2", os.path.join(BIN, "cocoa"), os.path.join(SRC, "tests/coupling/prm/tiny_pipeline.prm"),
           "--set", "Output directory=" + OUT, "--set", "Coupling/Floor/Source=aggregate",
           "--set", "Coupling/Floor/Aggregate/Run=" + run,
           "--set", f"Coupling/Floor/Aggregate/Bin width={WIDTH}",
           "--set", f"Coupling/Floor/Aggregate/Receiver depth={DEPTH}", *args]
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if ok and p.returncode != 0:
        print(p.stdout[-5000:])
        sys.exit(f"FAIL: cocoa {' '.join(args)} exited with {p.returncode}")
    return p


def started(log):
    return [s for s in ["wave", "floor", "dem", "ejecta", "dispersion", "photometry", "report"]
            if f"cocoa: stage {s} starts" in log]


shutil.rmtree(WORK, ignore_errors=True)
os.makedirs(WORK)
aggregate()
log = first = pipeline("--only", "floor").stdout
check("cocoa: stage wave is not run: Coupling/Floor/Source = aggregate" in log, "the wave stage is not run")
check(not os.path.exists(os.path.join(OUT, "wave")), "no wave folder")
check(started(log) == ["floor"], f"--only floor runs the floor stage: {started(log)}")

# 1. The floor tables against the aggregate's receivers.
with h5py.File(os.path.join(AGG, "surface_history.h5"), "r") as f:
    t = f["time"][:]
    theta = f["receivers/theta_deg"][:]
    depth = f["receivers/depth"][:]
    vr = f["radial/velocity"][:]
bins = read_csv(os.path.join(OUT, "floor", "floor_bins.csv"))
n = int(180 / WIDTH)
check(len(bins["theta_deg"]) == n, f"{len(bins['theta_deg'])} bins of {WIDTH} deg")
check(np.allclose(bins["theta_low_deg"], WIDTH * np.arange(n)) and
      np.allclose(bins["theta_high_deg"], WIDTH * np.arange(1, n + 1)) and
      np.allclose(bins["theta_deg"], WIDTH * (np.arange(n) + 0.5)), "bands of fixed width, theta at their centres")
shallow = depth <= DEPTH
k = np.minimum((theta / WIDTH).astype(int), n - 1)
counts = np.array([np.sum(shallow & (k == b)) for b in range(n)])
check(np.array_equal(bins["n_receivers"].astype(int), counts) and counts.min() >= 1,
      f"receivers per band {counts.tolist()} of {len(theta)} ({int(shallow.sum())} at most {DEPTH} m deep)")
peak_ok = True
for b in range(n):
    med = np.median(vr[:, shallow & (k == b)], axis=1)
    peak_ok &= abs(t[np.argmax(np.abs(med))] - bins["peak_time_s"][b]) < 1e-9 * t[-1]  # CSV digits
check(peak_ok, "each bin's peak time is that of its grains' pointwise median")
tables_ok = True
for th in bins["theta_deg"]:
    tab = os.path.join(OUT, "floor", "theta_%05.1f.csv" % th)
    with open(tab) as f:
        tables_ok &= f.readline().strip() == "time_s,displacement_m,velocity_m_s"
    tab = read_csv(tab)
    tables_ok &= tab["velocity_m_s"][0] == 0 and tab["displacement_m"][0] == 0
check(tables_ok, "one table per bin in the DEM's format, starting at rest")
with open(os.path.join(OUT, "floor", "floor_summary.json")) as f:
    fs = json.load(f)
check(fs["source"] == "aggregate" and fs["aggregate_run"] == AGG, "floor_summary.json names the source")
check(abs(fs["max_peak_vr_m_s"] - vr.max()) <= 1e-12 * abs(vr.max()),
      f"floor_summary.json: max peak v_r {fs['max_peak_vr_m_s']:.4g} m/s, the aggregate's")

# 2. The DEM stage reads the tables (its earlier stage, the floor, is up to
# date: the aggregate's content hash is stable).
log = pipeline("--only", "dem").stdout
run_dem = [th for th, r in zip(bins["theta_deg"], bins["run_dem"]) if r]
boxes = glob.glob(os.path.join(OUT, "dem", "theta_*", "quantiles.csv"))
check(started(log) == ["dem"] and len(run_dem) > 0 and len(boxes) == len(run_dem),
      f"--only dem: {len(boxes)} DEM boxes driven by the tables of the {len(run_dem)} bins to run")

# 3. The aggregate rerun with other content: the floor is no longer up to
# date (its run identity covers the aggregate's files).
aggregate("DEM/Aggregate/Receivers/Sample interval=3e-3")
p = pipeline("--only", "dem", ok=False)
check(p.returncode != 0 and "the earlier stage 'floor' is not complete and up to date" in p.stdout,
      "a changed aggregate makes the floor stage out of date")
log = pipeline("--only", "floor").stdout
def samples(log):
    m = re.search(r"floor: \d+ receivers, (\d+) samples", log)
    return int(m.group(1)) if m else -1


check(started(log) == ["floor"] and samples(log) < samples(first),
      f"and the floor stage reruns on it ({samples(first)} samples before, {samples(log)} now)")

# 4. Refused before any work, naming the file.
bad = os.path.join(WORK, "no_receivers")
os.makedirs(bad)
shutil.copy(os.path.join(AGG, "system.json"), bad)
shutil.copy(os.path.join(AGG, "surface_history.h5"), bad)  # without the aggregate's manifest
with h5py.File(os.path.join(bad, "surface_history.h5"), "a") as f:
    del f["receivers"]
p = pipeline(run=bad, ok=False)
check(p.returncode != 0 and f"'{bad}/surface_history.h5' has no dataset 'receivers/theta_deg'" in p.stdout
      and "Coupling/Floor/Aggregate/Run" in p.stdout and started(p.stdout) == [],
      "an aggregate run without receivers is refused before any work, naming the file")
p = pipeline("--set", "System/Dimorphos/Radius=90", ok=False)
check(p.returncode != 0 and f"'{AGG}/system.json' was made for another body" in p.stdout
      and "System/Dimorphos/Radius" in p.stdout and started(p.stdout) == [],
      "an aggregate of another body is refused before any work, naming the file")
p = pipeline(run=os.path.join(WORK, "missing"), ok=False)
check(p.returncode != 0 and "does not exist" in p.stdout and started(p.stdout) == [],
      "a missing aggregate folder is refused")
p = pipeline("--set", "Coupling/Floor/Aggregate/Bin width=1", ok=False)
check(p.returncode != 0 and f"'{AGG}/surface_history.h5': no receiver at most {DEPTH} m deep has its theta in the bin" in p.stdout
      and started(p.stdout) == [], "a band without a grain (1 deg bands) is refused before any work, naming the file")
p = pipeline("--only", "wave", ok=False)
check(p.returncode != 0 and "--only wave: the stage 'wave' is not part of this run" in p.stdout,
      "--only wave is refused with the aggregate source")
if failures:
    sys.exit("FAIL: " + "; ".join(failures))
print("all floor-from-aggregate checks passed")
