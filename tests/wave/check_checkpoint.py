#!/usr/bin/python3
"""The wave stage's checkpoint (ctest wave.checkpoint, doc/cluster.md): the
small run of tests/wave/prm/small.prm, elastoplastic with constant Q and the
projectile contact (every piece of state a checkpoint holds: u, v, the
memory variables, the plastic strain, the projectile, the receiver and
cross-section histories, the energy tally and the snapshots), on 2 ranks:

- the reference: uninterrupted;
- SIGTERM to both ranks once the first periodic checkpoint exists (At
  signal = true): exit code 143, a checkpoint of a later step, no temporary
  file; the same command resumes ("resuming from") and every result file
  equals the reference's bit for bit (HDF5 datasets, CSV text, the summary
  without its wall times);
- kill -9 of both ranks after a periodic checkpoint: the rerun resumes from
  it and equals the reference bit for bit;
- a damaged rank file stops the rerun with exit code 2 naming it;
- the checkpoint of 2 ranks given to 1 rank: the run says why it does not
  resume and starts from t = 0 (a restart on another rank count is not
  implemented);
- the checkpoint files are gone once a run completes."""
import glob
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time

import h5py
import numpy as np

BIN = os.environ["COCOA_BIN"]
SRC = os.environ["COCOA_SOURCE"]
MPI = os.environ.get("COCOA_MPIEXEC") or "mpirun"
PRM = os.path.join(SRC, "tests/wave/prm/small.prm")
SETS = ["Wave/Material/Rheology=elastoplastic", "Wave/Attenuation/Model=constant Q",
        "Wave/Attenuation/Qp=20", "Wave/Attenuation/Qs=10",
        "Wave/Source/Model=projectile contact", "Wave/Time stepping/End time=1.2",
        "Wave/Checkpoint/Interval=0.1"]
# Results compared; wave_summary.json without the wall times and rates.
FILES = ["surface_history.h5", "cross_section.h5", "surface_summary.csv", "theta_bins.csv",
         "energy.csv", "snapshots/snapshots.pvd"]
TIMING = {"wall_time_loop_s", "dof_updates_per_second", "dof_updates_per_second_per_rank",
          "provenance"}
failures = []


def expect(what, ok, detail=""):
    print(("ok  " if ok else "FAIL") + f" {what}" + ("" if ok or not detail else f"\n{detail[-3000:]}"))
    if not ok:
        failures.append(what)


def command(out, np_=2, *extra):
    cmd = [MPI, "-np", str(np_), os.path.join(BIN, "cocoa-wave"), PRM,
           "--set", "Output directory=" + out]
    for s in SETS + list(extra):
        cmd += ["--set", s]
    return cmd


def run(out, np_=2, *extra):
    p = subprocess.run(command(out, np_, *extra), stdout=subprocess.PIPE,
                       stderr=subprocess.STDOUT, text=True)
    return p.returncode, p.stdout


def checkpoint_step(out):
    index = os.path.join(out, "wave_checkpoint.h5")
    if not os.path.exists(index):
        return None
    try:
        with h5py.File(index, "r") as f:
            return int(f.attrs["step"])
    except OSError:  # being renamed into place
        return None


def interrupt(out, sig):
    """Start the run; once its first checkpoint exists, send @p sig to both
    ranks; returns (exit code, output, step of the checkpoint seen)."""
    p = subprocess.Popen(command(out), stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                         text=True, start_new_session=True)
    seen = None
    t0 = time.time()
    while p.poll() is None and time.time() - t0 < 120:
        seen = checkpoint_step(out)
        if seen is not None:
            for r in subprocess.run(["pgrep", "-P", str(p.pid)], stdout=subprocess.PIPE,
                                    text=True).stdout.split():
                os.kill(int(r), sig)
            break
        time.sleep(0.005)
    log, _ = p.communicate(timeout=120)
    return p.returncode, log, seen


def datasets(path):
    out = {}
    with h5py.File(path, "r") as f:
        f.visititems(lambda n, o: out.__setitem__(n, o[()]) if isinstance(o, h5py.Dataset) else None)
    return out


def summary(out):
    with open(os.path.join(out, "wave_summary.json")) as f:
        return {k: v for k, v in json.load(f).items() if k not in TIMING}


