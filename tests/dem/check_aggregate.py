"""Verification of the rubble-pile aggregate (issue 8) on the tiny aggregate
of tests/dem/prm/tiny_aggregate.prm (about 900 grains of radius 5-8 m with
Dimorphos' radius and mass):

1. the relaxed packing has the prescribed mass (to 1e-12) and radius (outer
   radius within R +- r_min / 2, sqrt(5/3) x gyration radius within 10 % of
   R) and is quiet (kinetic energy below the stages' threshold);
2. left alone (projectile far away) it stays bound and quiet: every grain's
   speed below 3e-5 m/s, under a third of the rise-time threshold, and no
   grain moves more than 1 mm, over 0.3 s;
3. through the impact the total momentum of aggregate + projectile is
   conserved to 1e-4 of the projectile's momentum m0 v0 (self-gravity by the
   tree is not exactly antisymmetric), the aggregate takes at least m0 v0
   and the projectile ends up moving outward (it rebounds);
4. the receiver files are read by the same reader as the wave stage's
   (common/surface_receivers.h, run on a wave result too) and by the Python
   plot helper; the receivers are the grains within 7 m of the surface;
5. 1 and 2 threads give bit-identical results, and a run killed after its
   first checkpoint and started again ends bit-identical to an
   uninterrupted one.

Run by ctest: check_aggregate.py READER_EXECUTABLE."""
import os
import shutil
import subprocess
import sys
import time

import h5py
import numpy as np

import dem_harness as h

BIN = os.environ["COCOA_BIN"]
SRC = os.environ["COCOA_SOURCE"]
PRM = os.path.join(SRC, "tests/dem/prm/tiny_aggregate.prm")
READER = sys.argv[1]
WORK = os.path.abspath("aggregate")
R, M = 84.0, 4.83e9
R_MIN = 5.0
check = h.check


def command(out, *sets):
    return h.command(PRM, out, *sets)


def run(out, *sets):
    return h.run(PRM, out, *sets)


def read_csv(path):
    with open(path) as f:
        head = f.readline().strip().split(",")
        data = np.loadtxt(f, delimiter=",", ndmin=2)
    return {h: data[:, i] for i, h in enumerate(head)}


def identical(a, b, files, what):
    same = True
    for name in files:
        with h5py.File(os.path.join(a, name)) as fa, h5py.File(os.path.join(b, name)) as fb:
            def visit(key, obj):
                nonlocal same
                if isinstance(obj, h5py.Dataset) and not np.array_equal(obj[()], fb[key][()], equal_nan=True):
                    print(f"  {name} '{key}' differs")
                    same = False
            fa.visititems(visit)
    check(same, what)


shutil.rmtree(WORK, ignore_errors=True)
os.makedirs(WORK)

# 1. The packing.
pack_dir = os.path.join(WORK, "packing")
t0 = time.time()
log = run(pack_dir, "DEM/Packing/Stop after packing=true")
print(f"packing made in {time.time() - t0:.1f} s")
print("\n".join(l for l in log.splitlines() if l.startswith("packing: aggregate")))
packing = "DEM/Packing/File=" + os.path.join(pack_dir, "packing.h5")
with h5py.File(os.path.join(pack_dir, "packing.h5")) as f:
    a = dict(f.attrs)
    n = f["radius_m"].shape[0]
    r = f["radius_m"][:]
    rho = a["grain_density_kg_m3"]
    mass = np.sum(rho * 4 / 3 * np.pi * r**3)
check(abs(mass - M) < 1e-12 * M and abs(a["mass_kg"] - M) < 1e-12 * M,
      f"mass {mass:.12g} kg = {M:g} kg")
# The body is carved at R with soft contacts; raising the stiffness lets it
# expand by the released overlaps (a fraction of a grain radius at most).
check(R - 0.5 * R_MIN <= a["outer_radius_m"] <= R + 0.5 * R_MIN,
      f"outer radius {a['outer_radius_m']:.4f} m within [R - r_min/2, R + r_min/2]")
