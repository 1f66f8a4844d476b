#!/usr/bin/python3
"""Histogram of the dust's height above Dimorphos' surface at the early
snapshot times, from cocoa-dispersion's height_histogram.csv.

    tools/plot_heights.py results/dispersion/height_histogram.csv doc/figures/height_histogram.png
"""
import argparse

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from cocoapy import read_csv

ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("histogram")
ap.add_argument("png")
ap.add_argument("--heights", help="heights.csv, for the median line")
a = ap.parse_args()

h = read_csv(a.histogram)
fig, ax = plt.subplots(figsize=(7, 4.2))
for t, style in zip(sorted(set(h["time_s"])), [dict(alpha=0.8), dict(alpha=0.45)]):
    m = h["time_s"] == t
    lo, hi, f = h["height_low_m"][m], h["height_high_m"][m], h["mass_fraction"][m]
    ax.bar(lo, f / (hi - lo), width=hi - lo, align="edge", label="+%g s" % t, **style)
    # mass-weighted median from the histogram
    c = np.cumsum(f) / f.sum()
    med = hi[np.searchsorted(c, 0.5)]
    ax.axvline(med, color=ax.patches[-1].get_facecolor(), ls="--", lw=1)
ax.set_xlabel("height above the surface [m]")
ax.set_ylabel("mass fraction per metre [1/m]")
ax.set_title("Dust over Dimorphos: two-body motion, reference ejecta model\n(dashed: median height)")
ax.legend()
ax.set_xlim(0, None)
fig.tight_layout()
fig.savefig(a.png, dpi=120)
print("wrote", a.png)
