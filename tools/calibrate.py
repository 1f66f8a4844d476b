#!/usr/bin/python3
"""Calibrate the continuum wave model against a discrete (DEM) aggregate.

usage: tools/calibrate.py DEM_DIR BASE.prm OUT_DIR [--bin BUILD/bin] [--np N]
                          [--set "Wave/...=v" ...] [--no-q]
                          [--nominal WAVE_DIR] [--fit-only]
                          [--set-calibrated "Wave/...=v" ...]

DEM_DIR holds surface_history.h5 and surface_summary.csv (doc/exchange.md),
from cocoa-dem's aggregate mode or any code writing that format. The
calibration:
 1. fits the effective P speed from the first arrival times of the surface
    receivers versus the straight-line (chord) distance from the impact point,
    t = t0 + L / v_p (robust Theil-Sen line);
 2. fits the effective S speed from the time of the peak outward radial
    velocity (carried by the Rayleigh wave along the surface) versus the arc
    length s = R theta, t = t1 + s / c_R, with c_R / v_s from the Rayleigh
    equation for the fitted v_p / v_s;
 3. runs cocoa-wave (BASE.prm plus --set overrides) with the nominal speeds
    (before) and with the fitted ones;
 4. fits an effective Q from the decay of log(A_DEM / A_FEM) of the peak
    radial velocity with arc length at the dominant frequency f of the FEM
    surface motion: d ln(ratio) / ds = -pi f / (Q c_R), and runs cocoa-wave
    with that Q (all loss in shear);
 5. reports the agreement (RMS of the log10-ratios over theta bins, from
    cocoa-compare) before and after each step, in OUT_DIR/calibration.json.
"""
import argparse, math, os, subprocess, sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import numpy as np
from cocoapy import CocoaReadError, read_h5, read_prm, write_json  # noqa: E402


def rayleigh_ratio(vp, vs):
    """c_R / v_s: root of (2 - x^2)^2 = 4 sqrt(1 - x^2) sqrt(1 - x^2 vs^2/vp^2)."""
    k = (vs / vp) ** 2
    f = lambda x: (2 - x * x) ** 2 - 4 * math.sqrt(1 - x * x) * math.sqrt(1 - x * x * k)
    lo, hi = 0.5, 0.999999
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if (f(lo) < 0) == (f(mid) < 0):
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def theil_sen(x, y):
    """Robust line y = a + b x: median of pairwise slopes, median intercept."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    ok = np.isfinite(x) & np.isfinite(y)
    x, y = x[ok], y[ok]
    if len(x) < 3:
        raise ValueError("fewer than 3 points to fit")
    i, j = np.triu_indices(len(x), 1)
    dx = x[j] - x[i]
    keep = np.abs(dx) > 1e-12 * max(1.0, np.ptp(x))
    b = np.median((y[j] - y[i])[keep] / dx[keep])
    a = np.median(y - b * x)
    return a, b


def read_history(folder, max_depth=7.0):
    """Surface receivers' geometry, first arrival and peak time of v_r."""
    path = os.path.join(folder, "surface_history.h5")
    if not os.path.exists(path):
        raise SystemExit(f"calibrate: '{path}' does not exist")
    try:
        f, _ = read_h5(path, ["time", "receivers/position", "receivers/theta_deg", "receivers/depth",
                              "radial/velocity", "velocity"])
    except CocoaReadError as e:
        raise SystemExit(f"calibrate: {e}")
    t, pos, th, dep = f["time"], f["receivers/position"], f["receivers/theta_deg"], f["receivers/depth"]
    vr, v = f["radial/velocity"], f["velocity"]
    keep = dep <= max_depth + 1e-9
    speed = np.linalg.norm(v, axis=2)
    peak_speed = speed.max(axis=0)
    arrival = np.full(len(th), np.nan)
    for r in range(len(th)):
        above = np.nonzero(speed[:, r] > 0.05 * peak_speed[r])[0]
        if len(above) and peak_speed[r] > 0:
            k = above[0]
            if k > 0:
                s0, s1 = speed[k - 1, r], speed[k, r]
                arrival[r] = t[k - 1] + (t[k] - t[k - 1]) * (0.05 * peak_speed[r] - s0) / (s1 - s0)
            else:
                arrival[r] = t[0]
    t_peak = t[np.argmax(vr, axis=0)]
    peak_vr = vr.max(axis=0)
    # Impact direction: the unit n with cos(theta_i) = n . x_i/|x_i| (least squares).
    xhat = pos / np.linalg.norm(pos, axis=1)[:, None]
    n, *_ = np.linalg.lstsq(xhat, np.cos(np.radians(th)), rcond=None)
    n /= np.linalg.norm(n)
    R = np.median(np.linalg.norm(pos[dep <= np.min(dep) + 1e-9], axis=1)) + np.min(dep)
    chord = np.linalg.norm(pos - R * n, axis=1)
    arc = R * np.radians(th)
    return dict(t=t, theta=th[keep], depth=dep[keep], chord=chord[keep], arc=arc[keep],
                arrival=arrival[keep], t_peak=t_peak[keep], peak_vr=peak_vr[keep], R=R,
                vr=vr[:, keep])


