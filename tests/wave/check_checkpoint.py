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
  equals the reference's bit for bit: the HDF5 datasets byte for byte (NaN
  included: the cross-section's points outside the body are NaN, and NaN !=
  NaN, so a value comparison would call equal files different), the CSV
  text, every snapshot file (.vtu, .pvtu, snapshots.pvd) byte for byte
  except the one comment line where deal.II writes the date and time of
  writing, and the summary without its wall times; the cross-sections are
  taken before and after the checkpoint, so that both the restored and the
  continued parts are compared;
- kill -9 of both ranks after a periodic checkpoint: the rerun resumes from
  it and equals the reference bit for bit;
- a damaged rank file stops the rerun with exit code 2 naming it;
- the checkpoint of 2 ranks given to 1 rank: the run says why it does not
  resume and starts from t = 0 (a restart on another rank count is not
  implemented);
- the checkpoint files are gone once a run completes;
- the comparison itself sees a change of one value by one ulp in
  cross_section.h5 and of one byte in a snapshot (so that it can fail).

`check_checkpoint.py --compare OUT REF` runs the comparison alone on two
wave output folders (exit code 0: equal)."""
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

BIN = os.environ.get("COCOA_BIN", "build/bin")
SRC = os.environ.get("COCOA_SOURCE", ".")
MPI = os.environ.get("COCOA_MPIEXEC") or "mpirun"
PRM = os.path.join(SRC, "tests/wave/prm/small.prm")
SETS = ["Wave/Material/Rheology=elastoplastic", "Wave/Attenuation/Model=constant Q",
        "Wave/Attenuation/Qp=20", "Wave/Attenuation/Qs=10",
        "Wave/Source/Model=projectile contact", "Wave/Time stepping/End time=1.2",
        "Wave/Receivers/Cross-section times=0.05, 0.3, 0.9", "Wave/Checkpoint/Interval=0.1"]
SECTION_TIMES = [0.05, 0.3, 0.9]
# Results compared byte for byte (the snapshots and wave_summary.json: see below).
FILES = ["surface_history.h5", "cross_section.h5", "surface_summary.csv", "theta_bins.csv",
         "energy.csv"]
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
    """Every dataset of @p path as (dtype, shape, bytes): equal means bit for bit."""
    out = {}
    with h5py.File(path, "r") as f:
        f.visititems(lambda n, o: out.__setitem__(n, (o.dtype.str, o.shape, o[()].tobytes()))
                     if isinstance(o, h5py.Dataset) else None)
    return out


# deal.II writes the date and time of writing into a comment of every
# .vtu/.pvtu/.pvd file ("#This file was generated by the deal.II library on
# 2026/12/17 at 11:00:30", or time then date in .vtu): the one line the
# snapshot comparison leaves out; it must occur exactly once per file.
DATE_LINE = re.compile(rb"^#This file was generated by the deal\.II library on [0-9/: at]+$",
                       re.MULTILINE)


def snapshot_bytes(path):
    data = open(path, "rb").read()
    stripped, n = DATE_LINE.subn(b"#date", data)
    return stripped if n == 1 else data + b"(no single date line)"


def summary(out):
    with open(os.path.join(out, "wave_summary.json")) as f:
        return {k: v for k, v in json.load(f).items() if k not in TIMING}


def differences(out, ref):
    """The names of the result files of @p out that differ from @p ref's."""
    bad = []
    for name in FILES:
        a, b = os.path.join(out, name), os.path.join(ref, name)
        if not os.path.exists(a) or not os.path.exists(b):
            bad.append(name + " (missing)")
        elif name.endswith(".h5"):
            da, db = datasets(a), datasets(b)
            bad += [f"{name}:{k}" for k in sorted(set(da) | set(db)) if da.get(k) != db.get(k)]
        elif open(a, "rb").read() != open(b, "rb").read():
            bad.append(name)
    snaps = sorted(os.listdir(os.path.join(ref, "snapshots")))
    if sorted(os.listdir(os.path.join(out, "snapshots"))) != snaps or len(snaps) < 3:
        bad.append("snapshots/ (another list of files)")
    else:
        bad += ["snapshots/" + s for s in snaps
                if snapshot_bytes(os.path.join(out, "snapshots", s)) !=
                snapshot_bytes(os.path.join(ref, "snapshots", s))]
    if summary(out) != summary(ref):
        bad.append("wave_summary.json")
    return bad