# Carving leaves a looser shell one grain thick: with grains of r_max/R ~ 0.1
# the gyration radius is a few per cent below that of a uniform sphere.
check(abs(a["gyration_radius_m"] / R - 1) < 0.1,
      f"sqrt(5/3) x gyration radius {a['gyration_radius_m']:.3f} m within 10 % of R")
g = 6.6743e-11 * M / R**2
quiet = 1e-3 * (M / n) * g * np.mean(r)
check(a["kinetic_energy_j"] / n < quiet,
      f"quiet: kinetic energy per grain {a['kinetic_energy_j'] / n:.3e} J < 1e-3 m g r = {quiet:.3e} J")
check(a["kinetic_energy_j"] + a["potential_energy_j"] < 0, "total energy negative (bound)")

# 2. Left alone: bound and quiet.
calm = os.path.join(WORK, "calm")
run(calm, packing, "DEM/Aggregate/Projectile/Initial gap=150")
with h5py.File(os.path.join(calm, "surface_history.h5")) as f:
    vmax = np.max(np.linalg.norm(f["velocity"][:], axis=2))
    umax = np.max(np.linalg.norm(f["displacement"][:], axis=2))
with h5py.File(os.path.join(calm, "final_state.h5")) as f:
    v = np.linalg.norm(f["velocity_m_s"][:-1], axis=1)  # the last grain is the projectile
    x = np.linalg.norm(f["position_m"][:-1], axis=1)
# The packing's last stage is bounded in time and its velocities zeroed
# (doc/cross_validation.md): the grains left alone start moving again only
# slowly; the background must stay well below the rise-time threshold
# (1e-4 m/s) that the receivers' metrics use.
check(vmax < 3e-5 and np.max(v) < 3e-5,
      f"without impact the receivers' speed stays below 3e-5 m/s (max {vmax:.2e}, all grains {np.max(v):.2e})")
check(umax < 1e-3, f"without impact no receiver moves more than 1 mm (max {umax:.2e} m)")
check(np.max(x + 0) < R, f"all grains stay inside R (largest centre distance {np.max(x):.3f} m)")

# 3. The impact, 1 thread.
one = os.path.join(WORK, "t1")
t0 = time.time()
log = run(one, packing, "DEM/Threads=1")
print(f"impact run in {time.time() - t0:.1f} s")
print("\n".join(l for l in log.splitlines() if "done:" in l or "projectile" in l))
p = read_csv(os.path.join(one, "projectile.csv"))
err = np.max(p["momentum_error"])
check(err < 1e-4, f"total momentum conserved to {err:.2e} m0 v0 (< 1e-4)")
import json  # noqa: E402
with open(os.path.join(one, "summary.json")) as f:
    summary = json.load(f)
transfer = summary["momentum_transfer_ratio"]
check(p["v_n_m_s"][0] < 0 and p["v_n_m_s"][-1] > 0,
      f"the projectile arrives at {p['v_n_m_s'][0]:.2f} m/s and rebounds at {p['v_n_m_s'][-1]:.3f} m/s")
check(transfer > 1, f"the aggregate takes {transfer:.3f} m0 v0 (> 1: the projectile rebounds)")

# 4. Receivers: the same reader as the wave stage's files.
wave = os.path.join(WORK, "wave")
r = subprocess.run([os.environ.get("COCOA_MPIEXEC", "mpirun"), "-np", "1", os.path.join(BIN, "cocoa-wave"),
                    os.path.join(SRC, "tests/wave/prm/small.prm"), "--set", f"Output directory={wave}",
                    "--set", "Wave/Output/Snapshot interval=0", "--set", "Wave/Time stepping/End time=0.1",
                    "--set", "Wave/Receivers/Cross-section times=0.05"], capture_output=True, text=True)
