#!/usr/bin/python3
"""Compare wave runs of several rheologies with a DEM aggregate over their
common time window (doc/wave.md, "Rheology of the nominal case").

usage: compare_rheologies.py AGGREGATE_DIR [--calm CALM_DIR] --runs NAME=DIR ...
                             [--out DIR] [--window T] [--aggregate-window T]
                             [--bin-width DEG] [--max-depth M]

For every run (and the aggregate) the peaks are taken from surface_history.h5
within [0, T], T the shortest record (or --window, if shorter): peak outward
radial velocity, acceleration and displacement, and the first arrival (|v|
above 5 % of its peak in the window). Receivers deeper than --max-depth are
left out; each theta bin of --bin-width degrees is represented by the median
of its receivers. The agreement of a run with the aggregate is the RMS of
log10(aggregate / run) of peak v_r over the bins where both exceed the
aggregate's background (per bin, the median over its receivers of the peak
|v_r| of the calm aggregate run, which has the same packing but no impact;
without --calm nothing is masked).

Reported beside it, not used to choose:
* the RMS log10 of peak a_r over the same bins;
* the arrival-time RMS over the same bins, and over the bins where the
  aggregate's peak is at least 20 times its background (there 5 % of the
  peak lies above the background, so the first arrival is the impact's
  signal, not the calm pile's creep);
* the peak v_r agreement with each run's peaks scaled by the momentum ratio
  p_aggregate / p_run (the aggregate's momentum_transfer_ratio m0 v0 of its
  summary.json, the run's delivered_momentum_kg_m_s of wave_summary.json):
  what a body that responded linearly to the delivered momentum would give.
  The elastoplastic continuum is not linear, so this is a bound on how much
  of the disagreement the momentum difference could explain, not a
  correction.

With --aggregate-window T the aggregate and its calm twin are read over
[0, T] (at most their records) while the runs keep their common window: an
estimate over unequal windows, for runs shorter than the aggregate's arrivals
whose own peaks are all in their records (rheologies.json states both
windows). Without it every record has the same window.

Writes OUT/rheologies.csv (per bin and run), OUT/rheologies.json (the
agreement numbers and energy budgets), OUT/rheologies.md (the tables) and
OUT/rheologies.png.
"""
import argparse, os, sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cocoapy import read_h5, read_json, write_json  # noqa: E402

CLEAN_SIGNAL = 20.0  # peak / background above which 5 % of the peak is signal
SUMMARY_KEYS = ("rheology", "source_model", "end_time_s", "energy_source_work_J", "energy_kinetic_J",
                "energy_stored_J", "energy_attenuation_dissipated_J", "energy_plastic_dissipated_J",
                "energy_prestress_work_J", "energy_balance_error_J", "energy_max_balance_error_relative",
                "injected_to_residual_energy", "projectile_restitution", "delivered_momentum_kg_m_s",
                "max_yielded_fraction")


def history(run_dir):
    path = os.path.join(run_dir, "surface_history.h5")
    if not os.path.exists(path):
        sys.exit(f"compare_rheologies: '{path}' does not exist")
    return path


def first_arrivals(t, speed):
    """Per receiver, the first time |v| exceeds 5 % of its peak (NaN if at rest)."""
    arrival = np.full(speed.shape[1], np.nan)
    for i in range(speed.shape[1]):
        s = speed[:, i]
        if s.max() > 0:
            arrival[i] = t[int(np.argmax(s > 0.05 * s.max()))]
    return arrival


def peaks(run_dir, t_end, max_depth):
    """Per-receiver peaks within [0, t_end] of run_dir/surface_history.h5."""
    h, _ = read_h5(history(run_dir), ["time", "receivers/theta_deg", "receivers/depth", "radial/velocity",
                                      "radial/acceleration", "radial/displacement", "velocity"])
    keep = h["time"] <= t_end + 1e-9
    sel = h["receivers/depth"] <= max_depth + 1e-9
    vr = h["radial/velocity"][keep][:, sel]
    out = {"theta": h["receivers/theta_deg"][sel], "vr": vr.max(axis=0), "vr_abs": np.abs(vr).max(axis=0),
           "ar": h["radial/acceleration"][keep][:, sel].max(axis=0),
           "ur": h["radial/displacement"][keep][:, sel].max(axis=0)}
    speed = np.linalg.norm(h["velocity"][keep][:, sel], axis=2)
    out["arrival"] = first_arrivals(h["time"][keep], speed)
    return out


def binned(p, width):
    """Median of each metric per theta bin: receiver i in bin round(theta_i / width)
    (Python's round, as tools/cocoa-compare bins, so the two give the same numbers)."""
    index = np.array([int(round(t / width)) for t in p["theta"]])
    keys = sorted(set(index))
    med = {k: np.array([np.nanmedian(p[k][index == b]) for b in keys])
           for k in ("vr", "vr_abs", "ar", "ur", "arrival")}
    return np.array(keys) * width, med