def fit_speeds(h, theta_min=20.0, theta_max=100.0):
    """Effective v_p and v_s from a read_history() record."""
    sel = (h["theta"] >= theta_min) & (h["theta"] <= theta_max)
    a, b = theil_sen(h["chord"][sel], h["arrival"][sel])
    vp = 1.0 / b
    a2, b2 = theil_sen(h["arc"][sel], h["t_peak"][sel])
    c_r = 1.0 / b2
    vs = c_r / 0.92
    for _ in range(50):  # c_R / v_s depends on v_s / v_p
        vs = c_r / rayleigh_ratio(vp, min(vs, 0.85 * vp))
    return dict(p_speed_m_s=vp, s_speed_m_s=vs, rayleigh_speed_m_s=c_r, p_intercept_s=a,
                rayleigh_intercept_s=a2, theta_range_deg=[theta_min, theta_max])


def fit_speeds_relative(dem, fem, fem_vp, fem_vs, **kw):
    """Effective v_p and v_s of the DEM, with the continuum model as the
    reference: the apparent speeds fitted to the DEM and to a cocoa-wave run
    with known speeds (fem_vp, fem_vs) are both biased alike by what the
    simple fits leave out (the curved surface, the finite source, the arrival
    threshold, the Rayleigh wave's dispersion on a body of finite size), so
    v = v_known * apparent_DEM / apparent_FEM. The apparent (uncorrected)
    values are kept in the result."""
    d, m = fit_speeds(dem, **kw), fit_speeds(fem, **kw)
    vp = fem_vp * d["p_speed_m_s"] / m["p_speed_m_s"]
    vs = fem_vs * d["rayleigh_speed_m_s"] / m["rayleigh_speed_m_s"] \
        * rayleigh_ratio(fem_vp, fem_vs) / rayleigh_ratio(vp, min(fem_vs, 0.85 * vp))
    for _ in range(50):  # the Rayleigh ratio depends on v_s / v_p
        vs = fem_vs * d["rayleigh_speed_m_s"] / m["rayleigh_speed_m_s"] \
            * rayleigh_ratio(fem_vp, fem_vs) / rayleigh_ratio(vp, min(vs, 0.85 * vp))
    return dict(p_speed_m_s=vp, s_speed_m_s=vs,
                rayleigh_speed_m_s=fem_vs * rayleigh_ratio(fem_vp, fem_vs) * d["rayleigh_speed_m_s"]
                / m["rayleigh_speed_m_s"],
                apparent_dem=d, apparent_reference=m, reference_speeds_m_s=[fem_vp, fem_vs])


