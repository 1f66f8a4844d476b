"""The report of a pipeline run (results/<case>/report/): the figures of
every stage as PNG and a static index.html that needs no network. Run by
tools/make_figures.py with Debian's /usr/bin/python3 (numpy, matplotlib,
h5py). Every caption names the parameters that made the figure, read from
the stages' <stage>.parameters.prm files."""
import glob
import html
import os
import subprocess
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import cocoa_plots as cp  # noqa: E402
import observations as obs  # noqa: E402
import cocoapy  # noqa: E402
from cocoapy import read_csv  # noqa: E402

# The observations the report holds the light curves against (doc/observations.md).
OBSERVATIONS = os.path.join(HERE, "..", "data", "observations", "dart_2022.csv")


class Run(cocoapy.Run):
    """The results of one pipeline run under root, with its system, its
    summary and the observations its light curves are held against."""

    def __init__(self, root):
        super().__init__(root)
        self.system = cocoapy.read_json(os.path.join(root, "system.json"))
        self.summary = cocoapy.read_json(os.path.join(root, "report", "summary.json"))
        # Coupling/Floor/Source = aggregate: the floor motion is a DEM
        # aggregate's (no wave stage ran); its folder, else None.
        floor = cocoapy.read_json(os.path.join(root, "floor", "floor_summary.json"))
        self.aggregate = floor.get("aggregate_run") if floor.get("source") == "aggregate" else None
        self.observations = None
        if os.path.exists(self.path("photometry", "lightcurve_apertures.csv")):
            self.observations = obs.read_observations(OBSERVATIONS)


def floor_caption(run):
    f = run.prm["floor"]
    if run.aggregate:
        return (f"Median of the radial velocity of the DEM aggregate's grains ({run.aggregate}) at most "
                f"{f.get('Coupling/Floor/Aggregate/Receiver depth')} m deep whose theta falls in each band of "
                f"{f.get('Coupling/Floor/Aggregate/Bin width')} deg (floor_bins.csv: n_receivers); main pulse bounded by stretches with "
                f"|v| < {f.get('Coupling/Floor/Quiet fraction')} of its peak for {f.get('Coupling/Floor/Quiet duration')} s, "
                f"sin^2 tapers of {f.get('Coupling/Floor/Taper')} s, rows every {f.get('Coupling/Floor/Table interval')} s")
    return (f"Median over azimuth of the radial velocity of the receivers at most {f.get('Coupling/Floor/Receiver depth')} m deep on each ring "
            f"(every {f.get('Coupling/Floor/Ring stride')} ring); main pulse bounded by stretches with |v| < {f.get('Coupling/Floor/Quiet fraction')} of its peak "
            f"for {f.get('Coupling/Floor/Quiet duration')} s, sin^2 tapers of {f.get('Coupling/Floor/Taper')} s, rows every {f.get('Coupling/Floor/Table interval')} s")


def dem_caption(run):
    d = run.prm["dem"]
    return (f"DEM box per bin: {d.get('DEM/Grains/Number')} grains of radii {d.get('DEM/Grains/Minimum radius')}-{d.get('DEM/Grains/Maximum radius')} m "
            f"({d.get('DEM/Grains/Radius distribution')}), {d.get('DEM/Grains/Density')} kg/m^3, footprint {d.get('DEM/Box/Length x')} x {d.get('DEM/Box/Length y')} m; "
            f"{d.get('DEM/Contact/Law')}, Y = {d.get('DEM/Contact/Young modulus')} Pa, A = {d.get('DEM/Contact/Damping constant')} s, mu = {d.get('DEM/Contact/Friction coefficient')}; "
            f"flight time after the table {d.get('Coupling/DEM/Flight time')} s")


def ejecta_caption(run):
    e = run.prm["ejecta"]
    return (f"Regolith layer {e.get('Coupling/Regolith/Layer thickness')} m thick, grains of {e.get('Coupling/Regolith/Grain density')} kg/m^3, "
            f"porosity {e.get('Coupling/Regolith/Porosity')}; lofted fraction of each DEM bed times the layer's mass over the bin's band")


def dust_caption(run):
    d, e = run.prm["dispersion"], run.prm["ejecta"]
    return (f"{int(run.summary['n_macro_particles'])} macro-particles from the coupling (sizes {e.get('Coupling/Ejecta/Minimum radius')}-"
            f"{e.get('Coupling/Ejecta/Maximum radius')} m, dN/ds ~ s^{e.get('Coupling/Ejecta/Power-law index')}); two-body Kepler about Dimorphos early, "
            f"Gauss-Radau with the binary, Sun and radiation pressure later (tolerance {d.get('Dispersion/Late phase/Tolerance')})")


