"""Figures from cocoa's result files (Debian's python3-numpy, -matplotlib,
-h5py; run with /usr/bin/python3). Each function reads a stage's output
folder and writes one PNG; captions name the parameters that made it."""
import os

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np


from cocoapy import read_csv, read_json  # noqa: E402,F401  (the readers of every tools/ script)


def wave_caption(wave_dir):
    s = read_json(os.path.join(wave_dir, "wave_summary.json"))
    return (f"first {s['end_time_s']:.3g} s after impact; degree {int(s['degree'])}, {int(s['n_cells'])} cells, {s['n_dofs']:.3g} dofs, "
            f"dt = {s['time_step_s']:.3g} s;\nrho = {s['density_kg_m3']:.0f} kg/m^3, "
            f"vp = {s['p_speed_m_s']:.0f} m/s, vs = {s['s_speed_m_s']:.0f} m/s; "
            f"{s['source_time_function']} pulse of {s['source_duration_s']:.3g} s, "
            f"{s['prescribed_momentum_kg_m_s']:.3g} kg m/s")


def peaks_vs_theta(wave_dir, out_png):
    """Peak outward radial velocity and acceleration versus theta, with the
    escape speeds, the surface gravity and Didymos' pull marked."""
    b = read_csv(os.path.join(wave_dir, "theta_bins.csv"))
    r = read_csv(os.path.join(wave_dir, "surface_summary.csv"))
    sysj = read_json(os.path.join(wave_dir, "system.json"))
    fig, ax = plt.subplots(1, 2, figsize=(12, 4.6))
    th = b["theta_deg"]
    surf = r["depth_m"] == 0
    for a, key, unit, title in [(ax[0], "vr", "m/s", "peak outward radial velocity"),
                                (ax[1], "ar", "m/s$^2$", "peak outward radial acceleration")]:
        a.scatter(r["theta_deg"], np.clip(r[f"peak_{key}_m_s" if key == "vr" else "peak_ar_m_s2"], 1e-12, None),
                  s=6, c="0.6", label="receivers (all azimuths, depths)")
        med = b["median_peak_vr_m_s"] if key == "vr" else b["median_peak_ar_m_s2"]
        mx = b["max_peak_vr_m_s"] if key == "vr" else b["max_peak_ar_m_s2"]
        a.semilogy(th, med, "k-", lw=2, label="median over azimuth and depth")
        a.semilogy(th, mx, "k--", lw=1, label="max over azimuth and depth")
        if key == "vr":
            a.axhline(sysj["escape_speed_m_s"], color="C3", label=f"Dimorphos escape speed {sysj['escape_speed_m_s']:.3g} m/s")
            a.axhline(sysj["system_escape_speed_m_s"], color="C1", label=f"binary escape speed {sysj['system_escape_speed_m_s']:.3g} m/s")
        else:
            a.axhline(sysj["surface_gravity_m_s2"], color="C3", label=f"surface gravity {sysj['surface_gravity_m_s2']:.3g} m/s$^2$")
            a.axhline(sysj["didymos_acceleration_m_s2"], color="C1", label=f"Didymos' pull {sysj['didymos_acceleration_m_s2']:.3g} m/s$^2$")
        a.set_xlabel("angular distance from the impact point theta [deg]")
        a.set_ylabel(f"{title} [{unit}]")
        a.set_xlim(0, 180)
        a.grid(True, which="both", alpha=0.3)
        a.legend(fontsize=7, loc="lower left")
    fig.suptitle("Peak outward radial motion of surface and near-surface points", fontsize=11)
    fig.text(0.5, 0.005, wave_caption(wave_dir), ha="center", fontsize=7)
    fig.tight_layout(rect=(0, 0.06, 1, 0.95))
    fig.savefig(out_png, dpi=130)
    plt.close(fig)


def rise_vs_peak(wave_dir, out_png):
    r = read_csv(os.path.join(wave_dir, "surface_summary.csv"))
    ok = np.isfinite(r["rise_time_s"]) & (r["peak_vr_m_s"] > 0)
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    sc = ax.scatter(r["peak_vr_m_s"][ok], np.maximum(r["rise_time_s"][ok], 1e-4),
                    c=r["theta_deg"][ok], s=10, cmap="viridis")
    fig.colorbar(sc, ax=ax, label="theta [deg]")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("peak outward radial velocity [m/s]")
    ax.set_ylabel("rise time of radial velocity, 1e-4 -> 1e-3 m/s [s]")
    ax.grid(True, which="both", alpha=0.3)
    s = read_json(os.path.join(wave_dir, "wave_summary.json"))
    spacing = s["end_time_s"] / max(1, s["n_samples"] - 1)  # receivers' sample spacing
    ax.set_title("Rise time versus peak velocity (crossings interpolated linearly between "
                 f"samples {spacing:.2g} s apart)", fontsize=9)
    fig.text(0.5, 0.005, wave_caption(wave_dir), ha="center", fontsize=6.5)
    fig.tight_layout(rect=(0, 0.06, 1, 1))
    fig.savefig(out_png, dpi=130)
    plt.close(fig)


