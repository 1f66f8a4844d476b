#!/usr/bin/python3
"""Brightening of the Didymos system over the bare system versus time, from
cocoa-photometry's lightcurve.csv files (one curve per LABEL=PATH).

    tools/plot_brightening.py doc/figures/brightening.png "1 v_esc=results/speed-study/1/photometry/lightcurve.csv" ...
"""
import argparse

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

from cocoapy import read_csv

ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("png")
ap.add_argument("curves", nargs="+", help="LABEL=lightcurve.csv")
ap.add_argument("--title", default="Brightening in a 5\" aperture")
a = ap.parse_args()

fig, ax = plt.subplots(figsize=(7, 4.4))
for item in a.curves:
    label, path = item.split("=", 1)
    d = read_csv(path)
    ax.semilogx(d["days_after_impact"], d["delta_mag"], "o-", ms=3, label=label)
ax.axhline(0, color="grey", lw=0.8)
ax.invert_yaxis()
ax.set_xlabel("days after the impact")
ax.set_ylabel("brightening over the bare system [mag]")
ax.set_title(a.title)
ax.legend(fontsize=8)
fig.tight_layout()
fig.savefig(a.png, dpi=120)
print("wrote", a.png)
