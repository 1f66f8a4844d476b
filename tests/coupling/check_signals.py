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

import h5py
import numpy as np

BIN = os.environ["COCOA_BIN"]
SRC = os.environ["COCOA_SOURCE"]
MPI = os.environ.get("COCOA_MPIEXEC") or "mpirun"
FIXTURE = os.path.abspath("output/tiny_pipeline")
PRM = os.path.join(SRC, "tests/coupling/prm/tiny_pipeline.prm")
# Boxes of a few seconds each (the tiny ones end in a blink), periodic
# checkpoints; no figures (not what is tested here).
ARGS = ["--set", "Coupling/DEM/Flight time=3", "--set", "DEM/Checkpoint/Interval=0.05",
        "--set", "Pipeline/Make figures=false"]
failures = []


def command(out, *extra):
    return [MPI, "-np", "2", os.path.join(BIN, "cocoa"), PRM, "--set", "Output directory=" + out,
            *ARGS, *extra]


def expect(what, ok, detail=""):
    print(("ok  " if ok else "FAIL") + f" {what}" + ("" if ok or not detail else f"\n{detail}"))
    if not ok:
        failures.append(what)


def copy(name):
    out = os.path.abspath(f"output/signals_{name}")
    shutil.rmtree(out, ignore_errors=True)
    shutil.copytree(FIXTURE, out)
    return out


def run(out, *extra):
    p = subprocess.run(command(out, *extra), stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                       text=True)
    return p.returncode, p.stdout


def interrupt(out, when, *extra, delay=1.0, to="ranks", stepping=False):
    """Start the command; `delay` seconds after a line matching `when` (and,
    with `stepping`, once some DEM box has written a periodic checkpoint:
    it is past its packing) send SIGTERM to every rank (what SLURM does at a
    time limit; mpirun then exits with their code) or to mpirun only (which
    passes it on to the ranks and itself exits with 1: Open MPI 4.1);
    returns (exit code, output)."""
    p = subprocess.Popen(command(out, *extra), stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                         text=True, start_new_session=True)
    log = []
    for line in p.stdout:
        log.append(line)
        if re.search(when, line):
            t0 = time.time()
            while stepping and time.time() - t0 < 60 and not glob.glob(
                    os.path.join(out, "dem", "theta_*", "checkpoint.h5")):
                time.sleep(0.01)
            time.sleep(delay)
            if to == "mpirun":
                p.send_signal(signal.SIGTERM)
            else:
                ranks = subprocess.run(["pgrep", "-P", str(p.pid)], stdout=subprocess.PIPE,
                                       text=True).stdout.split()
                for r in ranks:
                    os.kill(int(r), signal.SIGTERM)
            break
    rest, _ = p.communicate(timeout=120)
    return p.returncode, "".join(log) + rest


def datasets(path):
    out = {}
    with h5py.File(path, "r") as f:
        f.visititems(lambda n, o: out.__setitem__(n, o[()]) if isinstance(o, h5py.Dataset) else None)
    return out


def same_h5(a, b):
    da, db = datasets(a), datasets(b)
    return da.keys() == db.keys() and all(np.array_equal(da[k], db[k], equal_nan=True) for k in da)


def temporaries(out):
    return glob.glob(os.path.join(out, "**", "*.tmp-*"), recursive=True)


def status(manifest):
    with open(manifest) as f:
        return json.load(f)["status"]


def compare(out, ref, what):
    boxes = sorted(os.path.basename(d) for d in glob.glob(os.path.join(ref, "dem", "theta_*")))
    expect(f"{what}: the same boxes", boxes == sorted(
        os.path.basename(d) for d in glob.glob(os.path.join(out, "dem", "theta_*"))))
    for b in boxes:
        ok = same_h5(os.path.join(out, "dem", b, "launches.h5"), os.path.join(ref, "dem", b, "launches.h5"))
        with open(os.path.join(out, "dem", b, "quantiles.csv")) as f1, \
             open(os.path.join(ref, "dem", b, "quantiles.csv")) as f2:
            ok = ok and f1.read() == f2.read()
        expect(f"{what}: {b} launches.h5 and quantiles.csv equal the reference's", ok)
    expect(f"{what}: ejecta.h5 equals the reference's",
           same_h5(os.path.join(out, "ejecta", "ejecta.h5"), os.path.join(ref, "ejecta", "ejecta.h5")))
    a, b = summary(out), summary(ref)
    expect(f"{what}: summary.json equals the reference's (without its provenance)", a == b,
           "\n".join(f"  {k}: {a.get(k)} vs {b.get(k)}" for k in sorted(set(a) | set(b))
                     if a.get(k) != b.get(k)))


def summary(out):
    """report/summary.json without its provenance (version, revision, the
    parameters' hash, which covers the output folder, and the UTC time: they
    differ between any two runs in two folders; doc/exchange.md)."""
    with open(os.path.join(out, "report", "summary.json")) as f:
        s = json.load(f)
    s.pop("provenance", None)
    return s


if not os.path.exists(os.path.join(FIXTURE, "report", "summary.json")):
    sys.exit(f"FAIL: no complete tiny pipeline run in {FIXTURE} (run coupling.pipeline first)")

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
# record than the tiny one, whose stepping takes 0.05 s.)
WAVE = ["--only", "wave", "--set", "Wave/Time stepping/End time=120"]
wave_ref = copy("wave_reference")
rc, log = run(wave_ref, *WAVE)
expect("the wave reference completes", rc == 0, log)
out = copy("wave")
rc, log = interrupt(out, r"wave: step 1/", *WAVE, delay=0.5)
expect("SIGTERM in the wave stage: exit code 143", rc == 143, log)
expect("interrupted.json names the wave stage",
       os.path.exists(os.path.join(out, "interrupted.json")) and
       json.load(open(os.path.join(out, "interrupted.json"))).get("stage") == "wave")
expect("no temporary file left (wave)", temporaries(out) == [], str(temporaries(out)))
expect("the wave stage is not complete", status(os.path.join(out, "wave", "wave.run.json")) == "running")
expect("the wave's checkpoint is written", "checkpoint written to" in log and
       os.path.exists(os.path.join(out, "wave", "wave_checkpoint.h5")), log)
rc, log = run(out, *WAVE)
expect("the same command resumes the wave", rc == 0 and "wave: resuming from" in log, log)
for name in ["surface_history.h5", "cross_section.h5"]:
    expect(f"resumed wave: {name} equals the uninterrupted one's",
           same_h5(os.path.join(out, "wave", name), os.path.join(wave_ref, "wave", name)))
for name in ["energy.csv", "surface_summary.csv", "theta_bins.csv"]:
    expect(f"resumed wave: {name} equals the uninterrupted one's",
           open(os.path.join(out, "wave", name)).read() ==
           open(os.path.join(wave_ref, "wave", name)).read())
expect("resumed wave: no checkpoint left", not glob.glob(os.path.join(out, "wave", "wave_checkpoint*")))

if failures:
    sys.exit("FAIL: " + "; ".join(failures))
print("all signal checks passed")
