#!/usr/bin/python3
"""The pipeline's report draws the observations (issue 18's done-when: the
report of tools/run-nominal holds its light curves against DART's).
On a pipeline run's folder RUN (the tiny pipeline's, as every run's report
is made by the same code, tools/cocoa_report.py):

1. report/index.html has the section "Against the observations" with one
   table row per observation of data/observations/dart_2022.csv (its id),
   and the figure observations.png, which exists and is a PNG;
2. report/residuals.json lists the same observations in the same order,
   each model value equal to what tools/observations.py gives from the
   run's photometry/lightcurve_apertures.csv (NaN where it gives none);
3. controls: the same check on a copy of the report without the figure,
   and on one whose residuals.json lacks an observation, must fail.
usage: check_report_observations.py RUN_DIR"""
import html
import json
import math
import os
import re
import shutil
import sys
import tempfile

src = os.environ["COCOA_SOURCE"]
sys.path.insert(0, os.path.join(src, "tools"))
import observations as obs  # noqa: E402

DATA = os.path.join(src, "data", "observations", "dart_2022.csv")


def problems(run, report):
    """What is missing or wrong in report (a folder like RUN/report) about
    the observations; an empty list if nothing."""
    out = []
    observed = obs.read_observations(DATA)
    ids = [o["id"] for o in observed]
    page = open(os.path.join(report, "index.html")).read()
    if "<h2>Against the observations</h2>" not in page:
        out.append("index.html has no section 'Against the observations'")
    rows = [html.unescape(x) for x in re.findall(r"<tr><td>([^<]*)</td><td>(?:peak_brightening|return_time|fading_rate)", page)]
    if rows != ids:
        out.append(f"index.html's residual rows {rows}, the observations {ids}")
    if 'src="observations.png"' not in page:
        out.append("index.html does not show observations.png")
    png = os.path.join(report, "observations.png")
    if not os.path.exists(png):
        out.append(f"{png} does not exist")
    elif open(png, "rb").read(8) != b"\x89PNG\r\n\x1a\n":
        out.append(f"{png} is not a PNG")
    path = os.path.join(report, "residuals.json")
    if not os.path.exists(path):
        return out + [f"{path} does not exist"]
    res = json.load(open(path))["residuals"]
    if [r["id"] for r in res] != ids:
        out.append(f"residuals.json's ids {[r['id'] for r in res]}, the observations {ids}")
        return out
    again = obs.residuals(observed, obs.read_curves(os.path.join(run, "photometry", "lightcurve_apertures.csv")))
    for r, a in zip(res, again):
        m = math.nan if r["model"] is None else r["model"]
        same = (math.isnan(m) and math.isnan(a["model"])) or abs(m - a["model"]) <= 1e-9 * max(1, abs(a["model"]))
        if not same:
            out.append(f"residuals.json {r['id']}: model {r['model']}, from the light curve {a['model']}")
    return out


def main():
    run = sys.argv[1]
    report = os.path.join(run, "report")
    failures = []
    found = problems(run, report)
    for p in found:
        print("FAIL " + p)
    if found:
        failures.append("the report")
    else:
        print(f"ok   {report}: the residual table of {len(obs.read_observations(DATA))} observations, "
              "observations.png, residuals.json equal to the light curve's residuals")

    tmp = tempfile.mkdtemp(prefix="cocoa-report-obs-")
    try:
        no_fig = os.path.join(tmp, "no_figure")
        shutil.copytree(report, no_fig)
        os.remove(os.path.join(no_fig, "observations.png"))
        c1 = problems(run, no_fig)
        print(("ok   " if c1 else "FAIL ") + f"control without observations.png found: {c1}")
        if not c1:
            failures.append("control without the figure")
        short = os.path.join(tmp, "short_residuals")
        shutil.copytree(report, short)
        p = os.path.join(short, "residuals.json")
        d = json.load(open(p))
        d["residuals"] = d["residuals"][1:]
        json.dump(d, open(p, "w"))
        c2 = problems(run, short)
        print(("ok   " if c2 else "FAIL ") + f"control with an observation missing in residuals.json found: {c2}")
        if not c2:
            failures.append("control with a residual missing")
    finally:
        shutil.rmtree(tmp)
    if failures:
        print("FAILED: " + ", ".join(failures))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
