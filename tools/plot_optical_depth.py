#!/usr/bin/python3
"""Optical depth of the dust layer over the impacted hemisphere versus time
(cocoa-photometry's optical_depth.csv), with the optical depth along
LICIACube's lines of sight through the simulated particles
(line_of_sight.csv) as points.

    tools/plot_optical_depth.py results/photometry/optical_depth.csv doc/figures/optical_depth.png \
        --los results/photometry-liciacube/line_of_sight.csv
"""
import argparse

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

from cocoapy import read_csv

ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("optical_depth")
ap.add_argument("png")
ap.add_argument("--los", help="line_of_sight.csv")
ap.add_argument("--layer", action="append", default=[],
                help="LABEL=optical_depth.csv: another layer model to draw")
a = ap.parse_args()

d = read_csv(a.optical_depth)
fig, ax = plt.subplots(figsize=(7, 4.2))
ax.loglog(d["time_s"], d["tau"], "k-", label="layer model of PHYSICS.md 6 (1-10 mm), h = median height")
for item in a.layer:
    label, path = item.split("=", 1)
    e = read_csv(path)
    ax.loglog(e["time_s"], e["tau"], "--", label=label)
ax.axhline(1, color="grey", lw=0.8, ls=":")
if a.los:
    l = read_csv(a.los)
    ax.loglog(l["time_s"], l["mean_tau_impacted"], "o", color="C3",
              label="simulated grains, LICIACube's view: impacted hemisphere")
    ax.loglog(l["time_s"], l["mean_tau_disk"], "s", color="C0", mfc="none",
              label="simulated grains, LICIACube's view: whole disk")
ax.set_xlabel("time after the impact [s]")
ax.set_ylabel("optical depth tau")
ax2 = ax.twinx()
ax2.set_yscale("log")
ax2.set_ylim(ax.get_ylim())
ticks = [t for t in [0.01, 0.1, 1, 3, 10, 30] if ax.get_ylim()[0] <= t <= ax.get_ylim()[1]]
ax2.set_yticks(ticks)
ax2.set_yticklabels(["%.3g" % __import__("math").exp(-t) for t in ticks])
ax2.set_ylabel("transmission exp(-tau)")
ax.legend(fontsize=8, loc="lower left")
ax.set_title("Optical depth of the dust over Dimorphos")
fig.tight_layout()
fig.savefig(a.png, dpi=120)
print("wrote", a.png)