def cross_sections(wave_dirs, out_png, labels=None, vmax=None, caption=None):
    """Radial velocity on the plane through the centre, the impact point and
    the spin axis, at each stored time; one row per result folder, one
    colour scale for all panels."""
    import h5py
    data = []
    for d in wave_dirs:
        with h5py.File(os.path.join(d, "cross_section.h5"), "r") as f:
            data.append((f["x"][:], f["y"][:], f["time"][:], f["radial_velocity"][:]))
    if vmax is None:
        vmax = max(np.nanpercentile(np.abs(v), 99) for _, _, _, v in data)
    nrow, ncol = len(data), max(len(t) for _, _, t, _ in data)
    fig, axes = plt.subplots(nrow, ncol, figsize=(4.4 * ncol + 1.2, 4.2 * nrow), squeeze=False,
                             constrained_layout=True)
    for i, (x, y, t, v) in enumerate(data):
        for j in range(ncol):
            a = axes[i][j]
            if j >= len(t):
                a.axis("off")
                continue
            im = a.pcolormesh(x, y, v[j], cmap="RdBu_r", vmin=-vmax, vmax=vmax, shading="auto")
            a.set_aspect("equal")
            a.set_title(f"{labels[i] + ': ' if labels else ''}t = {t[j]:.2f} s", fontsize=9)
            a.set_xlabel("towards the impact point [m]")
            a.set_ylabel("towards the spin axis [m]")
            a.plot([x.max() * 0.98], [0], "k>", ms=6)
    fig.colorbar(im, ax=axes, label="radial velocity [m/s] (outward > 0)", shrink=0.85)
    if caption:
        fig.suptitle(caption, fontsize=7)
    fig.savefig(out_png, dpi=120)
    plt.close(fig)


def velocity_histories(wave_dir, out_png, thetas=(10, 30, 60, 90, 120, 150, 180)):
    import h5py
    with h5py.File(os.path.join(wave_dir, "surface_history.h5"), "r") as f:
        t = f["time"][:]
        th = f["receivers/theta_deg"][:]
        dep = f["receivers/depth"][:]
        az = f["receivers/azimuth_deg"][:]
        vr = f["radial/velocity"][:]
    fig, ax = plt.subplots(figsize=(8, 4.8))
    # The nearest ring of receivers to each wanted theta (the receivers'
    # theta step is a parameter), surface level, first azimuth.
    rings = np.unique(np.round(th[dep == dep.min()], 6))
    shown = []
    for want in thetas:
        ring = rings[np.argmin(np.abs(rings - want))]
        if ring in shown:
            continue
        shown.append(ring)
        on = (np.abs(th - ring) < 1e-6) & (dep == dep.min())
        idx = np.where(on & (az == az[on].min()))[0]
        if len(idx):
            ax.plot(t, vr[:, idx[0]], lw=1, label=f"theta = {ring:g} deg")
    ax.set_xlabel("time after impact [s]")
    ax.set_ylabel("radial velocity at the surface [m/s]")
    ax.set_yscale("symlog", linthresh=1e-3)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7)
    fig.text(0.5, 0.005, wave_caption(wave_dir), ha="center", fontsize=6.5)
    fig.tight_layout(rect=(0, 0.06, 1, 1))
    fig.savefig(out_png, dpi=130)
    plt.close(fig)


def displacement_vs_theta(wave_dir, out_png):
    b = read_csv(os.path.join(wave_dir, "theta_bins.csv"))
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    ax.semilogy(b["theta_deg"], np.clip(b["median_peak_ur_m"], 1e-12, None), "k-", label="median")
    ax.semilogy(b["theta_deg"], np.clip(b["max_peak_ur_m"], 1e-12, None), "k--", label="max")
    ax.set_xlabel("theta [deg]")
    ax.set_ylabel("peak outward radial displacement [m]")
    ax.set_xlim(0, 180)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.text(0.5, 0.005, wave_caption(wave_dir), ha="center", fontsize=6.5)
    fig.tight_layout(rect=(0, 0.06, 1, 1))
    fig.savefig(out_png, dpi=130)
    plt.close(fig)