def same(out, ref, what, at):
    with open(os.path.join(ref, "wave_summary.json")) as f:
        dt = json.load(f)["time_step_s"]
    steps = [round(t / dt) for t in section_times]
    expect(f"{what}: cross-sections before and after the checkpoint's step {at} "
           f"(steps {steps})", at is not None and min(steps) < at <= max(steps))
    bad = differences(out, ref)
    expect(f"{what}: every result file equals the reference's bit for bit "
           f"({', '.join(FILES)}, snapshots/*, wave_summary.json)", bad == [],
           "differ: " + ", ".join(bad))
    a, b = summary(out), summary(ref)
    if a != b:
        print("\n".join(f"     {k}: {a.get(k)} vs {b.get(k)}" for k in sorted(set(a) | set(b))
                        if a.get(k) != b.get(k)))


def leftovers(out):
    return glob.glob(os.path.join(out, "**", "*.tmp-*"), recursive=True)


def fresh(name):
    out = os.path.abspath(f"checkpoint_{name}")
    shutil.rmtree(out, ignore_errors=True)
    return out


if len(sys.argv) == 4 and sys.argv[1] == "--compare":
    # check_checkpoint.py --compare OUT REF: the same comparison of two wave
    # output folders (doc/cluster.md's measured restart).
    bad = differences(sys.argv[2], sys.argv[3])
    print("equal bit for bit" if not bad else "differ: " + ", ".join(bad))
    sys.exit(1 if bad else 0)

ref = fresh("reference")
t0 = time.time()
rc, log = run(ref)
expect("the reference run completes", rc == 0, log)
steps = int(re.search(r"(\d+) steps in", log).group(1)) if rc == 0 else 0
print(f"     reference: {steps} steps in {time.time() - t0:.1f} s")
expect("no checkpoint left after a complete run",
       not glob.glob(os.path.join(ref, "wave_checkpoint*")), str(glob.glob(os.path.join(ref, "*"))))
with h5py.File(os.path.join(ref, "cross_section.h5"), "r") as f:
    section_times = list(f["time"][()])
expect(f"the reference has the cross-sections at {SECTION_TIMES} s",
       np.allclose(section_times, SECTION_TIMES, atol=0.03), str(section_times))

# The comparison can fail: one finite cross-section value moved by one ulp,
# one byte of a snapshot piece changed.
mutated = fresh("mutated")
shutil.copytree(ref, mutated)
with h5py.File(os.path.join(mutated, "cross_section.h5"), "r+") as f:
    rv = f["radial_velocity"][()]
    k = np.flatnonzero(np.isfinite(rv))[-1]
    rv.flat[k] = np.nextafter(rv.flat[k], np.inf)
    f["radial_velocity"][...] = rv
piece = sorted(glob.glob(os.path.join(mutated, "snapshots", "*.vtu")))[-1]
with open(piece, "r+b") as f:
    f.seek(os.path.getsize(piece) - 40)
    c = f.read(1)
    f.seek(-1, 1)
    f.write(b"A" if c != b"A" else b"B")
bad = differences(mutated, ref)
expect("the comparison sees one ulp in cross_section.h5 and one byte in a snapshot",
       bad == ["cross_section.h5:radial_velocity", "snapshots/" + os.path.basename(piece)],
       str(bad))
expect("the comparison finds a copy of the reference equal to it", differences(ref, ref) == [])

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
expect(f"SIGTERM: it resumes from step {at}", "resuming from" in log and f"at step {at} " in log, log)
same(out, ref, "after SIGTERM", at)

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
same(out, ref, "after kill -9", at)

# A damaged rank file: exit code 2 naming it, nothing resumed.
out = fresh("damaged")
rc, log, seen = interrupt(out, signal.SIGTERM)
expect("damaged: the run to damage stopped at SIGTERM (exit code 143)", rc == 143, log)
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
expect("ranks: the 2-rank run stopped at SIGTERM (exit code 143)", rc == 143, log)
rc, log = run(out, 1)
expect("1 rank after a 2-rank checkpoint: completes", rc == 0, log)
expect("1 rank after a 2-rank checkpoint: says why it does not resume",
       "written on 2 ranks and this run has 1" in log and "resuming from" not in log, log)

if failures:
    sys.exit("FAIL: " + "; ".join(failures))
print("all wave checkpoint checks passed")
