#!/usr/bin/python3
"""Residuals of a predicted light curve against the observations.

usage: tools/compare_observations.py PHOTOMETRY_DIR [--observations FILE] [--plot PNG] [--json FILE]

PHOTOMETRY_DIR holds lightcurve_apertures.csv (cocoa-photometry, or the
photometry/ folder of a pipeline run). Prints the residual table (Markdown);
exit code 2 for a bad observation file (the message names the file and row)."""
import argparse
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import observations as obs  # noqa: E402
from cocoapy import write_json  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("photometry_dir")
    ap.add_argument("--observations", default=os.path.join(HERE, "..", "data", "observations", "dart_2022.csv"))
    ap.add_argument("--plot", help="draw the observations over the predicted curves into this PNG")
    ap.add_argument("--title", help="title of the figure")
    ap.add_argument("--json", help="write the residuals to this file ({\"residuals\": [...], \"provenance\": ...})")
    a = ap.parse_args()
    try:
        o = obs.read_observations(a.observations)
    except obs.ObservationError as e:
        print("compare_observations: " + str(e), file=sys.stderr)
        return 2
    curves = obs.read_curves(os.path.join(a.photometry_dir, "lightcurve_apertures.csv"))
    res = obs.residuals(o, curves)
    print(obs.format_table(res))
    if a.json:
        manifest = os.path.join(a.photometry_dir, "photometry.run.json")
        write_json(a.json, {"residuals": res}, like=manifest if os.path.exists(manifest) else None)
    if a.plot:
        import cocoa_report
        cocoa_report.observed_vs_predicted(a.photometry_dir, o, a.plot, a.title)
    return 0


if __name__ == "__main__":
    sys.exit(main())
