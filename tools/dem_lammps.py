#!/usr/bin/python3
"""The LAMMPS cross-check of the DEM stage (issue 5, verification 6).

  dem_lammps.py write RUN_DIR LMP_DIR [--end-time T] [--dump-interval DT]
                [--types K] [--no-dump]
      Write LAMMPS input (LMP_DIR/in.cocoa, LMP_DIR/data.grains) with the
      packing (RUN_DIR/packing.h5), contact parameters and floor motion of the
      cocoa-dem run in RUN_DIR (RUN_DIR/dem.parameters.prm).
  dem_lammps.py quantiles LMP_DIR RUN_DIR
      Read LMP_DIR/dump.grains and write LMP_DIR/quantiles.csv with the
      definition of cocoa-dem's quantiles.csv.
  dem_lammps.py compare A.csv B.csv [--tolerance-z M] [--tolerance-v V] [--shift S]
      Whether each quantile curve of one table lies within the tolerance of
      the other's envelope over +-S seconds (and the plain differences).

What is matched: positions and radii of every grain, densities, the glued
layer (centre below 'Glued layer height', moved by fix move), Hertz normal
force (hertz/material, the same E* mixing), Mindlin tangential spring
(k_t = 8 G* a, no tangential damping) with Coulomb limit mu, rotation
(nve/sphere), no attraction (limit_damping), gravity, time step, the sin^2
floor motion (the same formula as LAMMPS variables), periodic x and y.

What cannot be matched exactly:
  * damping form: cocoa's viscoelastic Hertz damping is k_H a A dxi/dt
    (no mass), LAMMPS's 'damping viscoelastic' is eta_n0 a m_eff dxi/dt with
    one eta_n0 per pair of atom types. Grains are put in K radius bins (atom
    types) of equal mass ratio, and eta_n0 = (4/3) E* A / m_eff with m_eff of
    the geometric-mean bin masses, so the damping of any pair is within the
    bin's mass ratio of cocoa's (printed).
  * the floor is a moving region for fix wall/gran/region; LAMMPS 29Sep2021
    uses E/(2(1-nu)) for a particle-wall contact (measured with a grain at
    rest on the wall), so E_wall is set to 2 (1 - nu) E*_cocoa to give
    cocoa's grain-wall stiffness.
  * LAMMPS applies the torque at r - delta/2 (cocoa at r) and its neighbour
    lists and summation order differ: individual grains diverge
    chaotically, so only the statistics (the quantile curves) are compared.
"""
import argparse
import math
import os
import sys

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cocoapy import read_csv, read_prm  # noqa: E402


def packing_of(run_dir, p):
    """The packing a run started from: its own, or the one it read."""
    own = os.path.join(run_dir, "packing.h5")
    return own if os.path.exists(own) else p["DEM/Packing/File"]


