#!/usr/bin/python3
"""Small-strain properties of a DEM aggregate from a weak-probe run (issue 17).

usage: tools/aggregate_probe.py RUN_DIR [--calm CALM_DIR] [--out FILE.json]
                                [--fraction F] [--signal-to-background S]
                                [--min-chord M] [--max-chord M]
       tools/aggregate_probe.py --linearity DIR=IMPULSE DIR=IMPULSE ... [--calm CALM_DIR]
                                [--out FILE.json]

RUN_DIR is a cocoa-dem aggregate run (surface_history.h5, summary.json);
CALM_DIR the same packing run without the impact (the projectile kept away:
--set "DEM/Aggregate/Projectile/Initial gap=1e4"), whose receivers measure the
packing's residual motion (the background).

A receiver is used when its peak speed in the impact run exceeds S times
(default 100) its peak speed in the calm run over the common window; the
others are masked and counted. From the receivers used:
 - v_p: the first time |v| exceeds F (default 0.05, as the continuum's pick in
   tools/calibrate.py and cocoa-compare) of its peak, against the
   straight-line (chord) distance from the impact point, t = t0 + L/v_p
   (Theil-Sen line over chords in [min, max]);
 - v_s: the time of the peak outward v_r against the arc length R theta is a
   Rayleigh-wave speed c_R; v_s from the Rayleigh equation for v_p / v_s
   (a small aggregate has few grains across: an estimate; not given when that
   peak travels faster than 0.68 v_p, which no Rayleigh wave does); the speed
   at which the peak |v| travels (chord) is given beside it;
 - Q_p: ln(peak |v| x L) = a - pi f L / (Q_p v_p) (body-wave spreading 1/L),
   f the median over the receivers of the centroid frequency of the v_r
   amplitude spectrum (scattering and damping together: an effective Q).
In --linearity mode the runs differ only in the projectile's momentum
(IMPULSE, relative); per receiver used in all runs the peak outward v_r
divided by the impulse, relative to the first run, is reported (1 = linear).
"""
import argparse, math, os, sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from calibrate import rayleigh_ratio, theil_sen  # noqa: E402
from cocoapy import CocoaReadError, read_h5, read_json, write_json  # noqa: E402


class InputError(Exception):
    pass


def read_run(folder):
    """Receivers of an aggregate run; InputError names the file."""
    path = os.path.join(folder, "surface_history.h5")
    if not os.path.exists(path):
        raise InputError(f"'{path}' does not exist (expected a cocoa-dem aggregate run)")
    try:
        f, _ = read_h5(path, ["time", "receivers/position", "receivers/theta_deg", "receivers/depth",
                              "radial/velocity", "velocity"])
    except CocoaReadError as e:
        raise InputError(str(e))
    r = dict(t=f["time"], pos=f["receivers/position"], theta=f["receivers/theta_deg"],
             depth=f["receivers/depth"], vr=f["radial/velocity"], v=f["velocity"])
    summary = os.path.join(folder, "summary.json")
    if not os.path.exists(summary):
        raise InputError(f"'{summary}' does not exist (the run did not finish)")
    r["summary"] = read_json(summary)
    r["speed"] = np.linalg.norm(r["v"], axis=2)
    return r


def window(run, t_end):
    k = np.searchsorted(run["t"], t_end + 1e-12)
    return slice(0, max(k, 1))


def background(run, calm):
    """Peak speed of each receiver of the calm run over the common window."""
    if calm is None:
        return np.zeros(run["speed"].shape[1]), run["t"][-1]
    if calm["speed"].shape[1] != run["speed"].shape[1] or \
            np.max(np.abs(calm["pos"] - run["pos"])) > 1e-9:
        raise InputError("the calm run's receivers are not the impact run's (another packing?)")
    t_end = min(run["t"][-1], calm["t"][-1])
    return calm["speed"][window(calm, t_end)].max(axis=0), t_end


def geometry(run):
    """Chord and arc length from the impact point (the receivers' theta = 0 direction)."""
    pos, th = run["pos"], run["theta"]
    c = run["summary"]
    xhat = pos / np.linalg.norm(pos, axis=1)[:, None]
    n, *_ = np.linalg.lstsq(xhat, np.cos(np.radians(th)), rcond=None)
    n /= np.linalg.norm(n)
    R = float(np.max(np.linalg.norm(pos, axis=1)))
    R = c.get("outer_radius_m", R)
    chord = np.linalg.norm(pos - R * n, axis=1)
    return chord, R * np.radians(th), R


