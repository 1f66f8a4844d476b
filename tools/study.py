#!/usr/bin/python3
"""Refinement and parameter studies of the wave stage (and, with
"stage": "dem" in the study file, of the DEM box: tools/dem_study.py).

usage: tools/study.py STUDY.json [--bin BUILD/bin] [--out DIR] [--np N]
                       [--launcher "PREFIX"] [--task K]

A study file (prm/studies/*.json) names a base .prm, overrides common to all
runs, and a list of runs, each with its own --set overrides and a value (the
element size h of a refinement study, or the swept parameter). The driver runs
cocoa-wave for each run that is not already complete (a run is complete when
its manifest says so and it was made with the same overrides: rerunning the
driver resumes an interrupted study), collects the per-theta-bin metrics of
theta_bins.csv, and writes into the study folder:
  study_table.csv   every metric per theta bin and run; for a refinement study
                    also the observed order of convergence and the Richardson
                    extrapolation from the three finest runs (Celik et al.,
                    J. Fluids Eng. 130, 078001, 2008: the iterated observed
                    order for non-constant refinement ratios);
  study_summary.md  the table at selected angles, readable;
  study_*.png       peak radial velocity and acceleration versus theta for
                    every run (and the extrapolation).
"""
import argparse, math, os, subprocess, sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cocoa_plots as cp
import numpy as np
from cocoapy import CocoaReadError, read_json, write_json  # noqa: E402

METRICS = ["median_peak_vr_m_s", "median_peak_ar_m_s2", "median_peak_ur_m", "median_rise_time_s",
           "median_arrival_time_s"]