def save(fig, path, dpi=120):
    fig.savefig(path, dpi=dpi)
    plt.close(fig)


def surface_displacement(run, out_png):
    """Radial displacement over the surface: the median over the surface
    receivers of each ring, as a theta-time map, and its peak versus theta."""
    import h5py
    with h5py.File(run.path("wave", "surface_history.h5"), "r") as f:
        t = f["time"][:]
        th = f["receivers/theta_deg"][:]
        dep = f["receivers/depth"][:]
        ur = f["radial/displacement"][:]
    rings = np.unique(np.round(th, 6))
    img = np.full((len(rings), len(t)), np.nan)
    for i, r in enumerate(rings):
        idx = np.where((np.abs(th - r) < 1e-6) & (dep == dep.min()))[0]
        img[i] = np.median(ur[:, idx], axis=1)
    fig, ax = plt.subplots(1, 2, figsize=(12, 4.4), gridspec_kw=dict(width_ratios=[1.6, 1]))
    v = np.nanpercentile(np.abs(img), 99) or 1
    m = ax[0].pcolormesh(t, rings, img, cmap="RdBu_r", vmin=-v, vmax=v, shading="auto")
    fig.colorbar(m, ax=ax[0], label="radial displacement at the surface [m] (outward > 0)")
    ax[0].set_xlabel("time after impact [s]")
    ax[0].set_ylabel("theta [deg]")
    ax[0].set_title("median over azimuth, surface receivers", fontsize=9)
    ax[1].semilogy(rings, np.clip(np.nanmax(img, axis=1), 1e-12, None), "k-", label="peak outward")
    ax[1].semilogy(rings, np.clip(-np.nanmin(img, axis=1), 1e-12, None), "k--", label="peak inward")
    ax[1].set_xlabel("theta [deg]")
    ax[1].set_ylabel("peak radial displacement [m]")
    ax[1].grid(True, which="both", alpha=0.3)
    ax[1].legend(fontsize=8)
    fig.tight_layout()
    save(fig, out_png)


def floor_pulses(run, out_png):
    bins = read_csv(run.path("floor", "floor_bins.csv"))
    fig, ax = plt.subplots(1, 2, figsize=(12, 4.4))
    cmap = plt.get_cmap("viridis")
    for k, th in enumerate(bins["theta_deg"]):
        tab = read_csv(run.path("floor", "theta_%05.1f.csv" % th))
        t0 = bins["window_start_s"][k] - bins["delay_s"][k]
        c = cmap(th / 180)
        ls = "-" if bins["run_dem"][k] else ":"
        ax[0].plot(tab["time_s"] + t0, tab["velocity_m_s"], ls, color=c, lw=0.8)
        ax[1].plot(tab["time_s"] + t0, tab["displacement_m"] * 1e3, ls, color=c, lw=0.8)
    ax[0].set_ylabel("floor velocity fed to the DEM [m/s]")
    ax[1].set_ylabel("floor displacement fed to the DEM [mm]")
    for a in ax:
        a.set_xlabel("time after impact [s]")
        a.grid(True, alpha=0.3)
    sm = plt.cm.ScalarMappable(cmap=cmap, norm=plt.Normalize(0, 180))
    fig.colorbar(sm, ax=ax, label="theta of the bin [deg] (dotted: skipped, |a| < g)")
    save(fig, out_png)


def pick_bins(bins, wanted=(10, 45, 90, 135, 170)):
    ran = [th for th, r in zip(bins["theta_deg"], bins["run_dem"]) if r]
    out = []
    for w in wanted:
        if ran:
            th = min(ran, key=lambda x: abs(x - w))
            if th not in out:
                out.append(th)
    return out


def dem_quantiles(run, out_png):
    bins = read_csv(run.path("floor", "floor_bins.csv"))
    chosen = pick_bins(bins)
    fig, ax = plt.subplots(len(chosen), 2, figsize=(12, 2.6 * max(1, len(chosen))), squeeze=False)
    for i, th in enumerate(chosen):
        q = read_csv(run.path("dem", "theta_%05.1f" % th, "quantiles.csv"))
        t = q["time_s"]
        ax[i][0].plot(t, q["floor_m"] * 1e3, "k--", label="floor")
        ax[i][0].plot(t, q["bottom_height_m"] * 1e3, label="lowest 10 %: median height")
        ax[i][0].plot(t, q["top_height_m"] * 1e3, label="highest 10 %: median height")
        dt = np.gradient(t)
        ax[i][1].plot(t, np.gradient(q["floor_m"]) / dt, "k--", label="floor velocity")
        ax[i][1].plot(t, q["bottom_vz_m_s"], label="lowest 10 %: median v_z")
        ax[i][1].plot(t, q["top_vz_m_s"], label="highest 10 %: median v_z")
        ax[i][0].set_ylabel(f"theta {th:g} deg\nheight [mm]")
        ax[i][1].set_ylabel("v_z [m/s]")
        for a in ax[i]:
            a.grid(True, alpha=0.3)
    for a in ax[-1]:
        a.set_xlabel("time in the DEM box [s]")
    ax[0][0].legend(fontsize=7)
    ax[0][1].legend(fontsize=7)
    fig.tight_layout()
    save(fig, out_png)


