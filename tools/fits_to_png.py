#!/usr/bin/python3
"""A cocoa FITS image (sky_*.fits or spacecraft_*.fits) as a PNG with a
scale bar and the direction to the Sun.

    tools/fits_to_png.py results/photometry/sky_86400s.fits doc/figures/sky_1d.png
"""
import argparse
import math

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from cocoapy import read_fits

ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("fits")
ap.add_argument("png")
ap.add_argument("--title")
ap.add_argument("--bar", type=float, help="scale bar length (km for sky images, m for spacecraft views)")
a = ap.parse_args()

img, h = read_fits(a.fits)
ny, nx = img.shape
fig, ax = plt.subplots(figsize=(6.2, 6))
sky = "PA_SUN" in h
if sky:
    # Surface brightness in mag/arcsec^2 from counts (MAGZP), log stretch.
    mu = h["MAGZP"] - 2.5 * np.log10(np.maximum(img, 1e-30) / h["PIXSCALE"] ** 2)
    lim = (np.nanpercentile(mu, 0.05), min(np.nanpercentile(mu, 99.5), np.nanpercentile(mu, 0.05) + 12))
    im = ax.imshow(mu, origin="lower", cmap="magma_r", vmin=lim[0], vmax=lim[1])
    fig.colorbar(im, ax=ax, shrink=0.8, label="surface brightness [mag/arcsec$^2$] (%s)" % h.get("FILTER", ""))
    per_px, unit = h["PIXSC_KM"], "km"
    pa = math.radians(h["PA_SUN"])
    sun = (-math.sin(pa), math.cos(pa))  # east is left
    for d, lab in (((0, 1), "N"), ((-1, 0), "E")):  # north up, east left
        tip = (0.9 + 0.1 * d[0], 0.08 + 0.1 * d[1])
        ax.annotate("", xy=tip, xytext=(0.9, 0.08), xycoords="axes fraction",
                    arrowprops=dict(arrowstyle="->", color="w"))
        ax.text(tip[0] + 0.025 * d[0], tip[1] + 0.025 * d[1], lab, color="w",
                transform=ax.transAxes, ha="center", va="center")
    title = "Didymos system from Earth, %s (+%.3g d)\nr = %.4f au, $\\Delta$ = %.4f au, phase %.1f$^\\circ$" % (
        h["DATE-OBS"][:16], h["T_IMPACT"] / 86400, h["R_HELIO"], h["DELTA"], h["PHANG"])
else:
    v = np.sqrt(np.maximum(img, 0))
    lit = v[v > 0]
    im = ax.imshow(v, origin="lower", cmap="gray", vmin=0,
                   vmax=np.nanpercentile(lit, 99.8) if lit.size else 1)
    cb = fig.colorbar(im, ax=ax, shrink=0.8, label="sqrt(I/F)")
    per_px, unit = h["PIXSC_M"], "m"
    n = math.hypot(h["SUN_X"], h["SUN_Y"]) or 1
    sun = (h["SUN_X"] / n, h["SUN_Y"] / n)
    title = "Dimorphos from a LICIACube-like flyby, +%g s\n%.1f km, phase %.1f$^\\circ$, <exp(-tau)> on the disk %.2g" % (
        h["T_IMPACT"], h["DIST_KM"], h["PHANG"], h["MEANTRN"])
# Sun arrow from the image centre's upper-left corner region.
x0, y0, L = 0.14 * nx, 0.86 * ny, 0.1 * nx
ax.annotate("", xy=(x0 + L * sun[0], y0 + L * sun[1]), xytext=(x0, y0),
            arrowprops=dict(arrowstyle="->", color="gold", lw=2))
ax.text(x0, y0 - 0.05 * ny, "Sun", color="gold", ha="center")
# Scale bar: a round length near a fifth of the image.
width = per_px * nx
bar = a.bar or 10 ** math.floor(math.log10(width / 5)) * min([1, 2, 5], key=lambda k: abs(
    10 ** math.floor(math.log10(width / 5)) * k - width / 5))
ax.plot([0.06 * nx, 0.06 * nx + bar / per_px], [0.06 * ny] * 2, color="c", lw=3)
ax.text(0.06 * nx + 0.5 * bar / per_px, 0.09 * ny, "%g %s" % (bar, unit), color="c", ha="center")
ax.set_xticks([])
ax.set_yticks([])
ax.set_title(a.title or title, fontsize=10)
fig.tight_layout()
fig.savefig(a.png, dpi=110)
print("wrote", a.png)