def observed_order(h, f):
    """Celik et al. (2008): h fine to coarse (h1 < h2 < h3), f the values.
    Returns (p, extrapolated value) or (nan, nan) when not convergent."""
    h1, h2, h3 = h
    f1, f2, f3 = f
    e21, e32 = f2 - f1, f3 - f2
    if e21 == 0 or e32 == 0 or not all(map(math.isfinite, f)):
        return math.nan, math.nan
    r21, r32 = h2 / h1, h3 / h2
    s = math.copysign(1.0, e32 / e21)
    p = abs(math.log(abs(e32 / e21))) / math.log(r21)
    for _ in range(100):
        q = math.log((r21 ** p - s) / (r32 ** p - s)) if (r21 ** p - s) / (r32 ** p - s) > 0 else 0.0
        p_new = abs(math.log(abs(e32 / e21)) + q) / math.log(r21)
        if abs(p_new - p) < 1e-10:
            break
        p = p_new
    if s < 0:  # oscillatory convergence: no reliable order
        return p, math.nan
    return p, (r21 ** p * f1 - f2) / (r21 ** p - 1)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("study")
    here = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    ap.add_argument("--bin", default=os.path.join(here, "build", "bin"))
    ap.add_argument("--out", default=None)
    ap.add_argument("--np", type=int, default=None)
    ap.add_argument("--launcher", default=os.environ.get("COCOA_LAUNCHER", ""),
                    help="words put before mpirun for each run (e.g. 'flock /tmp/lock' to "
                         "queue the runs behind other jobs; default $COCOA_LAUNCHER)")
    ap.add_argument("--task", type=int, default=None,
                    help="run only the study's K-th run (1-based; a job array's task: "
                         "tools/slurm/cocoa-study-array.sbatch) and stop; a later call "
                         "without --task skips the complete runs and writes the tables")
    a = ap.parse_args()
    try:
        st = read_json(a.study)
    except CocoaReadError as e:
        sys.exit(f"study: {e}")
    for key in ("name", "base", "runs"):
        if key not in st:
            sys.exit(f"study: '{a.study}' lacks the key '{key}'")
    if st.get("stage", "wave") == "dem":
        import dem_study
        return dem_study.run_study(a.study, st, here, a)
    base = st["base"] if os.path.isabs(st["base"]) else os.path.join(here, st["base"])
    if not os.path.exists(base):
        sys.exit(f"study: the base parameter file '{base}' does not exist")
    out = a.out or os.path.join(here, "results", "studies", st["name"])
    os.makedirs(out, exist_ok=True)
    nproc = a.np or st.get("np", 2)
    mpirun = ["mpirun", "--oversubscribe", "-np", str(nproc)]
    if os.geteuid() == 0:
        mpirun.insert(1, "--allow-run-as-root")
    mpirun = a.launcher.split() + mpirun
    tables = {}
    if a.task is not None and not 1 <= a.task <= len(st["runs"]):
        sys.exit(f"study: --task {a.task}: the study has runs 1 to {len(st['runs'])}")
    for k, run in enumerate(st["runs"]):
        if a.task is not None and k + 1 != a.task:
            continue
        name = run["name"]
        rdir = os.path.join(out, name)
        sets = list(st.get("common", [])) + list(run["set"])
        marker = os.path.join(rdir, "study_run.json")
        done = False
        if os.path.exists(marker) and os.path.exists(os.path.join(rdir, "wave.run.json")):
            rec = read_json(marker)
            man = read_json(os.path.join(rdir, "wave.run.json"))
            done = rec.get("set") == sets and man.get("status") == "complete"
        print(f"study {st['name']}: run {k + 1}/{len(st['runs'])} '{name}' "
              f"({'complete, skipped' if done else 'running'})", flush=True)
        if not done:
            cmd = mpirun + [os.path.join(a.bin, "cocoa-wave"), base, "--overwrite",
                            "--set", f"Output directory={rdir}"]
            for s in sets:
                cmd += ["--set", s]
            r = subprocess.run(cmd)
            if r.returncode != 0:
                sys.exit(f"study: run '{name}' failed (exit {r.returncode}); rerun to resume")
            write_json(marker, {"set": sets}, like=os.path.join(rdir, "wave.run.json"))
        tables[name] = cp.read_csv(os.path.join(rdir, "theta_bins.csv"))
    if a.task is not None:
        return

    names = [r["name"] for r in st["runs"]]
    values = [r["value"] for r in st["runs"]]
    theta = tables[names[0]]["theta_deg"]
    kind = st.get("kind", "sweep")
    header = ["theta_deg", "metric"] + [f"{n}" for n in names]
    rows = []
    order_cols = kind == "refinement" and len(names) >= 3
    if order_cols:
        header += ["observed_order", "richardson_extrapolation"]
        fine = sorted(range(len(names)), key=lambda i: values[i])[:3]  # three smallest h
    for m in METRICS:
        for i, th in enumerate(theta):
            row = [th, m] + [tables[n][m][i] for n in names]
            if order_cols:
                p, ext = observed_order([values[j] for j in fine], [tables[names[j]][m][i] for j in fine])
                row += [p, ext]
            rows.append(row)
    tmp = os.path.join(out, "study_table.csv.tmp")
    with open(tmp, "w") as f:
        f.write(",".join(header) + "\n")
        for row in rows:
            f.write(",".join(r if isinstance(r, str) else f"{r:.6g}" for r in row) + "\n")
    os.replace(tmp, os.path.join(out, "study_table.csv"))

    # Readable summary at a few angles.
    show = [10, 30, 60, 90, 120, 150, 180]
    lines = [f"# Study {st['name']}\n", st.get("description", ""), "",
             f"Runs ({st.get('value_name', 'value')}): " +
             ", ".join(f"{n} = {v}" for n, v in zip(names, values)), ""]
    for m in METRICS[:3]:
        lines += [f"## {m}", "", "| theta [deg] | " + " | ".join(names) +
                  (" | observed order | extrapolated |" if order_cols else " |"),
                  "|---" * (len(names) + 1 + (2 if order_cols else 0)) + "|"]
        for row in rows:
            if row[1] == m and int(round(row[0])) in show:
                cells = [f"{row[0]:.0f}"] + [f"{x:.4g}" for x in row[2:]]
                lines.append("| " + " | ".join(cells) + " |")
        lines.append("")
    with open(os.path.join(out, "study_summary.md"), "w") as f:
        f.write("\n".join(lines) + "\n")

    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(1, 2, figsize=(12, 4.6))
    for n, v in zip(names, values):
        ax[0].semilogy(theta, np.clip(tables[n]["median_peak_vr_m_s"], 1e-9, None), label=f"{n} ({v})")
        ax[1].semilogy(theta, np.clip(tables[n]["median_peak_ar_m_s2"], 1e-9, None), label=f"{n} ({v})")
    if order_cols:
        for j, m in enumerate(["median_peak_vr_m_s", "median_peak_ar_m_s2"]):
            # a peak is positive: a non-positive extrapolation (differences that grow
            # under refinement) is no estimate and is not drawn
            ext = np.array([r[-1] for r in rows if r[1] == m], float)
            ext[~(ext > 0)] = np.nan
            ax[j].semilogy(theta, ext, "k--", label="Richardson extrapolation (where positive)")
    sysj = cp.read_json(os.path.join(out, names[0], "system.json"))
    ax[0].axhline(sysj["escape_speed_m_s"], color="C3", ls=":", label="escape speed")
    ax[1].axhline(sysj["surface_gravity_m_s2"], color="C3", ls=":", label="surface gravity")
    for x, lab in zip(ax, ["median peak outward radial velocity [m/s]",
                           "median peak outward radial acceleration [m/s$^2$]"]):
        x.set_xlabel("theta [deg]")
        x.set_ylabel(lab)
        x.set_xlim(0, 180)
        x.grid(True, which="both", alpha=0.3)
        x.legend(fontsize=7)
    fig.suptitle(f"Study '{st['name']}': {st.get('description', '')}", fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(out, f"study_{st['name']}.png"), dpi=120)
    print(f"study {st['name']}: table, summary and figure in {out}")


if __name__ == "__main__":
    main()