def launch_speeds(run, out_png):
    d = read_csv(run.path("ejecta", "speed_distribution.csv"))
    lof = read_csv(run.path("ejecta", "lofting.csv"))
    bins = read_csv(run.path("floor", "floor_bins.csv"))
    s = run.system
    fig, ax = plt.subplots(1, 2, figsize=(12, 4.4))
    lo, hi, m = d["speed_low_m_s"], d["speed_high_m_s"], d["mass_kg"]
    ax[0].stairs(m / np.log10(hi / lo), np.append(lo, hi[-1]), fill=True, alpha=0.6)
    for v, lab, c in [(s["circular_speed_m_s"], "circular speed", "C2"), (s["escape_speed_m_s"], "Dimorphos escape speed", "C3"),
                      (s["system_escape_speed_m_s"], "binary escape speed", "C1")]:
        ax[0].axvline(v, color=c, ls="--", label=f"{lab} {v:.3g} m/s")
    ax[0].set_xscale("log")
    ax[0].set_yscale("log")
    ax[0].set_ylim(bottom=max(1e-6, m[m > 0].min() / 10 / 0.1) if (m > 0).any() else 1)
    ax[0].set_xlabel("launch speed relative to the surface [m/s]")
    ax[0].set_ylabel("lofted mass per decade of speed [kg]")
    ax[0].set_title(f"the whole body: {run.summary['lofted_mass_kg']:.3g} kg lofted, "
                    f"{100 * run.summary['fraction_above_escape']:.1f} % above escape", fontsize=9)
    ax[0].legend(fontsize=7)
    ok = lof["ran_dem"] > 0
    th = lof["theta_deg"][ok]
    ax[1].fill_between(th, lof["speed_p10_m_s"][ok], lof["speed_p90_m_s"][ok], alpha=0.3, label="10-90 % of the lofted mass")
    ax[1].semilogy(th, lof["speed_p50_m_s"][ok], "k-", label="median launch speed")
    ax[1].semilogy(bins["theta_deg"], bins["peak_velocity_m_s"], "C0--", label="peak outward floor velocity")
    ax[1].axhline(s["escape_speed_m_s"], color="C3", ls="--")
    ax[1].axhline(s["system_escape_speed_m_s"], color="C1", ls="--")
    ax[1].set_xlabel("theta [deg]")
    ax[1].set_ylabel("launch speed [m/s]")
    ax[1].set_xlim(0, 180)
    ax[1].grid(True, which="both", alpha=0.3)
    ax[1].legend(fontsize=7)
    fig.tight_layout()
    save(fig, out_png)


def lofted_mass(run, out_png):
    lof = read_csv(run.path("ejecta", "lofting.csv"))
    fig, ax = plt.subplots(1, 2, figsize=(12, 4.2))
    w = np.diff(np.append(0, (lof["theta_deg"][1:] + lof["theta_deg"][:-1]) / 2)).mean() if len(lof["theta_deg"]) > 1 else 5
    ax[0].bar(lof["theta_deg"], lof["lofted_mass_kg"], width=w * 0.9, label="lofted")
    ax[0].bar(lof["theta_deg"], lof["regolith_mass_kg"], width=w * 0.9, fill=False, edgecolor="k", label="regolith of the band")
    ax[0].set_yscale("log")
    ax[0].set_xlabel("theta [deg]")
    ax[0].set_ylabel("mass per bin [kg]")
    ax[0].legend(fontsize=8)
    ax[1].plot(lof["theta_deg"], 100 * lof["fraction_lofted"], "ko-", ms=3, label="lofted fraction of the DEM bed")
    ax[1].plot(lof["theta_deg"], 100 * lof["unrecorded_rising_fraction"], "C3x", label="rising at the end but not counted (diagnostic)")
    ax[1].set_xlabel("theta [deg]")
    ax[1].set_ylabel("% of the bed's mass (glued layer excluded)")
    ax[1].set_xlim(0, 180)
    ax[1].grid(True, alpha=0.3)
    ax[1].legend(fontsize=7)
    fig.tight_layout()
    save(fig, out_png)