def write(args):
    p = read_prm(os.path.join(args.run_dir, "dem.parameters.prm"))
    g = lambda k: float(p["DEM/" + k])
    if p["DEM/Contact/Law"] != "hertz viscoelastic":
        sys.exit("only the viscoelastic Hertz law has a LAMMPS counterpart here")
    if p["DEM/Box/Lateral boundaries"] != "periodic" or p["DEM/Floor/Driver"] != "sin2 pulse":
        sys.exit("the tool writes periodic boxes driven by the sin^2 pulse")
    dt = g("Time/Time step")
    if dt <= 0:
        sys.exit("set an explicit 'DEM/Time/Time step' in the cocoa run")
    with h5py.File(packing_of(args.run_dir, p)) as f:
        x = f["position_m"][()]
        r = f["radius_m"][()]
    rho = g("Grains/Density")
    Y, nu, A = g("Contact/Young modulus"), g("Contact/Poisson ratio"), g("Contact/Damping constant")
    Yw, nuw = g("Walls/Young modulus"), g("Walls/Poisson ratio")
    mu, muw = g("Contact/Friction coefficient"), g("Walls/Friction coefficient")
    Aw = g("Walls/Damping constant")
    lx, ly = g("Box/Length x"), g("Box/Length y")
    gz = [float(v) for v in p["DEM/Gravity"].split(",")]
    amp, P, t0 = g("Floor/Amplitude"), g("Floor/Half duration"), g("Floor/Delay")
    glue = g("Floor/Glued layer height")
    skin = g("Neighbour search/Skin")
    end = args.end_time or g("Time/End time")
    steps = int(round(end / dt))
    if p["DEM/Contact/Rotation"] != "true":
        sys.exit("cocoa run without rotation: use fix nve (not written here)")
    if float(p["DEM/Contact/Tangential damping ratio"]) != 0 or float(p["DEM/Contact/Rolling friction coefficient"]) != 0:
        sys.exit("tangential damping / rolling friction are not mapped")

    # Radius bins of equal mass ratio.
    K = args.types
    m = rho * 4 / 3 * math.pi * r**3
    lo, hi = m.min(), m.max() * (1 + 1e-12)
    edges = lo * (hi / lo) ** (np.arange(K + 1) / K)
    t = np.clip(np.searchsorted(edges, m, side="right") - 1, 0, K - 1)
    mbin = np.sqrt(edges[:-1] * edges[1:])
    e_star = 1 / ((1 - nu**2) / Y + (1 - nu**2) / Y)
    os.makedirs(args.lmp_dir, exist_ok=True)
    with open(os.path.join(args.lmp_dir, "data.grains"), "w") as d:
        zlo, zhi = min(-2 * r.max(), x[:, 2].min() - r.max()), x[:, 2].max() + 0.05
        d.write(f"cocoa-dem packing {args.run_dir}\n\n{len(r)} atoms\n{K} atom types\n\n")
        d.write(f"0 {lx!r} xlo xhi\n0 {ly!r} ylo yhi\n{zlo!r} {zhi!r} zlo zhi\n\nAtoms # sphere\n\n")
        for i in range(len(r)):
            d.write(f"{i + 1} {t[i] + 1} {2 * r[i]!r} {rho!r} {x[i, 0]!r} {x[i, 1]!r} {x[i, 2]!r}\n")
    gmag = math.sqrt(sum(v * v for v in gz))
    ew_star = 1 / ((1 - nu**2) / Y + (1 - nuw**2) / Yw)
    E_wall = 2 * (1 - nuw) * ew_star  # see the docstring
    lines = [
        f"# LAMMPS twin of the cocoa-dem run {os.path.abspath(args.run_dir)}",
        "units si", "atom_style sphere", "atom_modify map array", "boundary p p fm",
        "newton off", "comm_modify vel yes",
        # Split the footprint, not the height, between ranks (the box is
        # mostly empty above the bed).
        "processors * * 1", "read_data data.grains",
        f"region low block INF INF INF INF INF {glue!r}", "group glued region low",
        "group free subtract all glued",
        f"neighbor {skin!r} bin", "neigh_modify delay 0 every 1 check yes exclude group glued glued",
        "pair_style granular",
    ]
    worst = 1.0
    for a in range(K):
        for b in range(a, K):
            meff = mbin[a] * mbin[b] / (mbin[a] + mbin[b])
            eta0 = 4 / 3 * e_star * A / meff
            lines.append(f"pair_coeff {a + 1} {b + 1} hertz/material {Y!r} {eta0!r} {nu!r} "
                         f"tangential mindlin NULL 0.0 {mu!r} damping viscoelastic limit_damping")
    worst = math.sqrt(edges[1] / edges[0])
    h = f"(time>{t0!r})*((time-{t0!r}<{P!r})*{amp!r}*sin(PI*(time-{t0!r})/(2*{P!r}))^2+(time-{t0!r}>={P!r})*{amp!r})"
    v = f"(time>{t0!r})*(time-{t0!r}<{P!r})*{amp!r}*PI/(2*{P!r})*sin(PI*(time-{t0!r})/{P!r})"
    etaw = 4 / 3 * ew_star * Aw  # divided by m_eff = m below: 0 when Aw = 0
    lines += [
        f'variable h equal "{h}"', f'variable vh equal "{v}"',
        "fix glue glued move variable NULL NULL v_h NULL NULL v_vh",
        "region floorreg plane 0 0 0 0 0 1 side in move NULL NULL v_h",
        f"fix floor free wall/gran/region granular hertz/material {E_wall!r} {etaw / mbin.mean()!r} {nuw!r} "
        f"tangential mindlin NULL 0.0 {muw!r} damping viscoelastic region floorreg",
        f"fix grav free gravity {gmag!r} vector {gz[0] / gmag!r} {gz[1] / gmag!r} {gz[2] / gmag!r}",
        "fix integrate free nve/sphere", f"timestep {dt!r}",
        "thermo 1000", "thermo_style custom step time atoms ke cpu",
    ]
    if not args.no_dump:
        every = max(1, int(round(args.dump_interval / dt)))
        lines += [f"dump d all custom {every} dump.grains id z vz", "dump_modify d sort id"]
    lines += [f"run {steps}"]
    open(os.path.join(args.lmp_dir, "in.cocoa"), "w").write("\n".join(lines) + "\n")
    print(f"wrote {args.lmp_dir}/in.cocoa and data.grains: {len(r)} grains in {K} types, "
          f"{steps} steps of {dt} s; damping of any pair within a factor {worst:.3f} "
          f"of cocoa's (mass-ratio bins)")


