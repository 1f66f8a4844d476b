#!/usr/bin/python3
"""The pipeline's skip/rerun logic on a tiny configuration (ctest
coupling.pipeline): a first run runs every stage; a rerun skips them all; a
changed parameter reruns its stage and the later ones whose inputs changed;
--from and --only; an interrupted run resumes, skipping finished DEM boxes.
Leaves the complete run in OUT (the report test reads it)."""
import os
import re
import shutil
import subprocess
import sys

BIN = os.environ["COCOA_BIN"]
SRC = os.environ["COCOA_SOURCE"]
MPI = os.environ.get("COCOA_MPIEXEC") or "mpirun"
OUT = os.path.abspath("output/tiny_pipeline")
PRM = os.path.join(SRC, "tests/coupling/prm/tiny_pipeline.prm")
sys.path.insert(0, os.path.join(SRC, "tests", "tools"))
from mpi_kill import kill_all  # noqa: E402
STAGES = ["wave", "floor", "dem", "ejecta", "dispersion", "photometry", "report"]
failures = []


def command(*extra):
    return [MPI, "-np", "2", os.path.join(BIN, "cocoa"), PRM, "--set", "Output directory=" + OUT, *extra]


def run(*extra):
    p = subprocess.run(command(*extra), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if p.returncode != 0:
        print(p.stdout)
        sys.exit(f"FAIL: cocoa {' '.join(extra)} exited with {p.returncode}")
    return p.stdout


def started(log):
    return [s for s in STAGES if f"cocoa: stage {s} starts" in log]


def skipped(log):
    return [s for s in STAGES if f"cocoa: stage {s} is up to date" in log]


def expect(what, got, want):
    ok = got == want
    print(("ok  " if ok else "FAIL") + f" {what}: {got}" + ("" if ok else f" (expected {want})"))
    if not ok:
        failures.append(what)


shutil.rmtree(OUT, ignore_errors=True)
log = run()
expect("first run starts", started(log), STAGES)
for key in ["lofted mass", "fraction above escape speed", "optical depth at +167 s", "peak brightening"]:
    expect(f"final summary has '{key}'", key in log, True)
expect("report written", os.path.exists(os.path.join(OUT, "report", "index.html")), True)
expect("ejecta.h5 written", os.path.exists(os.path.join(OUT, "ejecta", "ejecta.h5")), True)
n_boxes = len(re.findall(r"cocoa: dem theta_\S+ done", log))
expect("some DEM boxes ran", n_boxes > 0, True)
expect("some bins skipped as too weak or not reached", "DEM skipped" in log, True)

log = run()
expect("rerun skips", skipped(log), STAGES)
expect("rerun starts nothing", started(log), [])

log = run("--set", "Dispersion/Early phase/Series step=20")
expect("dispersion change: skipped", skipped(log), ["wave", "floor", "dem", "ejecta"])
expect("dispersion change: rerun", started(log), ["dispersion", "photometry", "report"])

log = run("--set", "Dispersion/Early phase/Series step=20", "--from", "ejecta")
expect("--from ejecta: rerun", started(log), ["ejecta", "dispersion", "photometry", "report"])

log = run("--set", "Dispersion/Early phase/Series step=20", "--only", "floor")
expect("--only floor", started(log), ["floor"])
# The floor stage rewrote identical tables: nothing downstream changed but
# the report (the floor's manifest is newer).
log = run("--set", "Dispersion/Early phase/Series step=20")
expect("after --only floor: skipped", skipped(log), ["wave", "floor", "dem", "ejecta", "dispersion", "photometry"])

# The same for the wave stage, whose surface_history.h5 carries the time it
# was written (provenance): the pipeline's content hash leaves that out.
log = run("--set", "Dispersion/Early phase/Series step=20", "--only", "wave")
expect("--only wave", started(log), ["wave"])
log = run("--set", "Dispersion/Early phase/Series step=20")
expect("after --only wave: skipped", skipped(log), ["wave", "floor", "dem", "ejecta", "dispersion", "photometry"])

log = run("--set", "Dispersion/Early phase/Series step=20", "--set", "Coupling/Floor/Taper=0.03")
expect("floor change: wave skipped", skipped(log), ["wave"])
expect("floor change: rerun", started(log), STAGES[1:])

# An interrupted run: a DEM parameter changes, the run is killed after its
# first finished box; the same command resumes without redoing that box.
# The longer flight changes every box's hash and makes each tiny box take
# seconds, so that the kill lands while boxes are still to run (the tiny
# boxes otherwise finish in a blink). (A later run with other grain or
# contact entries remakes a resumed box's packing: coupling.signals.)
args = ["--set", "Dispersion/Early phase/Series step=20", "--set", "Coupling/Floor/Taper=0.03",
        "--set", "Coupling/DEM/Flight time=3"]
p = subprocess.Popen(command(*args), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                     start_new_session=True)
done_before = []
for line in p.stdout:
    m = re.match(r"cocoa: dem (theta_\S+) done", line)
    if m:
        done_before.append(m.group(1))
        kill_all(p)  # mpirun and every rank, dead before the rerun (tests/tools/mpi_kill.py)
        break
if p.poll() is None:
    p.wait()
expect("killed after a finished DEM box", len(done_before), 1)
log = run(*args)
expect("resume: earlier stages skipped", skipped(log)[:2], ["wave", "floor"])
expect("resume: the dem stage was interrupted (not complete)", "dem" in started(log), True)
resumed_skips = re.findall(r"cocoa: dem (theta_\S+) is up to date, skipped", log)
expect("resume: the finished box is skipped", done_before[0] in resumed_skips, True)
redone = re.findall(r"cocoa: dem (theta_\S+) starts", log)
expect("resume: it is not run again", done_before[0] in redone, False)
# Every box of this configuration (the changed taper may change which bins
# are shaken enough) is either skipped as finished or run.
m = re.search(r"^dem: (\d+) boxes \(", log, re.M)
expect("resume: every box is done once", len(redone) + len(resumed_skips), int(m.group(1)) if m else -1)
expect("resume: no box both skipped and run", set(redone) & set(resumed_skips), set())

# Bad input stops before any work, naming the entry.
p = subprocess.run(command("--set", "Coupling/Regolith/Porosity=1.5"), stdout=subprocess.PIPE,
                   stderr=subprocess.STDOUT, text=True)
expect("bad porosity refused", p.returncode != 0 and "Coupling/Regolith/Porosity" in p.stdout, True)
expect("bad porosity: no stage started", started(p.stdout), [])
p = subprocess.run(command("--set", "DEM/Grains/Density=2500"), stdout=subprocess.PIPE,
                   stderr=subprocess.STDOUT, text=True)
expect("DEM density != regolith density refused", p.returncode != 0 and "DEM/Grains/Density" in p.stdout, True)

# The final state for the report test: the file's own parameters, complete.
log = run()
expect("final run completes", "cocoa: finished" in log, True)
if failures:
    sys.exit("FAIL: " + "; ".join(failures))
print("all pipeline checks passed")