def heights(run, out_png):
    h = read_csv(run.path("dispersion", "height_histogram.csv"))
    fig, ax = plt.subplots(figsize=(7, 4.2))
    for t, style in zip(sorted(set(h["time_s"])), [dict(alpha=0.8), dict(alpha=0.45), dict(alpha=0.3)]):
        m = h["time_s"] == t
        lo, hi, f = h["height_low_m"][m], h["height_high_m"][m], h["mass_fraction"][m]
        ax.bar(lo, f / (hi - lo), width=hi - lo, align="edge", label="+%g s" % t, **style)
    ax.set_xlabel("height above the surface [m]")
    ax.set_ylabel("mass fraction per metre [1/m]")
    ax.set_yscale("log")
    ax.set_xlim(0, None)
    ax.legend()
    ax.set_title("Lofted dust over Dimorphos (two-body motion)", fontsize=10)
    fig.tight_layout()
    save(fig, out_png)


def optical_depth(run, out_png):
    d = read_csv(run.path("photometry", "optical_depth.csv"))
    fig, ax = plt.subplots(1, 2, figsize=(12, 4.2))
    ax[0].loglog(d["time_s"], d["tau"], "k-", label="layer model, h = median height")
    los = run.path("photometry", "line_of_sight.csv")
    if os.path.exists(los):
        l = read_csv(los)
        ax[0].loglog(l["time_s"], l["mean_tau_impacted"], "o", color="C3", label="LICIACube's view: impacted hemisphere")
        ax[0].loglog(l["time_s"], l["mean_tau_disk"], "s", color="C0", mfc="none", label="LICIACube's view: whole disk")
    ax[0].axhline(1, color="grey", ls=":")
    ax[0].set_xlabel("time after the impact [s]")
    ax[0].set_ylabel("optical depth tau")
    ax[0].legend(fontsize=7)
    ax[1].semilogx(d["time_s"], d["transmission"], "k-")
    ax[1].set_xlabel("time after the impact [s]")
    ax[1].set_ylabel("transmission exp(-tau) of the layer")
    ax[1].set_ylim(-0.02, 1.02)
    for a in ax:
        a.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    save(fig, out_png)


def brightening(run, out_png):
    d = read_csv(run.path("photometry", "lightcurve.csv"))
    fig, ax = plt.subplots(figsize=(7, 4.4))
    ax.semilogx(d["days_after_impact"], d["delta_mag"], "o-", ms=3, label="dust + nucleus - bare nucleus")
    ax.axhline(0, color="grey", lw=0.8)
    ax.invert_yaxis()
    ax.set_xlabel("days after the impact")
    ax.set_ylabel("brightening over the bare system [mag]")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    save(fig, out_png)


def observed_vs_predicted(photometry_dir, observations, out_png, title=None):
    """The predicted light curves in every aperture of lightcurve_apertures.csv
    that an observation uses, with the observations drawn over them: left the
    brightening of the system, right the dust's own magnitude (fading rates)."""
    curves = obs.read_curves(os.path.join(photometry_dir, "lightcurve_apertures.csv"))
    observed_over_curves(curves, observations, out_png, title)


def observed_over_curves(curves, observations, out_png, title=None):
    """observed_vs_predicted for curves {aperture: {column: array}} (as
    observations.read_curves gives them, or the inversion's fitted curves)."""
    aps = sorted({o["aperture_arcsec"] for o in observations if obs.find_curve(curves, o["aperture_arcsec"]) is not None})
    fig, ax = plt.subplots(len(aps), 2, figsize=(12, 3.3 * len(aps)), squeeze=False)
    axes = {}
    for i, ap in enumerate(aps):
        c = obs.find_curve(curves, ap)
        t = c["days_after_impact"]
        ax[i, 0].semilogx(t, c["delta_mag"], "o-", ms=3, color="C0", label="predicted: system - bare system")
        ax[i, 0].axhline(0, color="grey", lw=0.8)
        ax[i, 0].invert_yaxis()
        ax[i, 0].set_ylabel(f'{ap:g}" aperture: brightening [mag]')
        ax[i, 1].plot(t, c["mag_dust"], "o-", ms=3, color="C1", label="predicted: dust alone")
        ax[i, 1].invert_yaxis()
        ax[i, 1].set_xlim(0, 25)
        ax[i, 1].set_ylabel("dust magnitude")
        axes[ap] = (ax[i, 0], ax[i, 1])
    obs.draw(axes, observations, curves)
    for a in ax.flat:
        a.grid(True, which="both", alpha=0.3)
        a.legend(fontsize=7)
    ax[-1, 0].set_xlabel("days after the impact")
    ax[-1, 1].set_xlabel("days after the impact")
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    save(fig, out_png)


