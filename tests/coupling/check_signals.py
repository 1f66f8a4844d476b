#!/usr/bin/python3
"""SIGTERM, as a batch system sends it before it kills a job (ctest
coupling.signals, doc/cluster.md), on copies of the tiny pipeline's complete
run (the coupling.pipeline fixture) with longer DEM boxes:

- the reference: the same command, uninterrupted;
- SIGTERM to every rank (as SLURM sends it) while a DEM box runs, with
  DEM/Checkpoint/At signal = false: exit code 143, interrupted.json names the dem stage, no temporary
  file is left, the stage's manifest is not complete; the same command then
  resumes (finished boxes skipped) and every box's launches.h5 and
  quantiles.csv, ejecta.h5 and report/summary.json equal the reference's;
  a later run with other contact entries remakes the resumed boxes' packings
  (it used to stop on them);
- SIGTERM to mpirun only, At signal = true (the default): mpirun passes it
  on (and exits with 1), the box writes its checkpoint at the signal and the
  resumed box continues from it;
- SIGTERM during the wave's stepping: exit code 143, interrupted.json names
  the wave stage, no temporary file, the wave's checkpoint written; the same
  command resumes it and its results equal an uninterrupted run's bit for
  bit."""
import glob
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import pipeline_harness as h  # noqa: E402
from pipeline_harness import same_h5, same_text, status, temporaries  # noqa: E402

sys.path.insert(0, os.path.join(h.SRC, "tests", "tools"))
from mpi_kill import ranks, term_ranks, wait_dead  # noqa: E402

# Boxes of a few seconds each (the tiny ones end in a blink), periodic
# checkpoints; no figures (not what is tested here).
ARGS = ["--set", "Coupling/DEM/Flight time=3", "--set", "DEM/Checkpoint/Interval=0.05",
        "--set", "Pipeline/Make figures=false"]
checks = h.Checks()
expect = checks.expect


def command(out, *extra):
    return h.command(out, ARGS, *extra)


def copy(name):
    return h.copy("signals", name)


def run(out, *extra):
    return h.run(command(out, *extra))


def interrupt(out, when, *extra, delay=1.0, to="ranks", stepping=False):
    """Start the command; `delay` seconds after a line matching `when` (and,
    with `stepping`, once some DEM box has written a periodic checkpoint:
    it is past its packing) send SIGTERM to every rank (what SLURM does at a
    time limit; mpirun then exits with their code) or to mpirun only (which
    passes it on to the ranks and itself exits with 1: Open MPI 4.1,
    tests/tools/mpi_kill.py); returns (exit code, output) once mpirun and
    every rank have ended."""
    p = subprocess.Popen(command(out, *extra), stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                         text=True, start_new_session=True)
    log, signalled = [], []
    for line in p.stdout:
        log.append(line)
        if re.search(when, line):
            t0 = time.time()
            while stepping and time.time() - t0 < 60 and not glob.glob(
                    os.path.join(out, "dem", "theta_*", "checkpoint.h5")):
                time.sleep(0.01)
            time.sleep(delay)
            if to == "mpirun":
                signalled = ranks(p)
                p.send_signal(signal.SIGTERM)
            else:
                signalled = term_ranks(p)
            break
    rest, _ = p.communicate(timeout=120)
    wait_dead(signalled)  # no rank outlives mpirun into the rerun
    return p.returncode, "".join(log) + rest


def compare(out, ref, what):
    bad = h.differences(out, ref, h5=["ejecta/ejecta.h5"])
    expect(f"{what}: every box's launches.h5 and quantiles.csv, ejecta.h5 and summary.json "
           "(without its provenance) equal the reference's", bad == [], "differ: " + "; ".join(bad))


h.require_fixture()

ref = copy("reference")
t0 = time.time()
rc, log = run(ref, "--set", "DEM/Checkpoint/At signal=false")
expect("the reference run completes", rc == 0, log)
n_boxes = len(re.findall(r"cocoa: dem theta_\S+ done", log))
print(f"     reference: {n_boxes} boxes in {time.time() - t0:.1f} s")

# SIGTERM in a box, no checkpoint at the signal: resumed bit for bit.
out = copy("no_checkpoint")
rc, log = interrupt(out, r"cocoa: dem theta_\S+ starts", "--set", "DEM/Checkpoint/At signal=false")
expect("SIGTERM in a DEM box: exit code 143", rc == 143, log)
expect("the message says it was interrupted", "cocoa: interrupted: interrupted by signal 15" in log, log)
rec = os.path.join(out, "interrupted.json")
expect("interrupted.json names the dem stage",
       os.path.exists(rec) and json.load(open(rec)).get("stage") == "dem" and
       json.load(open(rec)).get("signal") == 15)
