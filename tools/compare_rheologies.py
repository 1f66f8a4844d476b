#!/usr/bin/python3
"""Compare wave runs of several rheologies with a DEM aggregate over their
common time window (doc/wave.md, "Rheology of the nominal case").

usage: compare_rheologies.py AGGREGATE_DIR [--calm CALM_DIR] --runs NAME=DIR ...
                             [--out DIR] [--bin-width DEG] [--max-depth M]

For every run (and the aggregate) the peaks are taken from surface_history.h5
within [0, T], T the shortest record: peak outward radial velocity,
acceleration and displacement, and the first arrival (|v| above 5 % of its
peak in the window). Receivers deeper than --max-depth are left out; each
theta bin of --bin-width degrees is represented by the median of its
receivers. The agreement of a run with the aggregate is the RMS of
log10(aggregate / run) of peak v_r over the bins where both exceed the
aggregate's background (per bin, the median over its receivers of the peak
|v_r| of the calm aggregate run, which has the same packing but no impact;
without --calm nothing is masked). The
arrival-time RMS over the same bins is reported beside it as a metric not
used to choose. Writes OUT/rheologies.csv (per bin and run), OUT/rheologies.json
(the agreement numbers and energy budgets) and OUT/rheologies.png.
"""
import argparse, os, sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cocoapy import read_h5, read_json, write_json  # noqa: E402


def peaks(run_dir, t_end, max_depth):
    """Per-receiver peaks within [0, t_end] of run_dir/surface_history.h5."""
    path = os.path.join(run_dir, "surface_history.h5")
    if not os.path.exists(path):
        sys.exit(f"compare_rheologies: '{path}' does not exist")
    h, _ = read_h5(path, ["time", "receivers/theta_deg", "receivers/depth", "radial/velocity",
                          "radial/acceleration", "radial/displacement", "velocity"])
    t = h["time"]
    keep = t <= t_end + 1e-9
    theta = h["receivers/theta_deg"]
    depth = h["receivers/depth"]
    vr = h["radial/velocity"][keep]
    ar = h["radial/acceleration"][keep]
    ur = h["radial/displacement"][keep]
    speed = np.linalg.norm(h["velocity"][keep], axis=2)
    t = t[keep]
    sel = depth <= max_depth + 1e-9
    out = {"theta": theta[sel], "vr": vr.max(axis=0)[sel], "ar": ar.max(axis=0)[sel],
           "ur": ur.max(axis=0)[sel], "vr_abs": np.abs(vr).max(axis=0)[sel]}
    arrival = np.full(speed.shape[1], np.nan)
    for i in range(speed.shape[1]):
        s = speed[:, i]
        if s.max() > 0:
            k = int(np.argmax(s > 0.05 * s.max()))
            arrival[i] = t[k]
    out["arrival"] = arrival[sel]
    return out, t[-1]


def binned(p, width):
    edges = np.arange(0, 180 + width, width)
    centres, med = [], {k: [] for k in ("vr", "ar", "ur", "arrival")}
    for c in edges:
        m = np.abs(p["theta"] - c) <= width / 2 + 1e-9
        if not m.any():
            continue
        centres.append(c)
        for k in med:
            med[k].append(np.nanmedian(p[k][m]))
    return np.array(centres), {k: np.array(v) for k, v in med.items()}