def fits_png(fits, png):
    subprocess.run([sys.executable, os.path.join(HERE, "fits_to_png.py"), fits, png], check=True,
                   stdout=subprocess.DEVNULL)


def wave_figures(run):
    """The wave stage's figures (none when the floor motion is an aggregate's)."""
    if run.aggregate:
        return []
    wc = cp.wave_caption(run.path("wave"))
    w = run.prm["wave"]
    wave = run.path("wave")
    sj = run.system
    return [
        ("wave_cross_section.png", "Radial velocity on a cross-section",
         "Radial velocity on the plane through the centre, the impact point and the spin axis at the times "
         f"Wave/Receivers/Cross-section times = {w.get('Wave/Receivers/Cross-section times')} s; " + wc,
         lambda p: cp.cross_sections([wave], p)),
        ("wave_velocity_histories.png", "Radial velocity of near-surface receivers",
         "Radial velocity versus time at surface receivers (one azimuth) at several theta; " + wc,
         lambda p: cp.velocity_histories(wave, p)),
        ("wave_peaks_vs_theta.png", "Peak outward radial velocity and acceleration",
         f"Peak outward radial velocity and acceleration versus theta, receivers down to Wave/Receivers/Receiver depth = "
         f"{w.get('Wave/Receivers/Receiver depth')} m, with Dimorphos' escape speed {sj['escape_speed_m_s']:.3g} m/s, the binary's "
         f"{sj['system_escape_speed_m_s']:.3g} m/s, the surface gravity {sj['surface_gravity_m_s2']:.3g} m/s^2 and Didymos' pull "
         f"{sj['didymos_acceleration_m_s2']:.3g} m/s^2; " + wc,
         lambda p: cp.peaks_vs_theta(wave, p)),
        ("wave_rise_vs_peak.png", "Rise time versus peak velocity",
         f"Rise time of the radial velocity from {w.get('Wave/Receivers/Rise low')} to {w.get('Wave/Receivers/Rise high')} m/s "
         "versus its peak, every receiver; " + wc,
         lambda p: cp.rise_vs_peak(wave, p)),
        ("wave_surface_displacement.png", "Radial displacement over the surface",
         "Median over azimuth of the radial displacement of the surface receivers versus theta and time, and its peaks; " + wc,
         lambda p: surface_displacement(run, p)),
    ]