def end_time(run_dir):
    h, _ = read_h5(history(run_dir), ["time"])
    return float(h["time"][-1])


def rms(x):
    x = x[np.isfinite(x)]
    return float(np.sqrt(np.mean(x ** 2))) if x.size else None


def aggregate_momentum(agg_dir):
    """The aggregate's delivered momentum [kg m/s] from its summary.json, or None."""
    path = os.path.join(agg_dir, "summary.json")
    if not os.path.exists(path):
        return None
    s = read_json(path)
    try:
        return s["momentum_transfer_ratio"] * s["projectile_mass_kg"] * s["projectile_speed_m_s"]
    except KeyError:
        return None


def run_summary(run_dir):
    sj = os.path.join(run_dir, "wave_summary.json")
    if not os.path.exists(sj):
        return {}
    s = read_json(sj)
    return {k: s.get(k) for k in SUMMARY_KEYS}


def agreement(dem, background, w, summ, p_agg):
    """The agreement numbers of one run's binned peaks w with the aggregate's."""
    use = (dem["vr"] > background) & (w["vr"] > background)
    clean = use & (dem["vr"] >= CLEAN_SIGNAL * background)
    lr = np.log10(dem["vr"][use] / w["vr"][use])
    la = np.log10(dem["arrival"] / w["arrival"])
    lacc = np.log10(dem["ar"][use] / w["ar"][use])
    r = {"bins_used": int(use.sum()), "rms_log10_peak_vr": rms(lr), "mean_log10_peak_vr": float(np.mean(lr)),
         "rms_log10_peak_ar": rms(lacc), "mean_log10_peak_ar": float(np.mean(lacc)),
         "rms_log10_arrival": rms(la[use]), "bins_clean": int(clean.sum()),
         "rms_log10_arrival_clean": rms(la[clean]), "mean_log10_arrival_clean": float(np.nanmean(la[clean]))
         if clean.any() else None}
    p_run = summ.get("delivered_momentum_kg_m_s")
    if p_agg and p_run:
        f = p_agg / p_run
        ls = np.log10(dem["vr"][use] / (f * w["vr"][use]))
        r.update({"momentum_ratio": f, "rms_log10_peak_vr_momentum_scaled": rms(ls),
                  "mean_log10_peak_vr_momentum_scaled": float(np.mean(ls))})
    return r


def write_tables(path, theta, rows, result, names):
    def g(x):
        return "-" if x is None else f"{x:.3g}"

    with open(path, "w") as f:
        f.write(f"window [0, {result['window_s']:.3f}] s (aggregate: [0, {result['aggregate_window_s']:.3f}] s, "
                f"{result['windows_are']})\n\n")
        f.write("| theta [deg] | " + " | ".join(names) + " | DEM aggregate | aggregate background |\n")
        f.write("|---" * (len(names) + 3) + "|\n")
        for i, t in enumerate(theta):
            cells = [g(rows[f"{n}_peak_vr_m_s"][i]) for n in names]
            f.write(f"| {t:g} | " + " | ".join(cells) +
                    f" | {g(rows['dem_peak_vr_m_s'][i])} | {g(rows['dem_background_vr_m_s'][i])} |\n")
        f.write("\n| run | bins | RMS log10 peak v_r | mean log10(DEM / wave) | momentum ratio | "
                "RMS, peaks x momentum ratio | mean, scaled | RMS log10 arrival (same bins) | "
                "clean bins | RMS log10 arrival (clean) | mean log10 arrival (clean) | RMS log10 peak a_r |\n")
        f.write("|---" * 12 + "|\n")
        for n in names:
            r = result["runs"][n]
            f.write(f"| {n} | {r['bins_used']} | {g(r['rms_log10_peak_vr'])} | {g(r['mean_log10_peak_vr'])} | "
                    f"{g(r.get('momentum_ratio'))} | {g(r.get('rms_log10_peak_vr_momentum_scaled'))} | "
                    f"{g(r.get('mean_log10_peak_vr_momentum_scaled'))} | {g(r['rms_log10_arrival'])} | "
                    f"{r['bins_clean']} | {g(r['rms_log10_arrival_clean'])} | {g(r['mean_log10_arrival_clean'])} | "
                    f"{g(r['rms_log10_peak_ar'])} |\n")


