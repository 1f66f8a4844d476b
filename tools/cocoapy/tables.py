"""CSV tables with a header line of names (cocoa writes units in the names
or in doc/exchange.md)."""
import csv

import numpy as np

from .errors import CocoaReadError


def read_csv(path, numeric=None):
    """{column: numpy array} of a CSV with a header line. A column whose
    every entry is a number (empty and 'nan' entries read as NaN) becomes a
    float array, any other stays an array of str; @p numeric, a list of
    column names, must be numbers (an error names the first entry that is
    not; the missing ones are named together). Lines with more or fewer
    fields than the header are an error naming the line."""
    try:
        f = open(path, newline="")
    except OSError as e:
        raise CocoaReadError(f"{path}: cannot open ({e.strerror})")
    with f:
        rows = list(csv.reader(f))
    if not rows or not rows[0]:
        raise CocoaReadError(f"{path}: no header line")
    head, body = [h.strip() for h in rows[0]], rows[1:]
    missing = [n for n in numeric or [] if n not in head]
    if missing:
        raise CocoaReadError(f"{path}: no column(s) {', '.join(repr(n) for n in missing)} "
                             f"(the header has {', '.join(head)})")
    for i, r in enumerate(body, start=2):
        if len(r) != len(head):
            raise CocoaReadError(f"{path}, line {i}: {len(r)} fields, the header has {len(head)}")
    out = {}
    for j, name in enumerate(head):
        vals = [r[j].strip() for r in body]
        try:
            out[name] = np.array([float(v) if v not in ("", "nan") else np.nan for v in vals], dtype=float)
        except ValueError:
            if numeric and name in numeric:
                bad = next(i for i, v in enumerate(vals) if not _is_number(v))
                raise CocoaReadError(f"{path}, line {bad + 2}: column '{name}' = '{vals[bad]}' is not a number")
            out[name] = np.array(vals, dtype=str)
    return out


def _is_number(v):
    try:
        float(v)
        return True
    except ValueError:
        return v in ("", "nan")
