#!/usr/bin/python3
"""Figures of the DEM stage (doc/dem.md).

  dem_plot.py quantiles RUN_DIR --out PNG [--title T]
      median height and vertical velocity of the lowest and highest 10 % of
      the grains, and the floor, versus time (RUN_DIR/quantiles.csv)
  dem_plot.py histogram RUN_DIR [RUN_DIR ...] --out PNG [--labels A,B,...] [--title T]
      launch-speed histograms (RUN_DIR/launches.h5) with Dimorphos' escape
      speed and the binary's marked
  dem_plot.py compare CSV CSV [CSV ...] --labels A,B,... --out PNG
      quantile curves of several runs overlaid (the LAMMPS comparison)
"""
import argparse
import os
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cocoapy import read_csv  # noqa: E402


def table(path):
    return read_csv(path)


def quantiles(args):
    q = table(os.path.join(args.runs[0], "quantiles.csv"))
    t = q["time_s"] * 1e3
    fig, ax = plt.subplots(1, 2, figsize=(11, 4))
    ax[0].plot(t, q["floor_m"] * 1e3, "k--", label="floor h(t)")
    ax[0].plot(t, q["bottom_height_m"] * 1e3, label="lowest 10 %: median height")
    ax[0].plot(t, q["top_height_m"] * 1e3, label="highest 10 %: median height")
    ax[0].set_xlabel("time [ms]")
    ax[0].set_ylabel("height above the floor's rest position [mm]")
    ax[0].legend(fontsize=8)
    dt = np.gradient(q["time_s"])
    ax[1].plot(t, np.gradient(q["floor_m"]) / dt, "k--", label="floor velocity")
    ax[1].plot(t, q["bottom_vz_m_s"], label="lowest 10 %: median v_z")
    ax[1].plot(t, q["top_vz_m_s"], label="highest 10 %: median v_z")
    ax[1].set_xlabel("time [ms]")
    ax[1].set_ylabel("vertical velocity [m/s]")
    ax[1].legend(fontsize=8)
    fig.suptitle(args.title or args.runs[0])
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)


def histogram(args):
    fig, ax = plt.subplots(figsize=(7, 4))
    names = args.labels.split(",") if args.labels else \
        [os.path.basename(os.path.normpath(run)) for run in args.runs]
    if len(names) != len(args.runs):
        raise SystemExit(f"--labels has {len(names)} names for {len(args.runs)} runs")
    for run, name in zip(args.runs, names):
        with h5py.File(os.path.join(run, "launches.h5")) as f:
            e = f["histogram/speed_edges_m_s"][()]
            c = f["histogram/counts"][()]
            n = f.attrs["n_grains"]
            v_esc = f.attrs["escape_speed_m_s"]
            v_sys = f.attrs["system_escape_speed_m_s"]
            fe, fs = f.attrs["fraction_above_escape"], f.attrs["fraction_above_system_escape"]
        label = f"{name}: {int(c.sum())} of {int(n)} launched; " \
                f"{100 * fe:.0f} % > v_esc, {100 * fs:.0f} % > v_esc,binary"
        ax.stairs(c, e, label=label)
    ax.axvline(v_esc, color="k", ls="--", label=f"Dimorphos escape speed {v_esc:.3f} m/s")
    ax.axvline(v_sys, color="r", ls=":", label=f"binary escape speed {v_sys:.3f} m/s")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_ylim(bottom=0.5)
    ax.set_xlabel("launch speed [m/s]")
    ax.set_ylabel("grains per bin")
    ax.legend(fontsize=7, loc="upper left")
    if args.title:
        ax.set_title(args.title)
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)


def compare(args):
    labels = args.labels.split(",") if args.labels else args.runs
    fig, ax = plt.subplots(1, 2, figsize=(11, 4))
    for path, lab in zip(args.runs, labels):
        q = table(path)
        t = q["time_s"] * 1e3
        l0, = ax[0].plot(t, q["bottom_height_m"] * 1e3, label=f"{lab}: lowest 10 %")
        ax[0].plot(t, q["top_height_m"] * 1e3, color=l0.get_color(), ls="--", label=f"{lab}: highest 10 %")
        ax[1].plot(t, q["bottom_vz_m_s"], color=l0.get_color(), label=f"{lab}: lowest 10 %")
        ax[1].plot(t, q["top_vz_m_s"], color=l0.get_color(), ls="--", label=f"{lab}: highest 10 %")
    ax[0].set_ylabel("median height [mm]")
    ax[1].set_ylabel("median v_z [m/s]")
    for a in ax:
        a.set_xlabel("time [ms]")
        a.legend(fontsize=7)
    fig.suptitle(args.title or "quantile curves")
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("what", choices=["quantiles", "histogram", "compare"])
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--out", required=True)
    ap.add_argument("--title", default="")
    ap.add_argument("--labels", default="")
    args = ap.parse_args()
    {"quantiles": quantiles, "histogram": histogram, "compare": compare}[args.what](args)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
