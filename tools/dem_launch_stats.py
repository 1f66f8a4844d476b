"""Launch statistics of one DEM box run, as the coupling computes them
(coupling/dem_launches.cc): the lofted fraction (launched mass over the mass
of the grains not glued to the floor) and the mass-weighted launch-speed
quantiles (the smallest speed whose cumulative mass reaches q).

  /usr/bin/python3 tools/dem_launch_stats.py RUN_DIR [RUN_DIR ...]
"""
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cocoapy import read_h5  # noqa: E402


def weighted_quantile(values, weights, q):
    """The smallest value whose cumulative weight reaches q of the total."""
    if len(values) == 0:
        return float("nan")
    order = np.argsort(values, kind="stable")
    c = np.cumsum(np.asarray(weights)[order])
    k = int(np.searchsorted(c, q * c[-1] * (1 - 1e-12)))
    return float(np.asarray(values)[order][min(k, len(order) - 1)])


def launch_statistics(run_dir):
    f, _ = read_h5(os.path.join(run_dir, "launches.h5"), ["radius_m", "velocity_m_s"])
    r = f["radius_m"]
    v = f["velocity_m_s"].reshape(-1, 3)
    f, attrs = read_h5(os.path.join(run_dir, "final_state.h5"), ["radius_m", "state"])
    rb = f["radius_m"]
    state = f["state"]
    t_end = float(attrs["time_s"]) if "time_s" in attrs else float("nan")
    free = float(np.sum(rb[state != 1] ** 3))
    m = r ** 3
    s = np.linalg.norm(v, axis=1) if len(r) else np.zeros(0)
    out = {"n_launched": int(len(r)), "n_grains": int(len(rb)),
           "fraction": float(np.sum(m) / free) if free > 0 else 0.0, "end_time_s": t_end}
    for q in (0.1, 0.5, 0.9):
        out[f"speed_p{int(round(100 * q))}"] = weighted_quantile(s, m, q)
    return out


if __name__ == "__main__":
    for d in sys.argv[1:]:
        print(d, json.dumps(launch_statistics(d)))