def first_above(t, x, level):
    k = np.nonzero(x > level)[0]
    if not len(k):
        return math.nan
    k = k[0]
    if k == 0:
        return t[0]
    return t[k - 1] + (t[k] - t[k - 1]) * (level - x[k - 1]) / (x[k] - x[k - 1])


def centroid_frequency(t, x):
    """Median over the receivers of the centroid frequency of the amplitude
    spectrum of x [nt x nr] (mean removed, Hann window)."""
    dt = np.median(np.diff(t))
    x = x - x.mean(axis=0)
    spec = np.abs(np.fft.rfft(x * np.hanning(len(t))[:, None], axis=0))
    f = np.fft.rfftfreq(len(t), dt)
    return float(np.median((f[:, None] * spec).sum(axis=0) / np.maximum(spec.sum(axis=0), 1e-300)))


def probe(run, calm=None, fraction=0.05, s2b=100.0, chord_range=(0.0, math.inf)):
    bg, t_end = background(run, calm)
    w = window(run, t_end)
    t, speed, vr = run["t"][w], run["speed"][w], run["vr"][w]
    peak = speed.max(axis=0)
    chord, arc, R = geometry(run)
    used = peak > s2b * bg
    sel = used & (chord >= chord_range[0]) & (chord <= chord_range[1])
    if sel.sum() < 5:
        raise InputError(f"only {int(sel.sum())} receivers exceed {s2b} x the background in the "
                         f"chord range: a stronger probe or a quieter packing is needed")
    arrival = np.array([first_above(t, speed[:, r], fraction * peak[r]) if sel[r] else math.nan
                        for r in range(len(peak))])
    a, b = theil_sen(chord[sel], arrival[sel])
    v_p = 1.0 / b
    resid = arrival[sel] - (a + b * chord[sel])
    t_peak = t[np.argmax(vr, axis=0)]
    a2, b2 = theil_sen(arc[sel], t_peak[sel])
    c_r = 1.0 / b2 if b2 > 0 else math.nan
    # A Rayleigh wave is slower than 0.96 v_s < 0.68 v_p (v_s / v_p < 1 / sqrt(2)
    # for a positive Poisson ratio): a faster peak is not one.
    v_s = math.nan
    if math.isfinite(c_r) and c_r < 0.68 * v_p:
        v_s = c_r / 0.92
        for _ in range(50):
            v_s = c_r / rayleigh_ratio(v_p, min(v_s, 0.85 * v_p))
    a4, b4 = theil_sen(chord[sel], t[np.argmax(speed, axis=0)][sel])
    f = centroid_frequency(t, vr[:, sel])
    a3, b3 = theil_sen(chord[sel], np.log(peak[sel] * chord[sel]))
    q_p = -math.pi * f / (b3 * v_p) if b3 < 0 else math.inf
    s = run["summary"]
    rho, d = s.get("grain_density_kg_m3"), s.get("mean_grain_diameter_m")
    k_n = s.get("normal_stiffness_n_m")
    out = dict(run=run.get("folder"), n_receivers=int(len(peak)), n_used=int(used.sum()),
               n_masked=int((~used).sum()), n_fitted=int(sel.sum()),
               signal_to_background=s2b, arrival_fraction=fraction,
               window_s=[float(t[0]), float(t[-1])], chord_range_m=[float(chord[sel].min()),
                                                                    float(chord[sel].max())],
               p_speed_m_s=v_p, p_intercept_s=a,
               p_residual_rms_s=float(np.sqrt(np.mean(resid ** 2))),
               rayleigh_speed_m_s=c_r, s_speed_m_s=v_s,
               s_speed_is=("from c_R" if math.isfinite(v_s) else
                           "not identified: the peak of v_r travels faster than 0.68 v_p"),
               peak_travel_speed_m_s=1.0 / b4 if b4 > 0 else math.nan, centroid_frequency_hz=f, q_p=q_p,
               peak_speed_median_m_s=float(np.median(peak[sel])),
               background_median_m_s=float(np.median(bg)) if calm is not None else None,
               normal_stiffness_n_m=k_n, grain_density_kg_m3=rho, mean_grain_diameter_m=d,
               target_p_speed_m_s=s.get("target_p_speed_m_s"))
    if k_n and rho and d:
        out["prefactor_C"] = v_p / math.sqrt(k_n / (rho * d))
    return out