expect("no temporary file left", temporaries(out) == [], str(temporaries(out)))
expect("the dem stage is not complete", status(os.path.join(out, "dem", "dem.run.json")) == "running")
rc, log = run(out, "--set", "DEM/Checkpoint/At signal=false")
expect("the same command resumes", rc == 0, log)
expect("it says the last run was interrupted", "cocoa: the last run was interrupted" in log, log)
expect("interrupted.json is removed once complete", not os.path.exists(rec))
compare(out, ref, "resumed")
# The resumed box reused the packing its interrupted run made; a later run
# with another contact modulus must make its packing anew, not stop on the
# old one (the stale-packing stop of doc/pipeline.md). (On a copy: the
# resumed run's results stay as compared above.)
stiff = os.path.abspath("output/signals_stiffer")
shutil.rmtree(stiff, ignore_errors=True)
shutil.copytree(out, stiff)
rc, log = run(stiff, "--set", "DEM/Checkpoint/At signal=false", "--set", "DEM/Contact/Young modulus=2e7")
expect("after a resume, other contact entries: the packings are made anew", rc == 0, log)

# SIGTERM in a box with the checkpoint at the signal (the default).
out = copy("checkpoint")
rc, log = interrupt(out, r"cocoa: dem theta_\S+ starts", "--set", "DEM/Checkpoint/At signal=true",
                    to="mpirun", stepping=True, delay=0.2)
expect("SIGTERM to mpirun, checkpoint at the signal: mpirun's exit code 1, the ranks' message",
       rc == 1 and "cocoa: interrupted: interrupted by signal 15" in log, log)
m = re.search(r"checkpoint written to (\S+checkpoint\.h5)", log)
expect("the message names the checkpoint written", m is not None, log)
expect("no temporary file left (checkpoint)", temporaries(out) == [], str(temporaries(out)))
rc, log = run(out, "--set", "DEM/Checkpoint/At signal=true")
expect("the same command resumes (checkpoint)", rc == 0, log)
if m:
    with open(os.path.join(os.path.dirname(m.group(1)), "dem.log")) as f:
        expect("the interrupted box continued from its checkpoint", "dem: resuming from" in f.read())

# SIGTERM during the wave's stepping: the wave writes its checkpoint at the
# signal, and the same command resumes from it, bit for bit. (A longer
# record than the tiny one, whose stepping takes 0.05 s.) The signal goes
# at once after the first periodic checkpoint (step 40 of 4,762), not after
# a wall-clock delay: a fast machine steps the whole record in 0.5 s, and a
# delay of 0.5 s after the first step once let it finish before the signal.
# The reference runs without periodic checkpoints (the interval is left out
# of the run's identity and must not change a result).
WAVE = ["--only", "wave", "--set", "Wave/Time stepping/End time=120"]
PERIODIC = ["--set", "Wave/Checkpoint/Interval=1"]
wave_ref = copy("wave_reference")
rc, log = run(wave_ref, *WAVE)
expect("the wave reference completes", rc == 0, log)
out = copy("wave")
rc, log = interrupt(out, r"wave: checkpoint of step \d+ ", *WAVE, *PERIODIC, delay=0)
expect("SIGTERM in the wave stage: exit code 143", rc == 143, log)
expect("interrupted.json names the wave stage",
       os.path.exists(os.path.join(out, "interrupted.json")) and
       json.load(open(os.path.join(out, "interrupted.json"))).get("stage") == "wave")
expect("no temporary file left (wave)", temporaries(out) == [], str(temporaries(out)))
expect("the wave stage is not complete", status(os.path.join(out, "wave", "wave.run.json")) == "running")
expect("the wave's checkpoint is written", "checkpoint written to" in log and
       os.path.exists(os.path.join(out, "wave", "wave_checkpoint.h5")), log)
expect("the signal came during the stepping (the message names the step)",
       re.search(r"the wave stage stopped after step \d+ of 4762", log) is not None, log)
rc, log = run(out, *WAVE, *PERIODIC)
expect("the same command resumes the wave", rc == 0 and "wave: resuming from" in log, log)
for name in ["surface_history.h5", "cross_section.h5"]:
    expect(f"resumed wave: {name} equals the uninterrupted one's",
           same_h5(os.path.join(out, "wave", name), os.path.join(wave_ref, "wave", name)))
for name in ["energy.csv", "surface_summary.csv", "theta_bins.csv"]:
    expect(f"resumed wave: {name} equals the uninterrupted one's",
           same_text(os.path.join(out, "wave", name), os.path.join(wave_ref, "wave", name)))
expect("resumed wave: no checkpoint left", not glob.glob(os.path.join(out, "wave", "wave_checkpoint*")))

checks.finish("all signal checks passed")
