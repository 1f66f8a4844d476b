"""Resolution study of the DEM box (issue 19), driven by tools/study.py for
a study file with "stage": "dem" (prm/studies/dem_resolution.json):

  {"name": ..., "stage": "dem", "base": "prm/studies/dem_box.prm",
   "common": ["Section/Entry=value", ...],
   "pulses": {"weak": {"table": "...csv", "gravity": g, "dip": d, "end_time": t}, ...},
   "seeds": [1, 2, 3],
   "reference": "RUN NAME",
   "runs": [{"name": ..., "set": [...], "value": ...}, ...]}

Each run is a cocoa-dem box (one per pulse and packing seed) driven by the
pulse's floor table under its gravity, the launch and ballistic heights
raised by the pulse's dip (as the pipeline's dem stage does). A box that is
complete (its manifest says so, made with the same --set list) is skipped,
so rerunning resumes. Writes into the study folder:
  study_table.csv    per run, pulse and seed: lofted fraction, mass-weighted
                     launch-speed quantiles, simulated and wall time, grains;
  study_summary.csv  per run and pulse: mean and sample standard deviation
                     over seeds, and the relative difference of the means
                     from the reference run's;
  study_summary.md   the same, readable;
  study_<name>.png   lofted fraction and median launch speed per run.
"""
import csv
import os
import subprocess
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from dem_launch_stats import launch_statistics  # noqa: E402
from cocoapy import read_json, write_json  # noqa: E402

METRICS = ["fraction", "speed_p10", "speed_p50", "speed_p90"]


def box_sets(st, run, pulse, seed, here):
    p = st["pulses"][pulse]
    table = p["table"] if os.path.isabs(p["table"]) else os.path.join(here, p["table"])
    if not os.path.exists(table):
        sys.exit(f"study: pulse '{pulse}': no floor table '{table}'")
    launch = st.get("launch_height", 2e-3) + p.get("dip", 0.0)
    ballistic = st.get("ballistic_height", 2e-2) + p.get("dip", 0.0)
    return (list(st.get("common", [])) + list(run["set"]) +
            ["DEM/Floor/Driver=table", f"DEM/Floor/Table file={table}",
             f"DEM/Gravity=0, 0, {-p['gravity']!r}", f"DEM/Time/End time={p['end_time']!r}",
             f"DEM/Output/Launch height={launch!r}", f"DEM/Output/Ballistic height={ballistic!r}",
             f"DEM/Packing/Seed={seed}"])


def complete(rdir, sets):
    marker = os.path.join(rdir, "study_run.json")
    man = os.path.join(rdir, "dem.run.json")
    if not (os.path.exists(marker) and os.path.exists(man)):
        return False
    return read_json(marker).get("set") == sets and read_json(man).get("status") == "complete"


