"""Writing JSON results as cocoa writes them (src/common/json.h,
provenance.h): valid JSON (NaN and infinities written as null, numpy
numbers and arrays as JSON numbers and lists), the members in the order
given, then the object "provenance" saying which code made the result, the
file replaced atomically. cocoa's content hashes leave "provenance" out."""
import json
import math
import os
import sys
import time

import numpy as np

PROVENANCE_KEYS = ("cocoa_version", "cocoa_revision", "parameters_hash", "created_utc")


def _cocoa_provenance(path):
    """The provenance cocoa recorded in @p path: the member "provenance" of a
    JSON file, or the root attributes of an HDF5 file."""
    if path.endswith(".h5"):
        from .hdf5 import read_h5
        _, attrs = read_h5(path, names=[])
        p = attrs
    else:
        from .results import read_json
        p = read_json(path).get("provenance", {})
    return {k: str(p.get(k, "unknown")) for k in PROVENANCE_KEYS[:3]}


def parameters_hash(options):
    """The 64-bit FNV-1a hash cocoa uses for parameters (src/common/hash.cc),
    as hex, of the JSON text (sorted keys) of a script's @p options."""
    h = 0xcbf29ce484222325
    for c in json.dumps(options, sort_keys=True).encode():
        h = ((h ^ c) * 0x100000001b3) & 0xFFFFFFFFFFFFFFFF
    return f"{h:016x}"


def provenance(like=None, tool=None, parameters=None, code=None):
    """The provenance of a result a tools/ script writes now: the cocoa
    version, git revision and parameters' hash of the cocoa file @p like
    that the result is computed from ("unknown" without one, or where that
    file has none), the UTC time now, "written_by": the script (@p tool,
    default the running one) and "derived_from": @p like. A missing or
    unreadable @p like is an error naming it.

    @p like may be a list of files (a result computed from several):
    "derived_from" lists them all, the cocoa members are the first one's.
    @p code = (version, revision) and @p parameters (the script's own
    options, a JSON-able dict; "parameters_hash" is then their
    parameters_hash) replace what @p like would give, for a result that is
    the script's own (cocoa-compare: its version is the installed cocoa's,
    its parameters its options); @p like is then not read."""
    files = [f for f in (like if isinstance(like, (list, tuple)) else [like]) if f]
    if files and (code is None or parameters is None):
        p = _cocoa_provenance(files[0])
    else:
        p = {k: "unknown" for k in PROVENANCE_KEYS[:3]}
    if code is not None:
        p["cocoa_version"], p["cocoa_revision"] = (str(x) for x in code)
    if parameters is not None:
        p["parameters_hash"] = parameters_hash(parameters)
    p["created_utc"] = time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())
    p["written_by"] = tool or os.path.basename(sys.argv[0] or "python")
    if files:
        p["derived_from"] = ([os.path.abspath(f) for f in files] if isinstance(like, (list, tuple))
                             else os.path.abspath(files[0]))
    return p


def plain(x):
    """@p x with numpy values as Python ones and NaN and infinities as None."""
    if isinstance(x, dict):
        return {str(k): plain(v) for k, v in x.items()}
    if isinstance(x, (list, tuple, np.ndarray)):
        return [plain(v) for v in x]
    if isinstance(x, (np.bool_, bool)):
        return bool(x)
    if isinstance(x, (np.integer, int)):
        return int(x)
    if isinstance(x, (np.floating, float)):
        return float(x) if math.isfinite(x) else None
    return x


def write_json(path, members, like=None, tool=None, parameters=None, code=None):
    """Write the dict @p members to @p path, then "provenance"
    (provenance(like, tool, parameters, code)); through a temporary file
    renamed into place. Returns what it wrote (as a dict)."""
    if not isinstance(members, dict):
        raise TypeError("write_json: the members must be a dict (a JSON object)")
    out = plain(members)
    out.pop("provenance", None)
    out["provenance"] = provenance(like, tool, parameters, code)
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        json.dump(out, f, indent=2, allow_nan=False)
        f.write("\n")
    os.replace(tmp, path)
    return out