def same(out, ref, what):
    for name in FILES:
        a, b = os.path.join(out, name), os.path.join(ref, name)
        if not os.path.exists(b):
            expect(f"{what}: the reference has {name}", False)
            continue
        if name.endswith(".h5"):
            da, db = datasets(a), datasets(b)
            ok = da.keys() == db.keys() and all(np.array_equal(da[k], db[k]) for k in da)
        else:
            ok = open(a, "rb").read() == open(b, "rb").read()
        expect(f"{what}: {name} equals the reference's bit for bit", ok)
    snaps = sorted(os.path.basename(s) for s in glob.glob(os.path.join(ref, "snapshots", "*.vtu")))
    expect(f"{what}: the snapshots equal the reference's", len(snaps) > 0 and all(
        open(os.path.join(out, "snapshots", s), "rb").read() ==
        open(os.path.join(ref, "snapshots", s), "rb").read() for s in snaps))
    a, b = summary(out), summary(ref)
    expect(f"{what}: wave_summary.json equals the reference's (without wall times)", a == b,
           "\n".join(f"{k}: {a.get(k)} vs {b.get(k)}" for k in sorted(set(a) | set(b))
                     if a.get(k) != b.get(k)))


def leftovers(out):
    return glob.glob(os.path.join(out, "**", "*.tmp-*"), recursive=True)


def fresh(name):
    out = os.path.abspath(f"checkpoint_{name}")
    shutil.rmtree(out, ignore_errors=True)
    return out


ref = fresh("reference")
t0 = time.time()
rc, log = run(ref)
expect("the reference run completes", rc == 0, log)
steps = int(re.search(r"(\d+) steps in", log).group(1)) if rc == 0 else 0
print(f"     reference: {steps} steps in {time.time() - t0:.1f} s")
expect("no checkpoint left after a complete run",
       not glob.glob(os.path.join(ref, "wave_checkpoint*")), str(glob.glob(os.path.join(ref, "*"))))

# SIGTERM: the checkpoint at the signal, then the same command resumes.
out = fresh("sigterm")
rc, log, seen = interrupt(out, signal.SIGTERM)
expect("SIGTERM: exit code 143", rc == 143, log)
expect("SIGTERM: the message names the checkpoint written",
       "checkpoint written to " + os.path.join(out, "wave_checkpoint.h5") in log, log)
at = checkpoint_step(out)
expect(f"SIGTERM: a checkpoint after the periodic one of step {seen} (step {at})",
       at is not None and seen is not None and at >= seen and 0 < at < steps)
expect("SIGTERM: no temporary file left", leftovers(out) == [], str(leftovers(out)))
rc, log = run(out)
expect("SIGTERM: the same command completes", rc == 0, log)
expect(f"SIGTERM: it resumes from step {at}", f"resuming from" in log and f"at step {at} " in log, log)
same(out, ref, "after SIGTERM")

# kill -9: no handler runs; the rerun continues from the last periodic checkpoint.
out = fresh("kill9")
rc, log, seen = interrupt(out, signal.SIGKILL)
at = checkpoint_step(out)
with open(os.path.join(ref, "wave_summary.json")) as f:
    every = round(0.1 / json.load(f)["time_step_s"])
expect(f"kill -9: a periodic checkpoint is left (every {every} steps)",
       at is not None and at % every == 0, f"step {at}")
rc, log = run(out)
expect("kill -9: the same command completes", rc == 0, log)
expect("kill -9: it resumes from the periodic checkpoint", f"at step {at} " in log, log)
same(out, ref, "after kill -9")

# A damaged rank file: exit code 2 naming it, nothing resumed.
out = fresh("damaged")
rc, log, seen = interrupt(out, signal.SIGTERM)
files = sorted(glob.glob(os.path.join(out, "wave_checkpoint.step*.rank1.h5")))
if files:
    with open(files[-1], "r+b") as f:
        f.seek(os.path.getsize(files[-1]) // 2)
        f.write(b"\x00" * 64)
rc, log = run(out)
expect("a damaged checkpoint: exit code 2", rc == 2, log)
expect("a damaged checkpoint: the message names the file",
       bool(files) and os.path.basename(files[-1]) in log and "cannot be used" in log, log)

# Another rank count: said, and started from the beginning.
out = fresh("ranks")
rc, log, seen = interrupt(out, signal.SIGTERM)
rc, log = run(out, 1)
expect("1 rank after a 2-rank checkpoint: completes", rc == 0, log)
expect("1 rank after a 2-rank checkpoint: says why it does not resume",
       "written on 2 ranks and this run has 1" in log and "resuming from" not in log, log)

if failures:
    sys.exit("FAIL: " + "; ".join(failures))
print("all wave checkpoint checks passed")