def figure_list(run):
    """(file, title, caption, draw) for every figure of the report."""
    figs = wave_figures(run) + [
        ("floor_pulses.png", "Floor pulses fed to the DEM",
         "Floor velocity and displacement of each theta bin's DEM table, in the wave's time; " + floor_caption(run),
         lambda p: floor_pulses(run, p)),
        ("dem_quantiles.png", "DEM quantile curves",
         "Floor, median height and median vertical velocity of the lowest and the highest 10 % of the free grains (by height) "
         "in the DEM boxes of a few bins; " + dem_caption(run),
         lambda p: dem_quantiles(run, p)),
        ("launch_speeds.png", "Launch-speed distribution",
         "Lofted mass per decade of launch speed over the whole body (left) and the launch speeds per bin (right); "
         + ejecta_caption(run) + "; " + dem_caption(run),
         lambda p: launch_speeds(run, p)),
        ("lofted_mass.png", "Lofted mass per bin",
         "Lofted mass and regolith mass of each theta bin, and the lofted fraction of each DEM bed; " + ejecta_caption(run),
         lambda p: lofted_mass(run, p)),
        ("height_histogram.png", "Heights of the dust at +100 s",
         "Mass fraction per metre of height above the surface at Dispersion/Early phase/Snapshot times = "
         f"{run.p('dispersion', 'Dispersion/Early phase/Snapshot times')} s; " + dust_caption(run),
         lambda p: heights(run, p)),
        ("optical_depth.png", "Optical depth and transmission",
         "Optical depth of the dust layer of height h = median height (PHYSICS.md section 6) filled with the lofted mass "
         f"{float(run.p('photometry', 'Photometry/Layer/Total mass')):.3g} kg of radii {run.p('photometry', 'Photometry/Layer/Minimum radius')}-"
         f"{run.p('photometry', 'Photometry/Layer/Maximum radius')} m (mass exponent {float(run.p('photometry', 'Photometry/Layer/Mass distribution exponent')):.3g}, "
         f"k_e = {run.p('photometry', 'Photometry/Layer/Extinction efficiency')}), and along LICIACube's lines of sight through the macro-particles; "
         + dust_caption(run),
         lambda p: optical_depth(run, p)),
        ("brightening.png", "Brightening seen from Earth",
         f"Brightening of the system in a {run.p('photometry', 'Photometry/Earth/Aperture radius')} arcsec aperture over the bare system "
         f"({run.p('photometry', 'Photometry/Earth/Output band')}), dust albedo {run.p('photometry', 'Photometry/Dust/Geometric albedo')}, "
         f"{run.p('photometry', 'Photometry/Dust/Phase function')} phase function; " + dust_caption(run),
         lambda p: brightening(run, p)),
    ]
    if run.observations is not None:
        figs.append(("observations.png", "Predicted light curves against DART's observations",
                     f"Predicted brightening and dust magnitude in the apertures of the observations "
                     f"({os.path.relpath(OBSERVATIONS, os.path.join(HERE, '..'))}), each observation drawn over the curve of its aperture: "
                     "the peak brightening at the predicted peak's epoch, the return to the pre-impact brightness at its level, each fading "
                     "rate as a dashed line of that slope from the predicted dust magnitude at the window's start. Residuals in the table "
                     "above. Dust and nucleus are solar-coloured, so a brightening does not depend on the band; " + dust_caption(run),
                     lambda p: observed_vs_predicted(run.path("photometry"), run.observations, p)))
    for t in run.p("photometry", "Photometry/Spacecraft/Times").replace(" ", "").split(","):
        if t and os.path.exists(run.path("photometry", f"spacecraft_{t}s.fits")):
            figs.append((f"liciacube_{t}s.png", f"LICIACube's view at +{t} s",
                         f"Dimorphos through its dust from a flyby at {run.p('photometry', 'Photometry/Spacecraft/Speed')} m/s passing "
                         f"{run.p('photometry', 'Photometry/Spacecraft/Closest approach distance')} m away at +"
                         f"{run.p('photometry', 'Photometry/Spacecraft/Closest approach time')} s, {run.p('photometry', 'Photometry/Spacecraft/Pixels')} pixels "
                         f"over {run.p('photometry', 'Photometry/Spacecraft/Field of view')} deg; " + dust_caption(run),
                         lambda p, f=run.path("photometry", f"spacecraft_{t}s.fits"): fits_png(f, p)))
    for t in run.p("photometry", "Photometry/Sky image/Times").replace(" ", "").split(","):
        if t and os.path.exists(run.path("photometry", f"sky_{t}s.fits")):
            figs.append((f"sky_{t}s.png", f"The system from Earth at +{float(t) / 86400:g} d",
                         f"Synthetic image, {run.p('photometry', 'Photometry/Sky image/Pixels')} pixels of "
                         f"{run.p('photometry', 'Photometry/Sky image/Pixel scale')} arcsec, seeing {run.p('photometry', 'Photometry/Sky image/Seeing')} arcsec; "
                         + dust_caption(run),
                         lambda p, f=run.path("photometry", f"sky_{t}s.fits"): fits_png(f, p)))
    return figs


APPROXIMATIONS = [
    "Wave: small-strain continuum with the .prm's rheology (the nominal: rate-independent Drucker-Prager elastoplasticity about the "
    "self-gravity prestress with constant Q = 5, the rheology whose peak radial velocities agree best with the material-matched DEM "
    "aggregate's: RMS log10 0.42, a factor 2.6, over the bins above its background; only narrowly better than Q = 10, and worse than it "
    "on the bins where the aggregate's signal is at least 10 times its background; doc/wave.md). It under-predicts the aggregate by "
    "2.6-4 times within 30 deg of the impact and over-predicts by 1.4-4.5 times from 80 to 120 deg; the aggregate took twice the "
    "continuum's momentum. The impact is the synthetic projectile of "
    "PHYSICS.md section 2 in contact with the surface. The elastoplastic far field is not mesh-converged: from 6 m to 4.25 m elements the "
    "peak radial velocities at 30-180 deg fall by about 30 % (doc/wave.md, refinement study of the elastoplastic nominal).",
    "wave -> dem: a bin's floor motion is the pointwise median of the radial velocity over its ring's receivers near the surface; "
    "its displacement is that velocity integrated; only the main pulse (between quiet stretches) is fed to the DEM, tapered to rest at both ends.",
    "DEM: the nominal box is reduced (larger grains, a softer contact law than the regolith's Y = 1e10 Pa) so that it can follow a pulse of "
    "tenths of a second within minutes; contact durations stay far below the pulse's time scale. prm/dimorphos_paper.prm has the faithful regolith.",
    "dem -> surface: the lofted fraction of a DEM bed stands for the whole layer of the bin's band; launch velocities do not depend on grain size; "
    "van der Waals cohesion (Coupling/Cohesion) holds the grains smaller than the radius at which it equals their inertia under the bin's peak "
    "inward floor acceleration; launch directions are turned by a random azimuth; sizes follow the regolith's size law (Coupling/Ejecta/Size law).",
    "The lofted mass cannot exceed the assumed regolith layer (Coupling/Regolith) over the shaken bins: where the floor accelerates far beyond "
    "the local gravity (about 4.6e-5 m/s^2) the whole bed leaves, and the lofted mass, the optical depth and the brightening then scale with that "
    "assumed layer. Grains still rising but not yet counted as launched at the end of a box run are left out (lofting.csv, unrecorded_rising_fraction).",
    "Dispersion and photometry: as doc/dispersion.md and doc/photometry.md (spherical bodies, single scattering, approximate frame orientation).",
]