def plot(path, theta, rows, dem, background, names, t_end, max_depth):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return
    fig, ax = plt.subplots(1, 3, figsize=(15, 4.4))
    for n in names:
        ax[0].semilogy(theta, rows[f"{n}_peak_vr_m_s"], "-o", ms=3, label=n)
        ax[1].semilogy(theta, rows[f"{n}_peak_ar_m_s2"], "-o", ms=3, label=n)
        ax[2].plot(theta, rows[f"{n}_arrival_s"], "-o", ms=3, label=n)
    ax[0].semilogy(theta, dem["vr"], "k-s", ms=4, label="DEM aggregate")
    ax[1].semilogy(theta, dem["ar"], "k-s", ms=4, label="DEM aggregate")
    clean = dem["vr"] >= CLEAN_SIGNAL * background
    ax[2].plot(theta[clean], dem["arrival"][clean], "k-s", ms=4, label="DEM aggregate (peak >= 20 x background)")
    # The seed's aggregate (../shared/observations/seed_aggregate.md): 1e-3 to
    # 1e-2 m/s at 30-40 deg; peak accelerations above the surface gravity
    # (4.6e-5 m/s^2) beyond 60 deg.
    ax[0].fill_between([30, 40], 1e-3, 1e-2, color="tab:red", alpha=0.3, label="seed, 30-40 deg")
    ax[1].axhline(4.57e-5, color="tab:red", ls="--", label="surface gravity (seed: exceeded beyond 60 deg)")
    if background.max() > 0:
        ax[0].semilogy(theta, background, color="grey", ls=":", label="aggregate background")
    ax[0].set_ylabel("peak outward v_r [m/s]")
    ax[1].set_ylabel("peak outward a_r [m/s^2]")
    ax[2].set_ylabel("first arrival (5 % of peak |v|) [s]")
    for x in ax:
        x.set_xlabel("theta [deg]")
        x.grid(alpha=0.3)
    ax[0].legend(fontsize=7)
    ax[1].legend(fontsize=7)
    fig.suptitle(f"median over receivers <= {max_depth:g} m deep, window [0, {t_end:.2f}] s")
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def parse():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("aggregate")
    ap.add_argument("--calm")
    ap.add_argument("--runs", nargs="+", required=True, metavar="NAME=DIR")
    ap.add_argument("--out", default="compare_rheologies")
    ap.add_argument("--window", type=float, help="end of the window [s], if shorter than every record")
    ap.add_argument("--aggregate-window", type=float,
                    help="read the aggregate and the calm run over [0, T] instead (unequal windows: an estimate)")
    ap.add_argument("--bin-width", type=float, default=10)
    ap.add_argument("--max-depth", type=float, default=7)
    return ap.parse_args()


def main():
    a = parse()
    runs = dict(r.split("=", 1) for r in a.runs)
    t_end = min([end_time(a.aggregate)] + [end_time(d) for d in runs.values()] + ([a.window] if a.window else []))
    t_agg = t_end
    if a.aggregate_window:
        t_agg = min([a.aggregate_window, end_time(a.aggregate)] + ([end_time(a.calm)] if a.calm else []))
    theta, dem = binned(peaks(a.aggregate, t_agg, a.max_depth), a.bin_width)
    background = np.zeros_like(theta, dtype=float)
    if a.calm:
        th, cb = binned(peaks(a.calm, t_agg, a.max_depth), a.bin_width)
        assert np.array_equal(th, theta), "the calm run has other theta bins"
        background = cb["vr_abs"]
    p_agg = aggregate_momentum(a.aggregate)
    os.makedirs(a.out, exist_ok=True)
    result = {"window_s": t_end, "aggregate_window_s": t_agg,
              "windows_are": "equal" if t_agg == t_end else "unequal: an estimate (--aggregate-window)",
              "aggregate_background_vr_m_s": background.tolist(),
              "aggregate_momentum_kg_m_s": p_agg, "runs": {}}
    rows = {"theta_deg": theta, "dem_peak_vr_m_s": dem["vr"], "dem_peak_ar_m_s2": dem["ar"],
            "dem_arrival_s": dem["arrival"], "dem_background_vr_m_s": background}
    for name, d in runs.items():
        th, w = binned(peaks(d, t_end, a.max_depth), a.bin_width)
        assert np.array_equal(th, theta), f"{name}: different theta bins"
        summ = run_summary(d)
        result["runs"][name] = {**agreement(dem, background, w, summ, p_agg), **summ}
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
    write_tables(os.path.join(a.out, "rheologies.md"), theta, rows, result, list(runs))
    best = min(result["runs"], key=lambda n: result["runs"][n]["rms_log10_peak_vr"])
    print(f"window [0, {t_end:.3f}] s (aggregate [0, {t_agg:.3f}] s), aggregate background |v_r| per bin "
          f"{background.min():.3g} to {background.max():.3g} m/s")
    for n, r in result["runs"].items():
        arr = r["rms_log10_arrival"]
        print(f"{n:22s} RMS log10 peak v_r {r['rms_log10_peak_vr']:.3f} over {r['bins_used']} bins"
              f" (mean {r['mean_log10_peak_vr']:+.3f}); arrival-time RMS "
              f"{'nan' if arr is None else f'{arr:.3f}'}")
    print(f"best in peak v_r: {best}")
    plot(os.path.join(a.out, "rheologies.png"), theta, rows, dem, background, list(runs), t_end, a.max_depth)


if __name__ == "__main__":
    main()