check(r.returncode == 0, "the small wave run for the reader check ran")
r = subprocess.run([READER, one, wave], capture_output=True, text=True)
print(r.stdout.strip(), r.stderr.strip())
check(r.returncode == 0, "read_receiver_files reads the DEM and the wave results")
sys.path.insert(0, os.path.join(SRC, "tools"))
import cocoa_plots  # noqa: E402
sys.path.insert(0, os.path.join(os.environ["COCOA_SOURCE"], "tests", "tools"))
from mpi_kill import kill_after_first_checkpoint  # noqa: E402

cocoa_plots.cross_sections([wave, one], os.path.join(WORK, "sections.png"), labels=["wave", "dem"])
check(os.path.getsize(os.path.join(WORK, "sections.png")) > 0, "cocoa_plots.cross_sections plots both")
with h5py.File(os.path.join(one, "surface_history.h5")) as f, h5py.File(os.path.join(wave, "surface_history.h5")) as w:
    names = lambda h: sorted(k for k in h.keys())
    same_layout = all(f[k].ndim == w[k].ndim and f[k].attrs["unit"] == w[k].attrs["unit"]
                      for k in ["time", "displacement", "velocity", "acceleration", "receivers/position",
                                "receivers/theta_deg", "receivers/azimuth_deg", "receivers/depth",
                                "radial/displacement", "radial/velocity", "radial/acceleration"])
    check(same_layout, "same datasets, ranks and units as the wave file")
    depth = f["receivers/depth"][:]
    check(len(depth) > 0 and np.max(depth) <= 7, f"{len(depth)} receivers, depths <= 7 m")
    # theta is the angle impact point - centre - grain, the impact point at
    # latitude -20 deg, longitude 0 (System defaults); the centre is the
    # aggregate's centre of mass (the origin of the packing).
    pos = f["receivers/position"][:]
    lat = np.radians(-20.0)
    n_imp = np.array([np.cos(lat), 0.0, np.sin(lat)])
    theta = np.degrees(np.arccos(np.clip(pos @ n_imp / np.linalg.norm(pos, axis=1), -1, 1)))
    dtheta = np.max(np.abs(theta - f["receivers/theta_deg"][:]))
    check(dtheta < 1e-6, f"receivers' theta = angle impact point - centre - grain (to {dtheta:.1e} deg)")
    check(np.max(np.abs(depth - (R - np.linalg.norm(pos, axis=1)).clip(min=0))) < 1e-9,
          "receivers' depth = R - |x - c|")
with h5py.File(os.path.join(pack_dir, "packing.h5")) as fp:
    xp = fp["position_m"][:]
n_near = int(np.sum(R - np.linalg.norm(xp, axis=1) <= 7))
check(n_near == len(depth), f"every grain within 7 m of the surface is a receiver ({n_near} of {len(xp)})")
s = read_csv(os.path.join(one, "surface_summary.csv"))
with open(os.path.join(one, "surface_summary.csv")) as f:
    head = f.readline().strip()
check(head == "theta_deg,depth_m,peak_vr_m_s,peak_ar_m_s2,peak_ur_m,rise_time_s,azimuth_deg,arrival_time_s",
      "surface_summary.csv has the wave stage's columns")
check(np.sum(np.isfinite(s["arrival_time_s"])) > 0.9 * len(depth), "arrival times found")

# 5. Threads and restart.
two = os.path.join(WORK, "t2")
run(two, packing, "DEM/Threads=2")
identical(one, two, ["surface_history.h5", "final_state.h5", "cross_section.h5"], "1 thread vs 2 threads")
ck = "DEM/Checkpoint/Interval=0.1"
full, killed = os.path.join(WORK, "full"), os.path.join(WORK, "killed")
run(full, packing, ck)
# It and every process it started killed once it wrote a checkpoint.
if not kill_after_first_checkpoint(command(killed, packing, ck), killed, poll=0.005):
    check(False, "the run finished before it could be killed; the restart test proves nothing")
else:
    run(killed, packing, ck)
    identical(full, killed, ["surface_history.h5", "final_state.h5", "cross_section.h5"],
              "restarted vs uninterrupted")
sys.exit(0 if h.ok else 1)
