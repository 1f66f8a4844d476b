#!/usr/bin/python3
"""Throughput of cocoa-dem against LAMMPS on the same packing (issue 5).

  bench/dem_throughput.py [--packing-run DIR] [--steps N] [--out CSV]

Runs the box of prm/dem/box_P1ms.prm (22,000 grains, 2 x 2 cm periodic,
P = 1 ms, dt = 1e-7 s) from t = 0 for N steps (default 6,000: the first 0.5 ms
of the pulse after its 0.1 ms delay) with cocoa-dem at 1 and 2 threads and
LAMMPS (pair granular hertz/material + viscoelastic damping + mindlin, bin
neighbour lists with a 0.1 mm skin) at 1 and 2 MPI ranks, and writes
particle-steps per second (time of the stepping loop only: cocoa-dem's
'particle-steps/s' line, LAMMPS's 'Loop time'), their ratio, and the memory
per particle: each code's own account of its data (cocoa-dem's grain and
neighbour-list arrays, LAMMPS's per-rank allocation estimate summed over
ranks) and the peak resident set size of the largest process / grains (which
includes the executables' libraries).

Run it under the build lock (it keeps both cores busy):
  flock /tmp/cocoa-build.lock bench/dem_throughput.py
The packing comes from DIR/packing.h5 (made by cocoa-dem with
'DEM/Packing/Stop after packing=true' if missing).
"""
import argparse
import csv
import os
import re
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
SRC = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(SRC, "tools"))


