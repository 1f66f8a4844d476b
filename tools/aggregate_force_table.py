#!/usr/bin/python3
"""The projectile's contact force on a DEM aggregate as a wave force table (issue 17).

usage: tools/aggregate_force_table.py RUN_DIR [--out FILE.csv] [--threshold F]

RUN_DIR is a cocoa-dem aggregate impact run. Its projectile.csv records, at
every sample (DEM/Aggregate/Receivers/Sample interval), the momentum the
aggregate has received along the impact normal,
aggregate_momentum_n_kg_m_s = -(sum over the grains of m v) . n, i.e. the
integral of the projectile's force on the aggregate (the contact force and
the projectile's gravity on the grains, about 5 N here). The force along the
normal is its time derivative, taken at the samples:
  F_0 = (P_1 - P_0) / (t_1 - t_0)          (one-sided at the first sample)
  F_i = (P_{i+1} - P_{i-1}) / (t_{i+1} - t_{i-1})
  F_K = (P_K - P_{K-1}) / (t_K - t_{K-1})  (one-sided at the last node)
For these nodes the trapezoidal integral of the linear interpolant (what
cocoa-wave applies, Wave/Source/Time function = table) is P_K - P_0
exactly, on any spacing of the samples. (The force within the first sample
interval, where the contact starts, is not resolved: the table starts at the
interval's mean force.)

The table ends at the node K after the last sample whose force exceeds F
(default 1e-5) times the peak force; what the aggregate receives after it
(the projectile's gravity, and contacts weaker than that) is reported, not
tabulated. Negative forces (the gravity pull between contacts) are set to 0
in the table, since a contact pushes; the impulse of the pull this leaves out
is reported (about 0.4 N s for the reference run).

The CSV (columns time_s, force_N; '#' lines say where it came from) is the
format of Wave/Source/Force table (src/wave/source_force_table.h). Printed:
the table's integral against the record's momentum at the table's end and
at the end of the record, in kg m/s and in m0 v0.
"""
import argparse, csv, json, os, sys


def read_record(run):
    path = os.path.join(run, "projectile.csv")
    if not os.path.isfile(path):
        sys.exit(f"aggregate_force_table: {path} does not exist (not a cocoa-dem aggregate run?)")
    with open(path) as f:
        rows = list(csv.DictReader(f))
    for need in ("time_s", "aggregate_momentum_n_kg_m_s"):
        if not rows or need not in rows[0]:
            sys.exit(f"aggregate_force_table: {path} has no column {need}")
    t = [float(r["time_s"]) for r in rows]
    P = [float(r["aggregate_momentum_n_kg_m_s"]) for r in rows]
    if len(t) < 3:
        sys.exit(f"aggregate_force_table: {path} has {len(t)} samples; at least 3 are needed")
    for i in range(1, len(t)):
        if not t[i] > t[i - 1]:
            sys.exit(f"aggregate_force_table: {path} line {i + 2}: the times do not increase")
    return path, t, P


def nodes(t, P, K):
    """Forces at the samples 0..K whose trapezoidal integral is P_K - P_0."""
    F = [(P[1] - P[0]) / (t[1] - t[0])]
    for i in range(1, K):
        F.append((P[i + 1] - P[i - 1]) / (t[i + 1] - t[i - 1]))
    F.append((P[K] - P[K - 1]) / (t[K] - t[K - 1]))
    return F


def trapezoid(t, F):
    return sum(0.5 * (F[i] + F[i - 1]) * (t[i] - t[i - 1]) for i in range(1, len(t)))


def make_table(t, P, threshold):
    full = nodes(t, P, len(t) - 1)
    peak = max(full)
    above = [i for i, f in enumerate(full) if f > threshold * peak]
    K = min(above[-1] + 1, len(t) - 1)
    F = nodes(t, P, K)
    clipped = [max(f, 0.0) for f in F]
    return K, F, clipped, peak


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("run", help="a cocoa-dem aggregate impact run folder")
    ap.add_argument("--out", help="the CSV to write (default RUN/force_table.csv)")
    ap.add_argument("--threshold", type=float, default=1e-5,
                    help="the table ends after the last force above this fraction of the peak")
    a = ap.parse_args()
    path, t, P = read_record(a.run)
    K, F, table, peak = make_table(t, P, a.threshold)
    m0v0 = None
    summary = os.path.join(a.run, "summary.json")
    if os.path.isfile(summary):
        s = json.load(open(summary))
        m0v0 = s.get("projectile_mass_kg", 0) * s.get("projectile_speed_m_s", 0) or None
    exact, applied = trapezoid(t[:K + 1], F), trapezoid(t[:K + 1], table)
    out = a.out or os.path.join(a.run, "force_table.csv")
    with open(out, "w") as f:
        f.write(f"# The projectile's force on the aggregate along the impact normal, from\n"
                f"# {os.path.abspath(path)} (d/dt of aggregate_momentum_n_kg_m_s;\n"
                f"# tools/aggregate_force_table.py --threshold {a.threshold:g}).\n"
                f"# Integral {applied:.10g} N s; the record's momentum {P[K] - P[0]:.10g} kg m/s "
                f"at {t[K]:.6g} s, {P[-1] - P[0]:.10g} at {t[-1]:.6g} s.\n")
        f.write("time_s,force_N\n")
        for ti, fi in zip(t[:K + 1], table):
            f.write(f"{ti:.12g},{fi:.12g}\n")

    def norm(x):
        return f" = {x / m0v0:.6f} m0 v0" if m0v0 else ""
    print(f"{out}: {K + 1} nodes over [{t[0]:g}, {t[K]:g}] s, peak force {peak:.6g} N")
    print(f"  table integral      {applied:.8g} N s{norm(applied)}")
    print(f"  record at {t[K]:.4g} s    {P[K] - P[0]:.8g} kg m/s{norm(P[K] - P[0])} "
          f"(nodes before clipping: {exact:.8g}; clipped negative forces changed it by "
          f"{applied - exact:+.3g} N s)")
    print(f"  record at {t[-1]:.4g} s   {P[-1] - P[0]:.8g} kg m/s{norm(P[-1] - P[0])} "
          f"(table / record {applied / (P[-1] - P[0]):.6f})")


if __name__ == "__main__":
    main()