def fmt(x, spec=".4g"):
    """A number of summary.json (null: not computed)."""
    return "not computed" if x is None else format(x, spec)


def spread(s, key, spec=".4g", scale=1):
    """A DEM-derived number of summary.json as 'value +- std (N seeds)' when
    the run has an ensemble of packing seeds per bin, else 'value'."""
    v = s[key]
    text = fmt(None if v is None else scale * v, spec)
    u = s.get("uncertainty")
    if u and key in u and u[key]["std"] is not None:
        text += f" \u00b1 {scale * u[key]['std']:.2g} ({int(u['n_seeds_per_bin'])} seeds)"
    return text


def sampling_error(run):
    """The line-of-sight optical depths' macro-particle sampling errors at
    the summary's snapshot time (photometry/line_of_sight.csv), or None."""
    path = run.path("photometry", "line_of_sight.csv")
    if not os.path.exists(path):
        return None
    los = read_csv(path)
    if "sampling_error_tau_impacted" not in los:
        return None
    k = np.flatnonzero(np.abs(los["time_s"] - run.summary["snapshot_time_s"]) < 1e-6)
    if not len(k):
        return None
    return los["sampling_error_tau_impacted"][k[0]], los["sampling_error_tau_disk"][k[0]]


def write_html(run, figs, out_dir):
    s = run.summary
    err = sampling_error(run)
    rows = [
        ("Lofted mass", f"{spread(s, 'lofted_mass_kg')} kg"),
        ("Fraction above Dimorphos' escape speed", f"{spread(s, 'fraction_above_escape', '.3g', 100)} % (v_esc = {s['escape_speed_m_s']:.3g} m/s)"),
        ("Fraction above the binary's escape speed", f"{spread(s, 'fraction_above_system_escape', '.3g', 100)} %"),
        (f"Optical depth at +{s['snapshot_time_s']:g} s", f"{spread(s, 'optical_depth_layer')} (layer model; transmission {s['transmission_layer']:.3g}); "
         f"LICIACube's view through the macro-particles: {spread(s, 'optical_depth_line_of_sight_impacted')} over the impacted hemisphere, "
         f"{spread(s, 'optical_depth_line_of_sight_disk')} over the disk"
         + (f"; their macro-particle sampling error (bootstrap over the macro-particles) \u00b1 {err[0]:.2g} and \u00b1 {err[1]:.2g}" if err else "")),
        ("Peak brightening", f"{spread(s, 'peak_brightening_mag', '.3f')} mag at +{s['peak_brightening_days']:.3g} d"),
        ("Largest peak outward surface velocity", f"{s['max_peak_vr_m_s']:.3g} m/s"
         + (" (of the aggregate's receivers)" if run.aggregate else "")),
        ("Theta bins (DEM run / all; pulses cut by the record's end)", f"{int(s['n_bins_dem'])} / {int(s['n_bins'])}; {int(s['n_bins_truncated'])}"),
    ]
    timing = run.path("pipeline_timing.csv")
    times = read_csv(timing) if os.path.exists(timing) else None
    e = html.escape
    out = ["<!DOCTYPE html>", '<html lang="en"><head><meta charset="utf-8">',
           "<title>cocoa report: " + e(os.path.basename(os.path.normpath(run.root))) + "</title>",
           "<style>body{font-family:sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;color:#222}"
           "img{max-width:100%;border:1px solid #ccc}figure{margin:2em 0}figcaption{font-size:0.9em;color:#444}"
           "table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:4px 8px;text-align:left}</style>",
           "</head><body>",
           "<h1>cocoa: from DART's impact on Dimorphos to the light curve</h1>",
           f"<p>Results in <code>{e(os.path.abspath(run.root))}</code>. Every number and figure below was computed by this run; "
           "the parameters of each stage are in its folder (<code>&lt;stage&gt;/&lt;stage&gt;.parameters.prm</code>).</p>",
           "<h2>Summary</h2><table>"]
    if run.aggregate:
        rows.insert(0, ("Floor motion from", f"the DEM rubble-pile aggregate run {run.aggregate} "
                        "(Coupling/Floor/Source = aggregate; no wave stage was run)"))
    out += [f"<tr><th>{e(k)}</th><td>{e(v)}</td></tr>" for k, v in rows]
    out.append("</table>")
    if s.get("uncertainty"):
        u = s["uncertainty"]
        out.append(f"<p>\u00b1: the spread over {int(u['n_seeds_per_bin'])} DEM boxes per bin with different packing seeds "
                   "(sample standard deviation of the members; the value is the ensemble's, each member weighted 1/N). "
                   "Lofted mass and fractions: each member's own; optical depths and brightening: propagated from each member's "
                   "lofted mass (the dispersion and photometry ran once, on the ensemble; summary.json, 'uncertainty'). "
                   "An approximation: on the nominal the line-of-sight optical depth's propagated spread was 7 times smaller "
                   "than that of the members' own pipelines, the brightening's 2.5 times larger (doc/dem.md, the nominal with "
                   "three seeds per bin).</p>")
    if times is not None:
        out.append("<h3>Wall time of the stages (last run of each)</h3><table><tr><th>stage</th><th>wall time [s]</th></tr>")
        out += [f"<tr><td>{e(str(n))}</td><td>{t:.1f}</td></tr>" for n, t in zip(times["stage"], times["wall_time_s"])]
        out.append("</table>")
    if run.observations is not None:
        res = obs.residuals(run.observations, obs.read_curves(run.path("photometry", "lightcurve_apertures.csv")))
        cocoapy.write_json(os.path.join(out_dir, "residuals.json"), {"residuals": res},
                           like=os.path.join(run.root, "report", "summary.json"))
        out.append("<h2>Against the observations</h2><table><tr><th>id</th><th>quantity</th><th>aperture</th><th>observed</th>"
                   "<th>predicted</th><th>predicted - observed</th><th>in sigma</th><th>source</th></tr>")
        for r in res:
            m = f"{r['model']:.3g}" if np.isfinite(r["model"]) else "- (" + r["note"] + ")"
            d = f"{r['residual']:+.3g}" if np.isfinite(r["residual"]) else "-"
            z = f"{r['z']:+.1f}" if np.isfinite(r["z"]) else "-"
            out.append(f"<tr><td>{e(r['id'])}</td><td>{e(r['quantity'])}</td><td>{r['aperture_arcsec']:g}\"</td>"
                       f"<td>{r['observed']:g} &plusmn; {r['uncertainty']:g} {e(r['unit'])}</td><td>{e(m)}</td><td>{e(d)}</td>"
                       f"<td>{e(z)}</td><td>{e(r['source'])}</td></tr>")
        out.append("</table><p>Peak and return time: the brightening of the system (dust + nucleus over the bare nucleus); "
                   "fading rates: the slope of the dust's own magnitude over the window (the paper removed the system's light). "
                   "The windows and the return level not given by the sources are stated in the observation file.</p>")
    out.append("<h2>Approximations</h2><ul>" + "".join(f"<li>{e(a)}</li>" for a in APPROXIMATIONS) + "</ul>")
    out.append("<h2>Figures</h2>")
    for name, title, caption, _ in figs:
        out.append(f'<figure id="{e(name[:-4])}"><h3>{e(title)}</h3><img src="{e(name)}" alt="{e(title)}">'
                   f"<figcaption>{e(caption)}</figcaption></figure>")
    out.append("</body></html>")
    with open(os.path.join(out_dir, "index.html.tmp"), "w") as f:
        f.write("\n".join(out) + "\n")
    os.replace(os.path.join(out_dir, "index.html.tmp"), os.path.join(out_dir, "index.html"))


def make_report(root):
    run = Run(root)
    out_dir = run.path("report")
    os.makedirs(out_dir, exist_ok=True)
    figs = figure_list(run)
    for name, title, _, draw in figs:
        draw(os.path.join(out_dir, name))
    write_html(run, figs, out_dir)
    return out_dir, len(figs)
