#!/usr/bin/python3
"""Figures of doc/cross_validation.md: the continuum (wave stage) and the
discrete (DEM aggregate) results side by side.

usage: tools/plot_cross_validation.py WAVE_DIR DEM_DIR OUT_DIR [--calibrated DIR]

Writes into OUT_DIR:
  cross_validation_sections.png  radial velocity on the section plane at the
                                 section times of both runs (rows: wave, DEM),
                                 one symmetric colour scale for all panels
                                 (the 99th percentile of |v_r| over both);
  cross_validation_peaks.png     peak outward radial velocity versus theta:
                                 every receiver (dots) and the medians of
                                 10-degree bins (lines), log scale; with
                                 --calibrated, the calibrated wave run too.
"""
import argparse
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import numpy as np  # noqa: E402
import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import cocoa_plots  # noqa: E402
from cocoapy import read_csv  # noqa: E402


def summary(d):
    return read_csv(os.path.join(d, "surface_summary.csv"))


def binned(theta, y, width=10.0):
    centres, med = [], []
    for lo in np.arange(0, 180, width):
        k = (theta >= lo) & (theta < lo + width) & np.isfinite(y) & (y > 0)
        if np.any(k):
            centres.append(lo + width / 2)
            med.append(np.median(y[k]))
    return np.array(centres), np.array(med)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("wave")
    ap.add_argument("dem")
    ap.add_argument("out")
    ap.add_argument("--calibrated", help="a wave run with the calibrated speeds and Q")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)

    cocoa_plots.cross_sections([a.wave, a.dem], os.path.join(a.out, "cross_validation_sections.png"),
                               labels=["wave (continuum)", "DEM aggregate"],
                               caption=f"wave: {os.path.abspath(a.wave)}   DEM: {os.path.abspath(a.dem)}")

    fig, ax = plt.subplots(figsize=(7, 4.5))
    runs = [(a.wave, "wave (nominal)", "C0")]
    if a.calibrated:
        runs.append((a.calibrated, "wave (calibrated)", "C2"))
    runs.append((a.dem, "DEM aggregate", "C3"))
    for d, label, colour in runs:
        s = summary(d)
        k = s["depth_m"] <= 7
        th, v = s["theta_deg"][k], s["peak_vr_m_s"][k]
        ax.plot(th, np.where(v > 0, v, np.nan), ".", ms=2, color=colour, alpha=0.3)
        c, m = binned(th, v)
        ax.plot(c, m, "o-", ms=4, color=colour, label=f"{label} (bin median)")
    ax.set_yscale("log")
    ax.set_xlabel("theta: angle impact point - centre - receiver [deg]")
    ax.set_ylabel("peak outward radial velocity [m/s]")
    ax.set_xlim(0, 180)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "cross_validation_peaks.png"), dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    main()
