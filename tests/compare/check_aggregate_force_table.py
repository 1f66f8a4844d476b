"""tools/aggregate_force_table.py (issue 17 item 3): from a synthetic
projectile record whose aggregate momentum is a known pulse P(t) = P0 S(t)
(a half-sine force of 0.2 s, then a weak second contact, then a constant
-5 N pull), sampled at the alternating 9.0 / 11.2 ms spacing of the
reference run, the table's trapezoidal integral equals the record's
momentum at the table's end to round-off; the forces at the nodes are the
analytic force to the second-order error of the differences; the table ends
after the last force above the threshold; negative forces are set to 0; a
folder without projectile.csv is refused, naming the file."""
import csv, math, os, subprocess, sys

tool = os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, os.pardir, "tools",
                    "aggregate_force_table.py")
P0, T, F2 = 3.0e6, 0.2, 5e5  # [kg m/s], [s], second contact's peak force [N]


def momentum(t):
    p = P0 * 0.5 * (1 - math.cos(math.pi * min(t, T) / T))
    if 0.3 < t:  # a weak second contact, half-sine of 0.05 s
        u = min(t - 0.3, 0.05)
        p += F2 * 0.05 / math.pi * (1 - math.cos(math.pi * u / 0.05))
    return p - 5.0 * t  # the projectile's gravity pull


def force(t):
    f = P0 * math.pi / (2 * T) * math.sin(math.pi * t / T) if t < T else 0.0
    if 0.3 < t < 0.35:
        f += F2 * math.sin(math.pi * (t - 0.3) / 0.05)
    return f - 5.0


os.makedirs("agg_run", exist_ok=True)
times, t = [], 0.0
for i in range(300):
    times.append(t)
    t += 0.008992230128 if i % 2 == 0 else 0.011240287660
with open("agg_run/projectile.csv", "w") as f:
    f.write("time_s,x_m,y_m,z_m,v_n_m_s,speed_m_s,aggregate_momentum_n_kg_m_s,momentum_error\n")
    for t in times:
        f.write(f"{t:.12g},0,0,0,0,0,{momentum(t):.12g},0\n")
r = subprocess.run([sys.executable, tool, "agg_run", "--out", "table.csv"], capture_output=True, text=True)
print(r.stdout + r.stderr)
failed = r.returncode != 0
rows = list(csv.DictReader(line for line in open("table.csv") if not line.startswith("#")))
tt = [float(x["time_s"]) for x in rows]
ff = [float(x["force_N"]) for x in rows]
K = len(tt) - 1
integral = sum(0.5 * (ff[i] + ff[i - 1]) * (tt[i] - tt[i - 1]) for i in range(1, len(tt)))
# The pull (-5 N) is clipped at the nodes where the force is negative.
clipped = 0.0
for i in range(K + 1):
    raw = force(tt[i]) if 0 < i < K else None
    if raw is not None and raw < 0:
        w = 0.5 * (tt[min(i + 1, K)] - tt[max(i - 1, 0)])
        clipped += 5.0 * w
expected = momentum(tt[K]) - momentum(0)
checks = [
    ("the table ends after the second contact", 0.35 < tt[-1] < 0.40, f"{tt[-1]:.4f} s"),
    ("no negative force", min(ff) >= 0, f"{min(ff):.3g} N"),
    ("integral = record's momentum at the end (to the clipped pull)",
     abs(integral - expected) <= clipped + 1e-9 * P0, f"{integral:.10g} vs {expected:.10g}, clipped <= {clipped:.3g}"),
]
err = max(abs(ff[i] - max(force(tt[i]), 0.0)) for i in range(1, K) if tt[i] < T - 0.015)
peak = P0 * math.pi / (2 * T)
# A node's value is the mean force over its two intervals, centred half the
# difference of the spacings (1.1 ms) off the node: error <= that times
# max |F'| plus h^2 / 6 max |F''| (h the longer spacing).
h1, h2 = 0.008992230128, 0.011240287660
bound = 0.5 * (h2 - h1) * peak * math.pi / T + h2 ** 2 / 6 * peak * (math.pi / T) ** 2
checks.append(("forces = the analytic force to the central differences' error", err <= bound,
               f"max error {err:.4g} N, bound {bound:.4g} N ({err / peak:.2e} of the peak)"))
for name, ok, detail in checks:
    print(f"{'ok  ' if ok else 'FAIL'} {name}: {detail}")
    failed |= not ok
os.makedirs("empty_run", exist_ok=True)
r = subprocess.run([sys.executable, tool, "empty_run"], capture_output=True, text=True)
ok = r.returncode != 0 and "empty_run/projectile.csv does not exist" in r.stderr
print(f"{'ok  ' if ok else 'FAIL'} a folder without projectile.csv: {r.stderr.strip()}")
failed |= not ok
sys.exit(1 if failed else 0)