def linearity(runs, calm=None, s2b=100.0):
    """Peak outward v_r per unit impulse relative to the first run."""
    base, imp0 = runs[0]
    bg, _ = background(base, calm)
    t_end = min(r["t"][-1] for r, _ in runs)
    peaks = []
    for r, _ in runs:
        if r["vr"].shape[1] != base["vr"].shape[1]:
            raise InputError(f"'{r['folder']}' has other receivers than '{base['folder']}'")
        peaks.append(r["vr"][window(r, t_end)].max(axis=0))
    speeds = [r["speed"][window(r, t_end)].max(axis=0) for r, _ in runs]
    used = np.all([s > s2b * bg for s in speeds], axis=0) & np.all([p > 0 for p in peaks], axis=0)
    rows = []
    for (r, imp), p in zip(runs, peaks):
        ratio = (p[used] / imp) / (peaks[0][used] / imp0)
        rows.append(dict(run=r["folder"], impulse=imp, n_used=int(used.sum()),
                         median_peak_vr_m_s=float(np.median(p[used])),
                         median_scaled_ratio=float(np.median(ratio)),
                         p10_scaled_ratio=float(np.percentile(ratio, 10)),
                         p90_scaled_ratio=float(np.percentile(ratio, 90))))
    return dict(rows=rows, n_receivers=int(len(used)), n_masked=int((~used).sum()),
                signal_to_background=s2b, window_s=[0.0, float(t_end)])


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run", nargs="?")
    ap.add_argument("--calm")
    ap.add_argument("--out")
    ap.add_argument("--fraction", type=float, default=0.05)
    ap.add_argument("--signal-to-background", type=float, default=100.0)
    ap.add_argument("--min-chord", type=float, default=0.0)
    ap.add_argument("--max-chord", type=float, default=math.inf)
    ap.add_argument("--linearity", nargs="+", metavar="DIR=IMPULSE")
    a = ap.parse_args()
    try:
        def load(folder):
            r = read_run(folder)
            r["folder"] = folder
            return r
        calm = load(a.calm) if a.calm else None
        if a.linearity:
            runs = []
            for item in a.linearity:
                if "=" not in item:
                    raise InputError(f"'{item}': expected DIR=IMPULSE")
                folder, imp = item.rsplit("=", 1)
                runs.append((load(folder), float(imp)))
            source = os.path.join(a.linearity[0].rsplit("=", 1)[0], "surface_history.h5")
            res = linearity(runs, calm, a.signal_to_background)
            for row in res["rows"]:
                print(f"impulse {row['impulse']:g}: median peak v_r {row['median_peak_vr_m_s']:.3e} m/s, "
                      f"(peak / impulse) / first run: median {row['median_scaled_ratio']:.3f} "
                      f"(10-90 %: {row['p10_scaled_ratio']:.3f}-{row['p90_scaled_ratio']:.3f}), "
                      f"{row['n_used']} receivers")
            print(f"{res['n_masked']} of {res['n_receivers']} receivers masked (below "
                  f"{a.signal_to_background:g} x background in some run)")
        else:
            if not a.run:
                ap.error("RUN_DIR or --linearity is required")
            source = os.path.join(a.run, "surface_history.h5")
            res = probe(load(a.run), calm, a.fraction, a.signal_to_background,
                        (a.min_chord, a.max_chord))
            print(f"v_p = {res['p_speed_m_s']:.2f} m/s (target {res['target_p_speed_m_s']}), "
                  f"c_R = {res['rayleigh_speed_m_s']:.2f} m/s, v_s = {res['s_speed_m_s']:.2f} m/s, "
                  f"peak |v| travels at {res['peak_travel_speed_m_s']:.2f} m/s, "
                  f"Q_p = {res['q_p']:.3g} at {res['centroid_frequency_hz']:.3g} Hz; "
                  f"C = {res.get('prefactor_C', math.nan):.4f}; {res['n_fitted']} receivers fitted, "
                  f"{res['n_masked']} masked of {res['n_receivers']}")
    except InputError as e:
        sys.exit(f"aggregate_probe: error: {e}")
    if a.out:
        write_json(a.out, res, like=source)  # NaN as null


if __name__ == "__main__":
    main()
