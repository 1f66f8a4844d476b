"""Observations of the DART ejecta as data (data/observations/*.csv) and the
residuals of a predicted light curve against them (doc/observations.md).

Each row of an observation file is one published quantity:
  peak_brightening  largest brightening of the system over the bare system
                    [mag, > 0], the model's: -min(delta_mag) over the epochs
                    in [t_start_d, t_end_d];
  return_time       time back to the pre-impact brightness [d], the model's:
                    the first time after the peak at which the brightening
                    falls below level_mag (linear between epochs);
  fading_rate       fading of the column `compared_with` (mag_dust: the dust
                    alone, as a paper that removed the system) [mag/d, > 0
                    when fading], the model's: least-squares slope over the
                    epochs in [t_start_d, t_end_d].
Read with Debian's /usr/bin/python3 (numpy)."""
import csv
import math

import numpy as np

from cocoapy import CocoaReadError, read_csv

COLUMNS = ["id", "quantity", "value", "uncertainty", "unit", "aperture_arcsec", "band",
           "t_start_d", "t_end_d", "level_mag", "compared_with", "source"]
QUANTITIES = {"peak_brightening": "mag", "return_time": "d", "fading_rate": "mag/d"}
CURVE_COLUMNS = ("delta_mag", "mag_dust", "mag_total")


class ObservationError(ValueError):
    """Bad observation file: the message names the file and the row."""


def _number(path, row_no, row, key, optional=False):
    text = (row.get(key) or "").strip()
    if not text:
        if optional:
            return math.nan
        raise ObservationError(f"{path}, row {row_no} (id '{row.get('id', '')}'): column '{key}' is empty")
    try:
        x = float(text)
    except ValueError:
        raise ObservationError(f"{path}, row {row_no} (id '{row.get('id', '')}'): column '{key}' = '{text}' is not a number")
    if not math.isfinite(x):
        raise ObservationError(f"{path}, row {row_no} (id '{row.get('id', '')}'): column '{key}' = '{text}' is not finite")
    return x


def read_observations(path):
    """The rows of an observation file as a list of dicts (numbers as float),
    checked: every column present, known quantities and units, uncertainty
    >= 0, aperture > 0, t_end_d > t_start_d >= 0, level_mag > 0 for a
    return time. Rows are numbered from 1 after the header."""
    try:
        f = open(path, newline="")
    except OSError as e:
        raise ObservationError(f"{path}: cannot open the observation file ({e.strerror})")
    with f:
        reader = csv.DictReader(f)
        header = reader.fieldnames or []
        missing = [c for c in COLUMNS if c not in header]
        if missing:
            raise ObservationError(f"{path}: missing column(s) {', '.join(repr(c) for c in missing)} "
                                   f"(the header has {', '.join(header) or 'nothing'})")
        out = []
        for row_no, row in enumerate(reader, start=1):
            where = f"{path}, row {row_no} (id '{row['id']}')"
            if None in row:
                raise ObservationError(f"{where}: more fields than the header has columns")
            q = row["quantity"].strip()
            if q not in QUANTITIES:
                raise ObservationError(f"{where}: unknown quantity '{q}' (known: {', '.join(QUANTITIES)})")
            if row["unit"].strip() != QUANTITIES[q]:
                raise ObservationError(f"{where}: a {q} is in {QUANTITIES[q]}, not '{row['unit']}'")
            o = dict(row)
            o["row"] = row_no
            for k in ("value", "uncertainty", "aperture_arcsec", "t_start_d", "t_end_d"):
                o[k] = _number(path, row_no, row, k)
            o["level_mag"] = _number(path, row_no, row, "level_mag", optional=q != "return_time")
            if o["uncertainty"] < 0:
                raise ObservationError(f"{where}: negative uncertainty {o['uncertainty']:g}")
            if o["aperture_arcsec"] <= 0:
                raise ObservationError(f"{where}: aperture_arcsec = {o['aperture_arcsec']:g} must be > 0")
            if not (0 <= o["t_start_d"] < o["t_end_d"]):
                raise ObservationError(f"{where}: need 0 <= t_start_d < t_end_d, have {o['t_start_d']:g}, {o['t_end_d']:g}")
            if q == "return_time" and not o["level_mag"] > 0:
                raise ObservationError(f"{where}: a return time needs level_mag > 0")
            if row["compared_with"].strip() not in CURVE_COLUMNS:
                raise ObservationError(f"{where}: compared_with '{row['compared_with']}' is not one of {', '.join(CURVE_COLUMNS)}")
            o["compared_with"] = row["compared_with"].strip()
            if not row["source"].strip():
                raise ObservationError(f"{where}: no source")
            out.append(o)
    if not out:
        raise ObservationError(f"{path}: no observations")
    return out


def read_curves(path):
    """lightcurve_apertures.csv (cocoapy.read_csv) as {aperture_arcsec:
    {column: array}}, in the file's order of apertures, each sorted by
    days_after_impact."""
    columns = ("days_after_impact",) + CURVE_COLUMNS
    try:
        t = read_csv(path, numeric=["aperture_arcsec", *columns])
    except CocoaReadError as e:
        raise ObservationError(str(e))
    if t["aperture_arcsec"].size == 0:
        raise ObservationError(f"{path}: no rows")
    out = {}
    for ap in dict.fromkeys(t["aperture_arcsec"].tolist()):
        on = np.flatnonzero(t["aperture_arcsec"] == ap)
        on = on[np.argsort(t["days_after_impact"][on], kind="stable")]
        out[ap] = {c: t[c][on] for c in columns}
    return out


