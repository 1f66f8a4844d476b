#!/usr/bin/python3
"""The pipeline summaries of bench/run_pipeline_rheologies.sh as a Markdown
table (doc/wave.md): lofted mass, fraction above the escape speed, optical
depth at +167 s, peak brightening in each aperture of lightcurve_apertures.csv.
usage: pipeline_rheology_table.py RESULTS_DIR NAME..."""
import os, sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cocoapy import read_csv, read_json  # noqa: E402

root, names = sys.argv[1], sys.argv[2:]
rows = []
apertures = None
for n in names:
    s = read_json(os.path.join(root, n, "report", "summary.json"))
    peak = {}
    lc = read_csv(os.path.join(root, n, "photometry", "lightcurve_apertures.csv"),
                  numeric=["aperture_arcsec", "delta_mag", "days_after_impact"])
    for a, d, day in zip(lc["aperture_arcsec"], lc["delta_mag"], lc["days_after_impact"]):
        if d < peak.get(a, (0, 0))[0]:
            peak[a] = (d, day)
    apertures = sorted(peak)
    rows.append((n, s, peak))
print("| wave rheology | lofted mass [kg] | above escape | tau at +167 s (layer) | "
      + " | ".join(f'peak brightening {a:g}"' for a in apertures) + " |")
print("|" + "---|" * (4 + len(apertures)))
for n, s, peak in rows:
    print(f"| {n} | {s['lofted_mass_kg']:.3g} | {100 * s['fraction_above_escape']:.1f} % | "
          f"{s['optical_depth_layer']:.3g} | "
          + " | ".join(f"{peak[a][0]:.2f} mag at +{peak[a][1]:.2g} d" for a in apertures) + " |")
