"""Wave/Output/Energy interval: the energy budget at fewer steps closes at every
row it writes and changes nothing else. The small case, elastoplastic with
constant Q and the projectile contact (dissipation in the memory variables and
the plastic strain, source work from the contact), on 2 ranks: once with the
default (a row at every receiver sample, here every step) and once with an
interval of 7 steps. The second run's rows lie at the steps that are multiples
of 7 and at the last step, each row equal bit for bit to the first run's row
of the same step (the dissipation and the source work are summed at every
step, the kinetic and stored energy are functions of the state), every row
closes to 1e-10 of the work, and the receivers' records are bit for bit the
same."""
import json, os, subprocess, sys
import h5py, numpy as np

sys.path.insert(0, os.path.join(os.environ["COCOA_SOURCE"], "tests", "tools"))
from expectations import expect, finish  # noqa: E402

bin_dir, src = os.environ["COCOA_BIN"], os.environ["COCOA_SOURCE"]
mpirun = os.environ.get("COCOA_MPIEXEC", "mpirun")
prm = f"{src}/tests/wave/prm/small.prm"
SETS = ["Wave/Material/Rheology=elastoplastic", "Wave/Attenuation/Model=constant Q",
        "Wave/Attenuation/Qp=20", "Wave/Attenuation/Qs=10",
        "Wave/Source/Model=projectile contact", "Wave/Output/Snapshot interval=0"]
EVERY = 7  # steps between the rows of the second run




def run(out, *extra):
    cmd = [mpirun, "-np", "2", f"{bin_dir}/cocoa-wave", prm, "--overwrite",
           "--set", f"Output directory={out}"]
    for s in SETS + list(extra):
        cmd += ["--set", s]
    r = subprocess.run(cmd, capture_output=True, text=True)
    print(r.stdout[-1200:], r.stderr[-1200:])
    if r.returncode != 0:
        sys.exit(f"cocoa-wave failed ({out})")
    rows = np.genfromtxt(f"{out}/energy.csv", delimiter=",", names=True)
    with open(f"{out}/wave_summary.json") as f:
        return rows, json.load(f)


every_sample, s_a = run("energy_every_sample")
dt, n_steps = s_a["time_step_s"], int(s_a["steps"])
interval, s_b = run("energy_interval", f"Wave/Output/Energy interval={EVERY * dt!r}")
# row k (step k, k >= 1) at t_{k-1/2}
steps_a = np.rint(every_sample["time_s"] / dt + 0.5).astype(int)
steps_b = np.rint(interval["time_s"] / dt + 0.5).astype(int)
expect(f"the default run has a row at every step (Sample every = 1): {len(steps_a)} rows, "
       f"{n_steps} steps", np.array_equal(steps_a, np.arange(1, n_steps + 1)))
want = sorted(set(range(EVERY, n_steps + 1, EVERY)) | {n_steps})
expect(f"Energy interval = {EVERY} dt: rows at the multiples of {EVERY} and the last step "
       f"({len(steps_b)} rows, {len(want)} expected)", list(steps_b) == want)
if list(steps_b) == want:
    same = all(np.array_equal(np.array(list(interval[i])),
                              np.array(list(every_sample[k - 1])))
               for i, k in enumerate(steps_b))
    expect("each row equals the default run's row of its step bit for bit", same)
work = np.max(np.abs(interval["source_work_J"]))
worst = np.max(np.abs(interval["balance_error_J"])) / work
expect(f"the source injected work ({work:.3e} J)", work > 0)
expect(f"every row closes: max |balance error| / work = {worst:.2e} <= 1e-10", worst <= 1e-10)
expect("dissipation present in the rows (attenuation > 0, plastic > 0)",
       interval["attenuation_dissipated_J"][-1] > 0 and interval["plastic_dissipated_J"][-1] > 0)
with h5py.File("energy_every_sample/surface_history.h5", "r") as a, \
        h5py.File("energy_interval/surface_history.h5", "r") as b:
    expect("surface_history.h5 equal bit for bit",
           all(np.array_equal(a[k][:], b[k][:]) for k in ["time", "displacement", "velocity",
                                                         "acceleration"]))
for key in ["energy_source_work_J", "energy_balance_error_J", "final_discrete_energy_J"]:
    expect(f"wave_summary.json {key} equal ({s_a[key]!r})", s_a[key] == s_b[key])
finish()
print(f"ok: Energy interval = {EVERY} dt: {len(steps_b)} of {n_steps} rows, each the "
      f"default's, budget closes to {worst:.1e}")