def rss_kb(stderr):
    m = re.search(r"Maximum resident set size \(kbytes\): (\d+)", stderr)
    return int(m.group(1)) if m else float("nan")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bin", default=os.path.join(SRC, "build", "bin"))
    ap.add_argument("--packing-run", default=os.path.join(SRC, "results", "dem", "packing_22k"))
    ap.add_argument("--work", default=os.path.join(SRC, "results", "bench", "dem"))
    ap.add_argument("--steps", type=int, default=6000)
    ap.add_argument("--out", default=os.path.join(SRC, "results", "bench", "dem_throughput.csv"))
    ap.add_argument("--repeat", type=int, default=3,
                    help="runs of each case, interleaved; the fastest counts (a shared machine)")
    ap.add_argument("--omp-wait-policy", choices=["default", "active", "passive"], default="default",
                    help="OMP_WAIT_POLICY of the cocoa-dem runs: the library's default (spin, "
                         "then sleep; as Open MPI's busy polling for LAMMPS), or forced")
    args = ap.parse_args()
    prm = os.path.join(SRC, "prm", "dem", "box_P1ms.prm")
    dem = os.path.join(args.bin, "cocoa-dem")
    env = dict(os.environ)
    env.pop("OMP_WAIT_POLICY", None)
    if args.omp_wait_policy != "default":
        env["OMP_WAIT_POLICY"] = args.omp_wait_policy
    packing = os.path.join(args.packing_run, "packing.h5")
    if not os.path.exists(packing):
        subprocess.run([dem, prm, "--set", f"Output directory={args.packing_run}",
                        "--set", "DEM/Packing/Stop after packing=true"], check=True, env=env)
    end = args.steps * 1e-7
    common = ["--set", f"DEM/Packing/File={packing}", "--set", f"DEM/Time/End time={end!r}",
              "--set", "DEM/Output/Quantile interval=1e-4", "--set", "DEM/Output/Snapshot interval=0",
              "--set", "DEM/Checkpoint/Interval=0", "--overwrite"]
    import dem_lammps
    lmp_dir = os.path.join(args.work, "lammps")
    first = True

    def run_cocoa(threads):
        out = os.path.join(args.work, f"cocoa_t{threads}")
        r = subprocess.run(["/usr/bin/time", "-v", dem, prm, "--set", f"Output directory={out}",
                            "--set", f"DEM/Threads={threads}"] + common,
                           capture_output=True, text=True, env=env)
        if r.returncode:
            sys.exit(r.stdout + r.stderr)
        rate = float(re.search(r"([0-9.]+) million particle-steps/s", r.stdout).group(1)) * 1e6
        cpu_rate = float(re.search(r"([0-9.]+) million particle-steps per processor-second",
                                   r.stdout).group(1)) * 1e6
        n = int(re.search(r"dem: (\d+) grains", r.stdout).group(1))
        own = float(re.search(r"\(([0-9.]+) bytes/grain", r.stdout).group(1))
        return rate, cpu_rate, own, rss_kb(r.stderr) * 1024 / n, out

    def run_lammps(ranks):
        cmd = ["/usr/bin/time", "-v"] + (["mpirun", "-np", str(ranks)] if ranks > 1 else []) + \
              ["lmp", "-in", "in.cocoa", "-log", f"log.np{ranks}", "-screen", "none"]
        lenv = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
                    OMP_NUM_THREADS="1")
        log_path = os.path.join(lmp_dir, f"log.np{ranks}")
        if os.path.exists(log_path):
            os.remove(log_path)
        r = subprocess.run(cmd, cwd=lmp_dir, capture_output=True, text=True, env=lenv)
        log = open(log_path).read() if os.path.exists(log_path) else ""
        if r.returncode or "Loop time" not in log:
            sys.exit(r.stdout + r.stderr + log[-2000:])
        m = re.search(r"Loop time of ([0-9.e+-]+) on \d+ procs for (\d+) steps with (\d+) atoms", log)
        t, steps, n = float(m.group(1)), int(m.group(2)), int(m.group(3))
        cpu = float(re.search(r"([0-9.]+)% CPU use", log).group(1)) / 100
        # Each code's own account of its data: cocoa-dem's grain and list
        # arrays, LAMMPS's 'Per MPI rank memory allocation' (average, all
        # ranks). Peak RSS (largest process) includes the executables and
        # their libraries (deal.II for cocoa-dem, MPI for both).
        mem = re.search(r"Per MPI rank memory allocation \(min/avg/max\) = [0-9.]+ \| ([0-9.]+)", log)
        own = float(mem.group(1)) * 2**20 * ranks / n if mem else float("nan")
        return steps * n / t, steps * n / (t * cpu * ranks), own, rss_kb(r.stderr) * 1024 / n, steps, n

    # Interleaved: cocoa, LAMMPS, cocoa, LAMMPS, ... for 1 and 2 workers; the
    # fastest run of each case counts (the machine is shared).
    best = {}
    for _ in range(args.repeat):
        for workers in (1, 2):
            c = run_cocoa(workers)
            if first:
                dem_lammps.write(argparse.Namespace(run_dir=c[4], lmp_dir=lmp_dir, end_time=end,
                                                    dump_interval=1, types=20, no_dump=True))
                first = False
            l = run_lammps(workers)
            print(f"{workers} worker(s): cocoa-dem {c[0] / 1e6:.2f} M particle-steps/s "
                  f"({c[1] / 1e6:.2f} per processor-second), LAMMPS {l[0] / 1e6:.2f} "
                  f"({l[1] / 1e6:.2f})", flush=True)
            b = best.get(workers)
            best[workers] = (max(c, b[0]) if b else c, max(l, b[1]) if b else l)
    rows = []
    for workers in (1, 2):
        c, l = best[workers]
        rows.append({"workers": workers, "grains": l[5], "steps": l[4],
                     "cocoa_particle_steps_per_s": f"{c[0]:.4g}",
                     "lammps_particle_steps_per_s": f"{l[0]:.4g}",
                     "ratio_cocoa_over_lammps": f"{c[0] / l[0]:.3g}",
                     "cocoa_per_processor_second": f"{c[1]:.4g}",
                     "lammps_per_processor_second": f"{l[1]:.4g}",
                     "ratio_per_processor_second": f"{c[1] / l[1]:.3g}",
                     "cocoa_data_bytes_per_grain": f"{c[2]:.0f}",
                     "lammps_data_bytes_per_grain": f"{l[2]:.0f}",
                     "cocoa_peak_rss_bytes_per_grain": f"{c[3]:.0f}",
                     "lammps_peak_rss_bytes_per_grain": f"{l[3]:.0f}"})
        print(f"best of {args.repeat}, {workers} worker(s): ratio cocoa/LAMMPS {c[0] / l[0]:.2f} "
              f"(wall), {c[1] / l[1]:.2f} (per processor-second); data {c[2]:.0f} vs "
              f"{l[2]:.0f} bytes/grain", flush=True)
    os.makedirs(os.path.dirname(args.out), exist_ok=True)
    with open(args.out, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