def dominant_frequency(h):
    """Peak of the mean amplitude spectrum of the surface radial velocity."""
    t, vr = h["t"], h["vr"]
    dt = np.median(np.diff(t))
    spec = np.abs(np.fft.rfft(vr - vr.mean(axis=0), axis=0)).mean(axis=1)
    f = np.fft.rfftfreq(len(t), dt)
    return f[1 + np.argmax(spec[1:])]


def fit_q(dem, fem, c_r, theta_min=20.0, theta_max=100.0):
    """Effective Q from the decay of log(peak_DEM / peak_FEM) with arc length."""
    sel = (dem["theta"] >= theta_min) & (dem["theta"] <= theta_max)
    bins = np.round(dem["theta"][sel] / 5) * 5
    fbins = np.round(fem["theta"] / 5) * 5
    s, lr = [], []
    for b in np.unique(bins):
        d = np.median(dem["peak_vr"][sel][bins == b])
        m = fem["peak_vr"][(fbins == b) & (fem["theta"] >= theta_min)]
        if len(m) and d > 0 and np.median(m) > 0:
            s.append(np.radians(b) * dem["R"])
            lr.append(math.log(d / np.median(m)))
    if len(s) < 3:
        return math.inf, math.nan
    _, slope = theil_sen(s, lr)
    f = dominant_frequency(fem)
    return (math.inf if slope >= 0 else -math.pi * f / (slope * c_r)), f


def nominal_speeds(prm):
    """P and S speed of the material of a wave.parameters.prm (Wave/Material)."""
    try:
        p = read_prm(prm)
        return float(p["Wave/Material/P speed"]), float(p["Wave/Material/S speed"])
    except (CocoaReadError, KeyError, ValueError) as e:
        raise SystemExit(f"calibrate: no Wave/Material P and S speed in '{prm}' ({e})")