def quantiles_of(z, vz):
    """cocoa-dem's definition (src/dem/quantile_recorder.h)."""
    n = len(z)
    k = max(1, (n + 9) // 10)
    order = np.lexsort((vz, z))
    lo, hi = order[:k], order[n - k:]
    med = lambda a: np.partition(a, k // 2)[k // 2]
    return med(z[lo]), med(vz[lo]), med(z[hi]), med(vz[hi])


def quantiles(args):
    p = read_prm(os.path.join(args.run_dir, "dem.parameters.prm"))
    with h5py.File(packing_of(args.run_dir, p)) as f:
        z0 = f["position_m"][()][:, 2]
    glued = z0 < float(p["DEM/Floor/Glued layer height"])
    dt = float(p["DEM/Time/Time step"])
    amp, P, t0 = (float(p["DEM/Floor/" + k]) for k in ("Amplitude", "Half duration", "Delay"))
    rows = []
    with open(os.path.join(args.lmp_dir, "dump.grains")) as f:
        while True:
            line = f.readline()
            if not line:
                break
            if line.startswith("ITEM: TIMESTEP"):
                step = int(f.readline())
                f.readline()
                n = int(f.readline())
                for _ in range(5):
                    f.readline()
                a = np.loadtxt(f, max_rows=n)
                ids = a[:, 0].astype(int) - 1
                free = ~glued[ids]
                t = step * dt
                s = t - t0
                hfl = 0 if s <= 0 else (amp * math.sin(math.pi * s / (2 * P)) ** 2 if s <= P else amp)
                rows.append((t, hfl) + quantiles_of(a[free, 1], a[free, 2]))
    out = os.path.join(args.lmp_dir, "quantiles.csv")
    with open(out, "w") as f:
        f.write("time_s,floor_m,bottom_height_m,bottom_vz_m_s,top_height_m,top_vz_m_s\n")
        for r in rows:
            f.write(",".join(f"{v:.10g}" for v in r) + "\n")
    print(f"wrote {out}: {len(rows)} rows")


def load(path):
    """A quantiles.csv (cocoa-dem's, or the one written above) as {column: array}."""
    return read_csv(path, numeric=["time_s", "bottom_height_m", "top_height_m", "bottom_vz_m_s", "top_vz_m_s"])


def compare(args):
    """Each curve of B must lie within the tolerance of the envelope of A over
    [t - shift, t + shift] (a front that arrives a little earlier or later is
    not an amplitude error), and vice versa."""
    a, b = load(args.a), load(args.b)
    ta, tb = a["time_s"], b["time_s"]
    ok = True

    def excess(t_ref, y_ref, t, y, tol):
        worst, where = 0.0, 0.0
        for ti, yi in zip(t, y):
            m = np.abs(t_ref - ti) <= args.shift + 1e-12
            if not m.any():
                continue
            lo, hi = y_ref[m].min(), y_ref[m].max()
            d = max(lo - yi, yi - hi, 0.0)
            if d > worst:
                worst, where = d, ti
        return worst, where

    for col, tol in (("bottom_height_m", args.tolerance_z), ("top_height_m", args.tolerance_z),
                     ("bottom_vz_m_s", args.tolerance_v), ("top_vz_m_s", args.tolerance_v)):
        d1, w1 = excess(ta, a[col], tb, b[col], tol)
        d2, w2 = excess(tb, b[col], ta, a[col], tol)
        d, w = (d1, w1) if d1 >= d2 else (d2, w2)
        common = np.intersect1d(np.round(ta, 9), np.round(tb, 9))
        ia = np.searchsorted(np.round(ta, 9), common)
        ib = np.searchsorted(np.round(tb, 9), common)
        plain = np.abs(a[col][ia] - b[col][ib])
        flag = "ok" if d <= tol else "FAIL"
        ok &= d <= tol
        print(f"{flag}: {col}: outside the +-{args.shift:g} s envelope by at most {d:.4g} "
              f"(t = {w:.6g} s; tolerance {tol:.4g}); same-time max |difference| {plain.max():.4g}, "
              f"RMS {np.sqrt(np.mean(plain**2)):.4g}; final values {a[col][-1]:.6g} and {b[col][-1]:.6g}")
    return 0 if ok else 1


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    w = sub.add_parser("write")
    w.add_argument("run_dir")
    w.add_argument("lmp_dir")
    w.add_argument("--end-time", type=float, default=0)
    w.add_argument("--dump-interval", type=float, default=5e-5)
    w.add_argument("--types", type=int, default=20)
    w.add_argument("--no-dump", action="store_true")
    q = sub.add_parser("quantiles")
    q.add_argument("lmp_dir")
    q.add_argument("run_dir")
    c = sub.add_parser("compare")
    c.add_argument("a")
    c.add_argument("b")
    c.add_argument("--tolerance-z", type=float, default=1e-4)
    c.add_argument("--tolerance-v", type=float, default=0.05)
    c.add_argument("--shift", type=float, default=0.0, help="time shift allowed [s]")
    args = ap.parse_args()
    sys.exit({"write": write, "quantiles": quantiles, "compare": compare}[args.cmd](args) or 0)


if __name__ == "__main__":
    main()
