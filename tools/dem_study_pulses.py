"""Pick the weak, middle and strong floor pulses of a pipeline run for the
DEM resolution study (prm/studies/dem_resolution.json):

  /usr/bin/python3 tools/dem_study_pulses.py RUN/floor OUT_DIR [--interval 1e-3] [--flight 1.5]

Among the bins that run a DEM box (floor_bins.csv, run_dem = 1, peak velocity
> 0) it takes the ones with the smallest and the largest peak floor velocity
and the one closest to their geometric mean,
resamples their tables (linear interpolation, as the DEM reads them) every
--interval seconds into OUT_DIR/{weak,middle,strong}.csv, and prints the
study file's "pulses" block: table, gravity, dip (the lowest displacement,
by which the pipeline raises the launch and ballistic heights) and end time
(the table's end plus --flight, as Coupling/DEM/Flight time).
"""
import argparse
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cocoapy import read_csv  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("floor_dir")
    ap.add_argument("out_dir")
    ap.add_argument("--interval", type=float, default=1e-3)
    ap.add_argument("--flight", type=float, default=1.5)
    a = ap.parse_args()
    table = read_csv(os.path.join(a.floor_dir, "floor_bins.csv"),
                     numeric=["theta_deg", "run_dem", "peak_velocity_m_s", "gravity_m_s2", "lowest_displacement_m"])
    bins = [{k: v[i] for k, v in table.items()} for i in range(len(table["theta_deg"]))]
    bins = [r for r in bins if int(r["run_dem"]) == 1 and r["peak_velocity_m_s"] > 0]
    bins.sort(key=lambda r: float(r["peak_velocity_m_s"]))
    v = np.array([float(r["peak_velocity_m_s"]) for r in bins])
    mid = int(np.argmin(np.abs(np.log(v) - 0.5 * np.log(v[0] * v[-1]))))
    pick = {"weak": bins[0], "middle": bins[mid], "strong": bins[-1]}
    os.makedirs(a.out_dir, exist_ok=True)
    pulses = {}
    for name, b in pick.items():
        th = float(b["theta_deg"])
        src = os.path.join(a.floor_dir, f"theta_{th:05.1f}.csv")
        pulse = read_csv(src, numeric=["time_s", "displacement_m", "velocity_m_s"])
        t = np.column_stack([pulse["time_s"], pulse["displacement_m"], pulse["velocity_m_s"]])
        tt = np.arange(t[0, 0], t[-1, 0] + 0.5 * a.interval, a.interval)
        tt[-1] = min(tt[-1], t[-1, 0])
        d = np.interp(tt, t[:, 0], t[:, 1])
        v = np.interp(tt, t[:, 0], t[:, 2])
        path = os.path.join(a.out_dir, f"{name}.csv")
        with open(path, "w") as f:
            f.write("time_s,displacement_m,velocity_m_s\n")
            for row in zip(tt, d, v):
                f.write(",".join(f"{x:.9g}" for x in row) + "\n")
        pulses[name] = {"table": path, "theta_deg": th, "source": src, "interval_s": a.interval, "gravity": float(b["gravity_m_s2"]),
                        "dip": -float(b["lowest_displacement_m"]),
                        "peak_velocity_m_s": float(b["peak_velocity_m_s"]),
                        "end_time": float(tt[-1]) + a.flight}
    print(json.dumps(pulses, indent=1))


if __name__ == "__main__":
    main()