def load_cocoa_compare():
    """tools/cocoa-compare as a module (a file without .py: loaded by path, so
    that it finds cocoapy and the cocoa beside it through its __file__)."""
    import importlib.machinery
    import importlib.util
    path = os.path.join(HERE, "cocoa-compare")
    loader = importlib.machinery.SourceFileLoader("cocoa_compare", path)
    module = importlib.util.module_from_spec(importlib.util.spec_from_loader("cocoa_compare", loader))
    loader.exec_module(module)
    return module


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dem")
    ap.add_argument("base")
    ap.add_argument("out")
    here = os.path.dirname(HERE)
    ap.add_argument("--bin", default=os.path.join(here, "build", "bin"))
    ap.add_argument("--np", type=int, default=2)
    ap.add_argument("--set", action="append", default=[])
    ap.add_argument("--no-q", action="store_true", help="fit the speeds only")
    ap.add_argument("--nominal", help="an existing wave run of BASE.prm to use as the nominal run "
                    "(instead of running it)")
    ap.add_argument("--set-calibrated", action="append", default=[],
                    help="overrides for the calibrated runs only, after --set (e.g. a coarser "
                         "mesh when the calibrated speeds are much higher than the nominal ones)")
    ap.add_argument("--fit-only", action="store_true",
                    help="stop after the speed fit and the comparison with the nominal run "
                         "(no calibrated wave runs)")
    a = ap.parse_args()
    cc = vars(load_cocoa_compare())
    os.makedirs(a.out, exist_ok=True)
    mpirun = ["mpirun", "--oversubscribe", "-np", str(a.np)]
    if os.geteuid() == 0:
        mpirun.insert(1, "--allow-run-as-root")

    def wave(name, extra):
        d = os.path.join(a.out, name)
        cmd = mpirun + [os.path.join(a.bin, "cocoa-wave"), a.base, "--overwrite",
                        "--set", f"Output directory={d}"]
        for s in a.set + extra:
            cmd += ["--set", s]
        print("calibrate:", name, " ".join(extra), flush=True)
        r = subprocess.run(cmd, capture_output=True, text=True)
        if r.returncode != 0:
            print(r.stdout[-3000:], r.stderr[-3000:])
            raise SystemExit(f"calibrate: the wave run '{name}' failed")
        return d

    dem = read_history(a.dem)
    before = a.nominal if a.nominal else wave("wave_nominal", [])
    vp0, vs0 = nominal_speeds(os.path.join(before, "wave.parameters.prm"))
    speeds = fit_speeds_relative(dem, read_history(before), vp0, vs0)
    result = {"dem": a.dem, "base": a.base, "overrides": a.set, "fit": speeds}
    print(f"calibrate: apparent DEM v_p = {speeds['apparent_dem']['p_speed_m_s']:.4g} m/s, "
          f"v_s = {speeds['apparent_dem']['s_speed_m_s']:.4g} m/s; relative to the nominal run "
          f"({vp0:.4g}, {vs0:.4g} m/s): v_p = {speeds['p_speed_m_s']:.4g} m/s, "
          f"v_s = {speeds['s_speed_m_s']:.4g} m/s")
    result["before"] = cc["compare"](a.dem, before, os.path.join(a.out, "compare_before"),
                                     ("DEM", "FEM nominal"))
    vp, vs = speeds["p_speed_m_s"], speeds["s_speed_m_s"]
    if a.fit_only:
        write_json(os.path.join(a.out, "calibration.json"), result, like=os.path.join(a.dem, "surface_history.h5"))
        r = result["before"]
        print(f"calibrate: before (fit only) RMS log10 ratio: v_r {r['rms_log10_ratio_peak_vr_m_s']:.3f}, "
              f"arrival {r['rms_log10_ratio_arrival_time_s']:.3f}; no calibrated wave runs (--fit-only)")
        return
    after = wave("wave_speeds", a.set_calibrated + [f"Wave/Material/P speed={vp:.6g}",
                                                   f"Wave/Material/S speed={vs:.6g}"])
    result["after_speeds"] = cc["compare"](a.dem, after, os.path.join(a.out, "compare_speeds"),
                                           ("DEM", "FEM calibrated speeds"))
    if not a.no_q:
        Q, f = fit_q(dem, read_history(after), speeds["rayleigh_speed_m_s"])
        result["fit"]["Q_s"] = Q
        result["fit"]["dominant_frequency_Hz"] = f
        print(f"calibrate: fitted Q_s = {Q:.4g} at {f:.3g} Hz")
        if math.isfinite(Q) and Q > 0:
            L = 4.0 / 3.0 * (vs / vp) ** 2
            qp = Q / L * 0.999  # all loss in shear: Q_kappa -> infinity
            afq = wave("wave_speeds_q", a.set_calibrated + [f"Wave/Material/P speed={vp:.6g}",
                                         f"Wave/Material/S speed={vs:.6g}",
                                         "Wave/Attenuation/Model=constant Q",
                                         f"Wave/Attenuation/Qs={Q:.6g}", f"Wave/Attenuation/Qp={qp:.6g}",
                                         f"Wave/Attenuation/Reference frequency={f:.6g}"])
            result["after_speeds_q"] = cc["compare"](a.dem, afq, os.path.join(a.out, "compare_speeds_q"),
                                                     ("DEM", "FEM calibrated speeds and Q"))
    write_json(os.path.join(a.out, "calibration.json"), result, like=os.path.join(a.dem, "surface_history.h5"))
    for step in ("before", "after_speeds", "after_speeds_q"):
        if step in result:
            r = result[step]
            print(f"calibrate: {step:15s} RMS log10 ratio: v_r {r['rms_log10_ratio_peak_vr_m_s']:.3f}, "
                  f"a_r {r['rms_log10_ratio_peak_ar_m_s2']:.3f}, u_r {r['rms_log10_ratio_peak_ur_m']:.3f}, "
                  f"arrival {r['rms_log10_ratio_arrival_time_s']:.3f}")


if __name__ == "__main__":
    main()