def find_curve(curves, aperture):
    for ap, c in curves.items():
        if abs(ap - aperture) <= 1e-6 * aperture:
            return c
    return None


def model_value(obs, curve):
    """The model's value of one observed quantity from one light curve
    (dict of arrays with days_after_impact and the CURVE_COLUMNS); NaN when
    the curve cannot give it (too few epochs in the window, never back)."""
    t = curve["days_after_impact"]
    y = curve[obs["compared_with"]]
    inside = (t >= obs["t_start_d"]) & (t <= obs["t_end_d"]) & np.isfinite(y)
    q = obs["quantity"]
    if q == "peak_brightening":
        return float(-np.min(y[inside])) if inside.any() else math.nan
    if q == "fading_rate":
        if inside.sum() < 2:
            return math.nan
        return float(np.polyfit(t[inside], y[inside], 1)[0])
    if q == "return_time":
        ok = np.isfinite(y)
        t, b = t[ok], -y[ok]
        if len(t) == 0:
            return math.nan
        k = int(np.argmax(b))
        if not b[k] >= obs["level_mag"]:
            return math.nan  # never brighter than the level: no return to time
        for i in range(k + 1, len(t)):
            if b[i] < obs["level_mag"]:
                # linear between the last epoch above the level and this one
                return float(t[i - 1] + (b[i - 1] - obs["level_mag"]) / (b[i - 1] - b[i]) * (t[i] - t[i - 1]))
        return math.nan
    raise ObservationError(f"unknown quantity {q}")


def residuals(observations, curves):
    """One dict per observation: its value, the model's, model - observed and
    that in units of the observed uncertainty (z)."""
    out = []
    for o in observations:
        c = find_curve(curves, o["aperture_arcsec"])
        m = model_value(o, c) if c is not None else math.nan
        r = m - o["value"]
        z = r / o["uncertainty"] if o["uncertainty"] > 0 else math.nan
        note = "" if c is not None else f"no model light curve in a {o['aperture_arcsec']:g}\" aperture"
        if c is not None and not math.isfinite(m):
            note = "too few model epochs in the window"
            if o["quantity"] == "return_time":
                b = -np.asarray(c[o["compared_with"]], float)
                note = ("the model never brightens above the level"
                        if not np.nanmax(b) >= o["level_mag"] else "the model does not fade below the level within its epochs")
        out.append(dict(id=o["id"], quantity=o["quantity"], aperture_arcsec=o["aperture_arcsec"],
                        observed=o["value"], uncertainty=o["uncertainty"], unit=o["unit"],
                        model=m, residual=r, z=z, source=o["source"], note=note))
    return out


def format_table(res):
    """The residual table as Markdown."""
    lines = ["| id | quantity | aperture | observed | model | model - observed | z | source |",
             "|---|---|---|---|---|---|---|---|"]
    for r in res:
        m = f"{r['model']:.3g}" if math.isfinite(r["model"]) else "- (" + r["note"] + ")"
        d = f"{r['residual']:+.3g}" if math.isfinite(r["residual"]) else "-"
        z = f"{r['z']:+.1f}" if math.isfinite(r["z"]) else "-"
        lines.append(f"| {r['id']} | {r['quantity']} | {r['aperture_arcsec']:g}\" | {r['observed']:g} +/- {r['uncertainty']:g} {r['unit']} "
                     f"| {m} | {d} | {z} | {r['source']} |")
    return "\n".join(lines)


def draw(axes, observations, curves, colour="k"):
    """Observed quantities over the predicted curves. @p axes maps an aperture
    [arcsec] to (brightening axis, dust-magnitude axis). On the first: the
    peak as a point with its error bar at the model's peak epoch, the return
    time as a horizontal error bar at its level. On the second (mag_dust, the
    dust alone): each fading rate as a line of that slope over its window,
    starting at the model's mag_dust at the window's start, so that slopes
    are compared."""
    for o in observations:
        c = find_curve(curves, o["aperture_arcsec"])
        axs = next((a for ap, a in axes.items() if abs(ap - o["aperture_arcsec"]) <= 1e-6 * ap), None)
        if axs is None or c is None:
            continue
        t = c["days_after_impact"]
        y = c[o["compared_with"]]
        who = o["source"].split(",")[0]
        if o["quantity"] == "peak_brightening":
            inside = (t >= o["t_start_d"]) & (t <= o["t_end_d"]) & np.isfinite(y)
            tp = t[inside][np.argmin(y[inside])] if inside.any() else max(o["t_start_d"], 0.04)
            axs[0].errorbar([tp], [-o["value"]], yerr=[o["uncertainty"]], fmt="s", color=colour, ms=5,
                            label=f"observed peak ({who})")
        elif o["quantity"] == "return_time":
            axs[0].errorbar([o["value"]], [-o["level_mag"]], xerr=[o["uncertainty"]], fmt="D", color=colour,
                            ms=5, label=f"observed back to pre-impact ({who}; level {o['level_mag']:g} mag)")
        elif o["quantity"] == "fading_rate":
            ok = np.isfinite(y)
            if ok.sum() < 2:
                continue
            t0, t1 = o["t_start_d"], o["t_end_d"]
            y0 = float(np.interp(t0, t[ok], y[ok]))
            axs[1].plot([t0, t1], [y0, y0 + o["value"] * (t1 - t0)], "--", color=colour, lw=1.5,
                        label=f"observed {o['value']:g} +/- {o['uncertainty']:g} mag/d ({who})")