def end_time(run_dir):
    h, _ = read_h5(os.path.join(run_dir, "surface_history.h5"), ["time"])
    return float(h["time"][-1])


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("aggregate")
    ap.add_argument("--calm")
    ap.add_argument("--runs", nargs="+", required=True, metavar="NAME=DIR")
    ap.add_argument("--out", default="compare_rheologies")
    ap.add_argument("--bin-width", type=float, default=10)
    ap.add_argument("--max-depth", type=float, default=7)
    a = ap.parse_args()
    runs = dict(r.split("=", 1) for r in a.runs)
    t_end = min([end_time(a.aggregate)] + [end_time(d) for d in runs.values()])
    agg, _ = peaks(a.aggregate, t_end, a.max_depth)
    theta, dem = binned(agg, a.bin_width)
    background = np.zeros_like(theta, dtype=float)
    if a.calm:
        calm, _ = peaks(a.calm, t_end, a.max_depth)
        calm["vr"] = calm["vr_abs"]
        th, cb = binned(calm, a.bin_width)
        assert np.array_equal(th, theta), "the calm run has other theta bins"
        background = cb["vr"]
    os.makedirs(a.out, exist_ok=True)
    result = {"window_s": t_end, "aggregate_background_vr_m_s": background.tolist(), "runs": {}}
    rows = {"theta_deg": theta, "dem_peak_vr_m_s": dem["vr"], "dem_peak_ar_m_s2": dem["ar"],
            "dem_arrival_s": dem["arrival"], "dem_background_vr_m_s": background}
    for name, d in runs.items():
        p, _ = peaks(d, t_end, a.max_depth)
        th, w = binned(p, a.bin_width)
        assert np.array_equal(th, theta), f"{name}: different theta bins"
        use = (dem["vr"] > background) & (w["vr"] > background)
        lr = np.log10(dem["vr"][use] / w["vr"][use])
        la = np.log10(dem["arrival"][use] / w["arrival"][use])
        la = la[np.isfinite(la)]
        summ = {}
        sj = os.path.join(d, "wave_summary.json")
        if os.path.exists(sj):
            s = read_json(sj)
            summ = {k: s.get(k) for k in ("rheology", "source_model", "energy_source_work_J",
                                          "energy_kinetic_J", "energy_stored_J",
                                          "energy_attenuation_dissipated_J",
                                          "energy_plastic_dissipated_J", "energy_prestress_work_J",
                                          "energy_balance_error_J", "energy_max_balance_error_relative",
                                          "injected_to_residual_energy", "projectile_restitution",
                                          "delivered_momentum_kg_m_s", "max_yielded_fraction")}
        result["runs"][name] = {
            "bins_used": int(use.sum()),
            "rms_log10_peak_vr": float(np.sqrt(np.mean(lr ** 2))),
            "mean_log10_peak_vr": float(np.mean(lr)),
            "rms_log10_arrival": float(np.sqrt(np.mean(la ** 2))) if la.size else None,
            **summ}
        rows[f"{name}_peak_vr_m_s"] = w["vr"]
        rows[f"{name}_peak_ar_m_s2"] = w["ar"]
        rows[f"{name}_arrival_s"] = w["arrival"]
    keys = list(rows)
    with open(os.path.join(a.out, "rheologies.csv"), "w") as f:
        f.write(",".join(keys) + "\n")
        for i in range(len(theta)):
            f.write(",".join(f"{rows[k][i]:.6g}" for k in keys) + "\n")
    write_json(os.path.join(a.out, "rheologies.json"), result,
               like=os.path.join(a.aggregate, "surface_history.h5"))
    best = min(result["runs"], key=lambda n: result["runs"][n]["rms_log10_peak_vr"])
    print(f"window [0, {t_end:.3f}] s, aggregate background |v_r| per bin "
          f"{background.min():.3g} to {background.max():.3g} m/s")
    for n, r in result["runs"].items():
        arr = r["rms_log10_arrival"]
        print(f"{n:22s} RMS log10 peak v_r {r['rms_log10_peak_vr']:.3f} over {r['bins_used']} bins"
              f" (mean {r['mean_log10_peak_vr']:+.3f}); arrival-time RMS "
              f"{'nan' if arr is None else f'{arr:.3f}'}")
    print(f"best in peak v_r: {best}")
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
        for n in runs:
            ax[0].semilogy(theta, rows[f"{n}_peak_vr_m_s"], "-o", ms=3, label=n)
            ax[1].semilogy(theta, rows[f"{n}_peak_ar_m_s2"], "-o", ms=3, label=n)
        ax[0].semilogy(theta, dem["vr"], "k-s", ms=4, label="DEM aggregate")
        ax[1].semilogy(theta, dem["ar"], "k-s", ms=4, label="DEM aggregate")
        # The seed's aggregate (../shared/observations/seed_aggregate.md):
        # 1e-3 to 1e-2 m/s at 30-40 deg.
        ax[0].fill_between([30, 40], 1e-3, 1e-2, color="tab:red", alpha=0.3, label="seed, 30-40 deg")
        if background.max() > 0:
            ax[0].semilogy(theta, background, color="grey", ls=":", label="aggregate background")
        ax[0].set_ylabel("peak outward v_r [m/s]")
        ax[1].set_ylabel("peak outward a_r [m/s^2]")
        for x in ax:
            x.set_xlabel("theta [deg]")
            x.grid(alpha=0.3)
        ax[0].legend(fontsize=7)
        fig.suptitle(f"median over receivers <= {a.max_depth:g} m deep, window [0, {t_end:.2f}] s")
        fig.tight_layout()
        fig.savefig(os.path.join(a.out, "rheologies.png"), dpi=110)
    except ImportError:
        pass


if __name__ == "__main__":
    main()