def run_study(path, st, here, a):
    for key in ("pulses", "seeds"):
        if key not in st:
            sys.exit(f"study: '{path}' (stage dem) lacks the key '{key}'")
    base = st["base"] if os.path.isabs(st["base"]) else os.path.join(here, st["base"])
    if not os.path.exists(base):
        sys.exit(f"study: the base parameter file '{base}' does not exist")
    out = a.out or os.path.join(here, "results", "studies", st["name"])
    os.makedirs(out, exist_ok=True)
    dem = os.path.join(a.bin, "cocoa-dem")
    rows = []
    n_all = len(st["runs"]) * len(st["pulses"]) * len(st["seeds"])
    k = 0
    for run in st["runs"]:
        for pulse in st["pulses"]:
            for seed in st["seeds"]:
                k += 1
                rdir = os.path.join(out, run["name"], pulse, f"seed{seed}")
                sets = box_sets(st, run, pulse, seed, here)
                done = complete(rdir, sets)
                print(f"study {st['name']}: box {k}/{n_all} {run['name']}/{pulse}/seed{seed} "
                      f"({'complete, skipped' if done else 'running'})", flush=True)
                wall = float("nan")
                if not done:
                    cmd = a.launcher.split() + [dem, base, "--overwrite", "--set", f"Output directory={rdir}"]
                    for s in sets:
                        cmd += ["--set", s]
                    t0 = time.time()
                    with open(os.path.join(out, "study.log"), "a") as log:
                        r = subprocess.run(cmd, stdout=log, stderr=subprocess.STDOUT)
                    if r.returncode != 0:
                        sys.exit(f"study: box {rdir} failed (exit {r.returncode}; {out}/study.log); "
                                 "rerun to resume")
                    wall = time.time() - t0
                    write_json(os.path.join(rdir, "study_run.json"), {"set": sets, "wall_time_s": wall},
                               like=os.path.join(rdir, "dem.run.json"))
                else:
                    wall = read_json(os.path.join(rdir, "study_run.json")).get("wall_time_s", float("nan"))
                s = launch_statistics(rdir)
                rows.append({"run": run["name"], "value": run.get("value", ""), "pulse": pulse, "seed": seed,
                             **{m: s[m] for m in METRICS}, "n_grains": s["n_grains"],
                             "n_launched": s["n_launched"], "end_time_s": s["end_time_s"], "wall_time_s": wall})
    with open(os.path.join(out, "study_table.csv.tmp"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    os.replace(os.path.join(out, "study_table.csv.tmp"), os.path.join(out, "study_table.csv"))

    ref = st.get("reference", st["runs"][-1]["name"])
    summary = []
    for run in st["runs"]:
        for pulse in st["pulses"]:
            sel = [r for r in rows if r["run"] == run["name"] and r["pulse"] == pulse]
            rsel = [r for r in rows if r["run"] == ref and r["pulse"] == pulse]
            e = {"run": run["name"], "pulse": pulse, "n_seeds": len(sel),
                 "n_grains": sel[0]["n_grains"], "wall_time_s_mean": float(np.mean([r["wall_time_s"] for r in sel]))}
            for m in METRICS:
                v = np.array([r[m] for r in sel], float)
                vr = np.array([r[m] for r in rsel], float)
                e[f"{m}_mean"] = float(np.mean(v))
                e[f"{m}_std"] = float(np.std(v, ddof=1)) if len(v) > 1 else float("nan")
                e[f"{m}_error_vs_{ref}"] = float(np.mean(v) / np.mean(vr) - 1) if np.mean(vr) != 0 else float("nan")
            summary.append(e)
    with open(os.path.join(out, "study_summary.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(summary[0]))
        w.writeheader()
        w.writerows(summary)
    lines = [f"# Study {st['name']}", "", st.get("description", ""), "",
             f"Mean +- sample standard deviation over {len(st['seeds'])} packing seeds; "
             f"error: relative difference of the means from run '{ref}'.", "",
             "| run | pulse | grains | lofted fraction | error | median launch speed [m/s] | error | "
             "p10 [m/s] | p90 [m/s] | wall time per box [s] |", "|---" * 10 + "|"]
    for e in summary:
        lines.append(f"| {e['run']} | {e['pulse']} | {e['n_grains']} | {e['fraction_mean']:.3f} +- "
                     f"{e['fraction_std']:.3f} | {100 * e[f'fraction_error_vs_{ref}']:+.1f} % | "
                     f"{e['speed_p50_mean']:.4g} +- {e['speed_p50_std']:.2g} | "
                     f"{100 * e[f'speed_p50_error_vs_{ref}']:+.1f} % | {e['speed_p10_mean']:.4g} | "
                     f"{e['speed_p90_mean']:.4g} | {e['wall_time_s_mean']:.1f} |")
    with open(os.path.join(out, "study_summary.md"), "w") as f:
        f.write("\n".join(lines) + "\n")

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(1, 2, figsize=(12, 4.6))
    names = [r["name"] for r in st["runs"]]
    x = np.arange(len(names))
    for j, pulse in enumerate(st["pulses"]):
        for i, (m, lab) in enumerate([("fraction", "lofted fraction"), ("speed_p50", "median launch speed [m/s]")]):
            mean = [next(e for e in summary if e["run"] == n and e["pulse"] == pulse)[f"{m}_mean"] for n in names]
            sd = [next(e for e in summary if e["run"] == n and e["pulse"] == pulse)[f"{m}_std"] for n in names]
            ax[i].errorbar(x + 0.08 * (j - 1), mean, yerr=np.nan_to_num(sd), fmt="o", capsize=3, label=pulse)
            ax[i].set_ylabel(lab)
    for i in range(2):
        ax[i].set_xticks(x)
        ax[i].set_xticklabels(names, rotation=30, ha="right", fontsize=8)
        ax[i].grid(True, alpha=0.3)
        ax[i].legend(fontsize=8)
    ax[1].set_yscale("log")
    fig.suptitle(f"DEM study '{st['name']}': mean and standard deviation over seeds", fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(out, f"study_{st['name']}.png"), dpi=120)
    print(f"study {st['name']}: table, summary and figure in {out}")
