"""The explicit scheme's receiver record reaches the end time: a run whose end
time is a sample time (Sample every = 3, 15 steps of 0.02 s) has its
last sample at the end time, and a cross-section asked at the end time is
recorded. That last sample (u_N, and v_N, a_N from v_{N-1/2} and the
v_{N+1/2} of a step N the run does not take) is the sample a longer run
records at that time, bit for bit, for the elastic solver with the prescribed
load and for the elastoplastic one with constant Q and the projectile
contact (whose last step looks ahead without changing the plastic and
memory-variable state). Small case, 2 ranks."""
import json, os, subprocess, sys
import h5py, numpy as np

sys.path.insert(0, os.path.join(os.environ["COCOA_SOURCE"], "tests", "tools"))
from expectations import expect, finish  # noqa: E402

bin_dir, src = os.environ["COCOA_BIN"], os.environ["COCOA_SOURCE"]
mpirun = os.environ.get("COCOA_MPIEXEC", "mpirun")
prm = f"{src}/tests/wave/prm/small.prm"
VARIANTS = {
    "elastic": [],
    "elastoplastic": ["Wave/Material/Rheology=elastoplastic", "Wave/Attenuation/Model=constant Q",
                      "Wave/Attenuation/Qp=20", "Wave/Attenuation/Qs=10",
                      "Wave/Source/Model=projectile contact"],
}
END, LONGER, DT, EVERY = 0.3, 0.4, 0.02, 3  # s, s, s, steps: 15 and 20 steps




def run(out, end, sets):
    cmd = [mpirun, "-np", "2", f"{bin_dir}/cocoa-wave", prm, "--overwrite",
           "--set", f"Output directory={out}", "--set", f"Wave/Time stepping/End time={end}",
           "--set", "Wave/Output/Snapshot interval=0", "--set", f"Wave/Receivers/Sample every={EVERY}",
           "--set", f"Wave/Time stepping/Time step={DT}",
           "--set", f"Wave/Receivers/Cross-section times=0.1, {END}"]
    for s in sets:
        cmd += ["--set", s]
    r = subprocess.run(cmd, capture_output=True, text=True)
    print(r.stdout[-800:], r.stderr[-800:])
    if r.returncode != 0:
        sys.exit(f"cocoa-wave failed ({out})")
    with open(f"{out}/wave_summary.json") as f:
        s = json.load(f)
    return h5py.File(f"{out}/surface_history.h5", "r"), h5py.File(f"{out}/cross_section.h5", "r"), s


for name, sets in VARIANTS.items():
    rec, sec, s = run(f"record_end_{name}", END, sets)
    rec_long, sec_long, _ = run(f"record_end_{name}_longer", LONGER, sets)
    dt, n = s["time_step_s"], int(s["steps"])
    t = rec["time"][:]
    expect(f"{name}: {n} steps of {dt} s, a multiple of {EVERY} (the end time is a sample time)",
           n % EVERY == 0 and abs(n * dt - END) < 1e-12)
    expect(f"{name}: the last sample at the end time ({t[-1]!r} s; {len(t)} samples, "
           f"{n // EVERY + 1} expected)", len(t) == n // EVERY + 1 and abs(t[-1] - END) < 1e-12)
    m = len(t)
    expect(f"{name}: the sample times are the longer run's first {m}",
           np.array_equal(t, rec_long["time"][:m]))
    for field in ["displacement", "velocity", "acceleration"]:
        a, b = rec[field][:], rec_long[field][:m]
        expect(f"{name}: {field} equals the longer run's bit for bit "
               f"(last sample max |value| {np.max(np.abs(a[-1])):.3e})",
               a.shape == b.shape and np.array_equal(a, b) and np.max(np.abs(a[-1])) > 0)
    times = list(sec["time"][:])
    expect(f"{name}: the cross-section at the end time recorded (times {times})",
           len(times) == 2 and abs(times[-1] - END) < 1e-12)
    if len(times) == 2:
        expect(f"{name}: the cross-sections equal the longer run's bit for bit",
               np.array_equal(sec["radial_velocity"][:], sec_long["radial_velocity"][:],
                              equal_nan=True))  # (NaN outside the body)
finish()
print("ok: the record reaches the end time and its last sample is the longer run's")
