#!/usr/bin/python3
"""A standalone run's identity is its physics (ctest wave.identity,
doc/cluster.md; common/run_identity.h): cocoa-wave on the small run of
tests/wave/prm/small.prm (End time 1.2 s, 2 ranks):

- the reference: uninterrupted, no periodic checkpoint;
- kill -9 of both ranks and mpirun (tests/tools/mpi_kill.py) once a
  periodic checkpoint (every 0.1 s) exists; no rank alive before the rerun;
- the same command with another Wave/Checkpoint/Interval (0.25) and
  another Wave/Time stepping/Progress interval: it does not stop on
  "results of another cocoa-wave run", resumes from the checkpoint left by
  the killed run, and every result file equals the reference's bit for bit
  (tests/wave/check_checkpoint.py --compare: HDF5 datasets, CSV text,
  snapshots but their date line, wave_summary.json without wall times);
- a second killed run, rerun with a changed physical entry (Wave/Time
  stepping/End time 1.3 instead of 1.2): exit code 2, the message says the
  folder holds another run's results, nothing resumed; the same with
  --overwrite completes from step 0 (no "resuming from"): the checkpoint of
  other physics is not used."""
import glob
import os
import re
import shutil
import subprocess
import sys
import time

import h5py

BIN = os.environ.get("COCOA_BIN", "build/bin")
SRC = os.environ.get("COCOA_SOURCE", ".")
MPI = os.environ.get("COCOA_MPIEXEC") or "mpirun"
PRM = os.path.join(SRC, "tests/wave/prm/small.prm")
sys.path.insert(0, os.path.join(SRC, "tests", "tools"))
from mpi_kill import kill_all  # noqa: E402
from expectations import expect, finish  # noqa: E402

SETS = ["Wave/Time stepping/End time=1.2"]
PERIODIC = ["Wave/Checkpoint/Interval=0.1"]
OTHER = ["Wave/Checkpoint/Interval=0.25", "Wave/Time stepping/Progress interval=0.5"]




def command(out, *sets, overwrite=False):
    cmd = [MPI, "-np", "2", os.path.join(BIN, "cocoa-wave"), PRM, "--set", "Output directory=" + out]
    for s in SETS + list(sets):
        cmd += ["--set", s]
    return cmd + (["--overwrite"] if overwrite else [])


def run(out, *sets, overwrite=False):
    p = subprocess.run(command(out, *sets, overwrite=overwrite), stdout=subprocess.PIPE,
                       stderr=subprocess.STDOUT, text=True)
    return p.returncode, p.stdout


def checkpoint_step(out):
    try:
        with h5py.File(os.path.join(out, "wave_checkpoint.h5"), "r") as f:
            return int(f.attrs["step"])
    except (OSError, KeyError):  # not there yet, or being renamed into place
        return None


def killed(name):
    """A run with periodic checkpoints, killed (-9, every process) once its
    first checkpoint exists: (folder, step of the checkpoint left)."""
    out = os.path.abspath(f"identity_{name}")
    shutil.rmtree(out, ignore_errors=True)
    p = subprocess.Popen(command(out, *PERIODIC), stdout=subprocess.DEVNULL,
                         stderr=subprocess.DEVNULL, start_new_session=True)
    t0 = time.time()
    while p.poll() is None and time.time() - t0 < 120 and checkpoint_step(out) is None:
        time.sleep(0.005)
    running = p.poll() is None
    kill_all(p)  # raises if a rank is still alive
    at = checkpoint_step(out)
    expect(f"{name}: killed while running, after a periodic checkpoint (step {at}), no result "
           "written", running and at is not None and
           not os.path.exists(os.path.join(out, "surface_history.h5")))
    return out, at


ref = os.path.abspath("identity_reference")
shutil.rmtree(ref, ignore_errors=True)
t0 = time.time()
rc, log = run(ref)
expect(f"the reference completes ({time.time() - t0:.1f} s)", rc == 0, log)

# Another checkpoint and progress interval: the same run, resumed.
out, at = killed("interval")
rc, log = run(out, *OTHER)
expect("another checkpoint interval: not refused as another run's folder",
       "results of another" not in log, log)
expect(f"another checkpoint interval: completes, resumed from the killed run's step {at}",
       rc == 0 and re.search(rf"resuming from \S+ at step {at} ", log) is not None, log)
cmp = subprocess.run([sys.executable, os.path.join(SRC, "tests/wave/check_checkpoint.py"),
                      "--compare", out, ref], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                     text=True)
expect("another checkpoint interval: every result equals the uninterrupted run's bit for bit",
       cmp.returncode == 0, cmp.stdout)
expect("another checkpoint interval: no checkpoint left",
       not glob.glob(os.path.join(out, "wave_checkpoint*")))

# Changed physics: not the same run, its checkpoint not used.
out, at = killed("physics")
physics = "Wave/Time stepping/End time=1.3"
rc, log = run(out, *PERIODIC, physics)
expect("a changed physical entry: exit code 2, another run's results, nothing resumed",
       rc == 2 and "holds results of another cocoa-wave run" in log and "resuming" not in log, log)
rc, log = run(out, *PERIODIC, physics, overwrite=True)
expect("a changed physical entry with --overwrite: completes from the start (the checkpoint of "
       "other physics not used)", rc == 0 and "resuming from" not in log, log)

finish()
print("wave.identity: passed")
