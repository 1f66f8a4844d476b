"""Stiffness from the material (issue 17) on the small aggregate of
tests/dem/prm/stiffness_aggregate.prm (grains of 1-2.5 m, n(r) ~ r^-3.5, in a
sphere of radius 20 m with Dimorphos' bulk density):

1. k_n is the relation's value, rho_g d (v_p / C)^2, for the target P speed,
   the grain density of the packing and the mean diameter of the radii;
2. the time steps follow from that contact: the later phase's step is the
   linear law's collision time pi sqrt(m* / k_n) / N of the lightest pair;
3. a probe by a light projectile (11,846 kg at 23.6 m/s) with its calm twin of the packed
   aggregate gives a P speed (first arrivals at 5 % of each receiver's peak
   speed against the chord distance, tools/aggregate_probe.py) within 10 %
   of the target, for two targets a factor 2 apart.

Run by ctest: check_aggregate_stiffness.py."""
import json
import math
import os
import shutil
import subprocess
import sys

BIN = os.environ["COCOA_BIN"]
SRC = os.environ["COCOA_SOURCE"]
PRM = os.path.join(SRC, "tests/dem/prm/stiffness_aggregate.prm")
PROBE = os.path.join(SRC, "tools/aggregate_probe.py")
WORK = os.path.abspath("aggregate_stiffness")
ok = True


def check(cond, what):
    global ok
    print(("ok: " if cond else "FAIL: ") + what)
    ok &= bool(cond)


def run(out, *sets):
    args = [os.path.join(BIN, "cocoa-dem"), PRM, "--set", f"Output directory={out}"]
    for s in sets:
        args += ["--set", s]
    r = subprocess.run(args, capture_output=True, text=True)
    if r.returncode != 0:
        print(r.stdout[-3000:], r.stderr[-3000:])
        sys.exit(f"cocoa-dem failed for {out}")
    return r.stdout


shutil.rmtree(WORK, ignore_errors=True)
os.makedirs(WORK)
for target in (100.0, 50.0):
    out = os.path.join(WORK, f"vp{target:g}")
    tv = f"DEM/Aggregate/Target P speed={target:g}"
    run(out + "_pack", tv, "DEM/Packing/Stop after packing=true")
    pack = "DEM/Packing/File=" + os.path.join(out + "_pack", "packing.h5")
    # The calm twin (projectile kept away) measures the packing's residual
    # motion; receivers below 100 x that are left out of the fit.
    run(out + "_calm", tv, pack, "DEM/Aggregate/Projectile/Initial gap=1e4")
    log = run(out, tv, pack)
    print("\n".join(l for l in log.splitlines() if "contacts:" in l or "impact phase" in l))
    s = json.load(open(os.path.join(out, "summary.json")))
    rho, d, C, k = (s["grain_density_kg_m3"], s["mean_grain_diameter_m"], s["p_speed_prefactor"],
                    s["normal_stiffness_n_m"])
    check(abs(k / (rho * d * (target / C) ** 2) - 1) < 1e-12,
          f"target {target:g} m/s: k_n = {k:.6g} N/m = rho_g d (v_p / C)^2")
    m_min, m_p = rho * 4 / 3 * math.pi * 1.0 ** 3, s["projectile_mass_kg"]
    m_eff = min(m_min / 2, m_p * m_min / (m_p + m_min))
    dt = math.pi * math.sqrt(m_eff / k) / 10
    check(abs(s["later_phase_step_s"] / dt - 1) < 1e-9,
          f"later-phase step {s['later_phase_step_s']:.6g} s = pi sqrt(m* / k_n) / 10 "
          f"(m*: the lighter pair of two smallest grains and projectile-smallest grain)")
    r = subprocess.run([sys.executable, PROBE, out, "--calm", out + "_calm",
                        "--out", os.path.join(out, "probe.json")],
                       capture_output=True, text=True)
    print(r.stdout.strip(), r.stderr.strip())
    check(r.returncode == 0, "the probe analysis ran")
    if r.returncode == 0:
        p = json.load(open(os.path.join(out, "probe.json")))
        p["p_speed_m_s"] = math.nan if p["p_speed_m_s"] is None else p["p_speed_m_s"]  # NaN is written as null
        check(abs(p["p_speed_m_s"] / target - 1) < 0.1,
              f"measured P speed {p['p_speed_m_s']:.2f} m/s within 10 % of the target {target:g} m/s "
              f"({p['n_fitted']} receivers)")
sys.exit(0 if ok else 1)
