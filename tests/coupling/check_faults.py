#!/usr/bin/python3
"""Fault tests (ctest -L long: coupling.faults; doc/cluster.md), on copies of
the tiny pipeline's complete run (the coupling.pipeline fixture):

1. kill -9 of every process at a random moment (seeds 1..N) of a run with
   longer DEM boxes and periodic checkpoints, then the same command:
   every box's launches.h5 and quantiles.csv, ejecta.h5, states.h5,
   heights.csv, lightcurve.csv and summary.json equal those of the
   uninterrupted run bit for bit (HDF5 datasets byte for byte, not
   attributes; CSV text; summary.json without its provenance:
   tests/coupling/pipeline_harness.py); and kill -9 at a random moment
   (seeds 1..M) of a 120 s wave stage with a checkpoint every simulated
   second, then the same command: its surface_history.h5, cross_section.h5
   and CSV files equal an uninterrupted wave's bit for bit; and kill -9 at a
   random moment (seeds 1..K) inside a dispersion stage made to last seconds
   (40,000 macro-particles instead of 200) with a checkpoint every 0.5 s of
   wall time, then the same command: the stage was running at the kill (its
   manifest says so), the rerun runs it again, from its checkpoint if one
   was written (at least one seed must resume from one), removes the
   temporaries a killed process left (one is planted), and states.h5,
   heights.csv, lightcurve.csv and summary.json equal those of the
   uninterrupted run bit for bit; SIGTERM to every rank in the middle of
   that stage: exit code 143, the message names the checkpoint written at
   the signal, interrupted.json names the dispersion stage, no states.h5 (no
   partial result) and no temporary, its manifest running; the same command
   then resumes from that checkpoint and equals the uninterrupted run;
2. every exchange file a stage recorded, truncated at a random offset and
   with 200 bytes flipped at a random offset: the stage that reads it stops
   with exit code 2 and a message naming the file (never a crash: no exit
   code 4 and no signal);
3. a full disk (a file-size limit, RLIMIT_FSIZE, in each rank, with SIGXFSZ
   ignored so that writes fail with EFBIG): the dispersion stage stops with
   a clear error, exit code 3, and leaves no states.h5 and no temporary.

COCOA_FAULT_PARTS (default "pipeline,wave,dispersion,damage,disk") runs only
the parts it names."""
import glob
import json
import os
import random
import re
import shutil
import socket
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import pipeline_harness as h  # noqa: E402

sys.path.insert(0, os.path.join(h.SRC, "tests", "tools"))
from mpi_kill import kill_all, term_ranks, wait_dead  # noqa: E402

SEEDS = int(os.environ.get("COCOA_FAULT_SEEDS", "10"))
WAVE_SEEDS = int(os.environ.get("COCOA_FAULT_WAVE_SEEDS", "5"))
DISPERSION_SEEDS = int(os.environ.get("COCOA_FAULT_DISPERSION_SEEDS", "5"))
PARTS = os.environ.get("COCOA_FAULT_PARTS", "pipeline,wave,dispersion,damage,disk").split(",")
ARGS = ["--set", "Coupling/DEM/Flight time=2", "--set", "DEM/Checkpoint/Interval=0.05",
        "--set", "DEM/Checkpoint/At signal=false", "--set", "Pipeline/Make figures=false"]
checks = h.Checks()
expect = checks.expect


def command(out, *extra):
    return h.command(out, ARGS, *extra)


def copy(name):
    return h.copy("faults", name)


def run(out, *extra, **kw):
    return h.run(command(out, *extra), **kw)


def run_fixture(out, *extra, **kw):
    """The command of the fixture itself (the tiny pipeline's own parameters,
    no ARGS): every stage of a copy of it is complete and up to date, so
    that --only STAGE reads the earlier stages' files. (With ARGS, whose
    longer boxes change the dem stage's identity, --only ejecta and later
    stopped at 'the earlier stage dem is not complete and up to date' before
    reading any file: the damage checks of the dem, ejecta and later files,
    and the full-disk check, could not pass.)"""
    return h.run(h.command(out, ["--set", "Pipeline/Make figures=false"], *extra), **kw)


def resumed_boxes(out):
    """The DEM boxes whose log says they resumed from a checkpoint."""
    found = []
    for log in glob.glob(os.path.join(out, "dem", "theta_*", "dem.log")):
        with open(log, errors="replace") as f:
            if "dem: resuming from" in f.read():
                found.append(os.path.basename(os.path.dirname(log)))
    return sorted(found)


def differences(out, ref):
    return h.differences(out, ref, h5=["ejecta/ejecta.h5", "dispersion/states.h5"],
                         text=["dispersion/heights.csv", "photometry/lightcurve.csv"])


h.require_fixture()

# 1. kill -9 at random moments, then resume.
if "pipeline" in PARTS:
    ref = copy("reference")
    t0 = time.time()
    rc, log = run(ref)
    length = time.time() - t0
    expect("the uninterrupted run completes", rc == 0, log)
    print(f"     uninterrupted run: {length:.1f} s")
    n_pipeline_resumed = 0
    for seed in range(1, SEEDS + 1):
        out = copy("kill")
        at = random.Random(seed).uniform(0.1, 0.9) * length
        p = subprocess.Popen(command(out), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                             start_new_session=True)
        time.sleep(at)
        # mpirun, its ranks and what they started, all dead before the rerun
        # (tests/tools/mpi_kill.py: a kill of mpirun's group left the ranks running).
        n_killed = kill_all(p)
        before = resumed_boxes(out)
        rc, log = run(out)
        bad = differences(out, ref) if rc == 0 else ["(resume failed)"]
        boxes = sorted(set(resumed_boxes(out)) - set(before))
        n_pipeline_resumed += bool(boxes)
        where = (f"DEM boxes resumed from a checkpoint: {', '.join(boxes)}" if boxes else
                 "no box resumed from a checkpoint")
        expect(f"seed {seed}: kill -9 of {n_killed} processes at {at:.1f} s ({where}), resumed: "
               "equal to the uninterrupted run", not bad, ", ".join(bad) + "\n" + log)
    print(f"     pipeline: {n_pipeline_resumed} of {SEEDS} kills resumed a DEM box from its "
          "checkpoint")

# 1b. kill -9 at random moments of a longer wave stage (the tiny one steps
# in 0.05 s, so that the kills above never land in it), with a periodic
# checkpoint every simulated second, then the same command: the wave's
# results equal an uninterrupted wave's bit for bit.
if "wave" in PARTS:
    WAVE = ["--only", "wave", "--set", "Wave/Time stepping/End time=120",
            "--set", "Wave/Checkpoint/Interval=1"]
    wave_ref = copy("wave_reference")
    t0 = time.time()
    rc, log = run(wave_ref, *WAVE)
    wave_length = time.time() - t0
    expect("the uninterrupted wave completes", rc == 0, log)
    print(f"     uninterrupted wave: {wave_length:.1f} s")
    n_resumed = 0
    for seed in range(1, WAVE_SEEDS + 1):
        out = copy("wave_kill")
        at = random.Random(100 + seed).uniform(0.1, 0.9) * wave_length
        p = subprocess.Popen(command(out, *WAVE), stdout=subprocess.DEVNULL,
                             stderr=subprocess.DEVNULL, start_new_session=True)
        time.sleep(at)
        n_killed = kill_all(p)
        # Where the kill came: a kill after the stage completed (under load
        # the run's length varies) leaves a complete manifest, and --only
        # wave then runs it again from the start.
        done = h.status(os.path.join(out, "wave", "wave.run.json")) == "complete"
        rc, log = run(out, *WAVE)
        resumed = re.search(r"resuming from \S+ at step (\d+)", log)
        bad = [] if rc == 0 else ["(the rerun failed)"]
        if rc == 0:
            bad += [n for n in ["surface_history.h5", "cross_section.h5"]
                    if not h.same_h5(os.path.join(out, "wave", n), os.path.join(wave_ref, "wave", n))]
            bad += [n for n in ["energy.csv", "surface_summary.csv", "theta_bins.csv"]
                    if not h.same_text(os.path.join(out, "wave", n),
                                       os.path.join(wave_ref, "wave", n))]
        how = (f"resumed at step {resumed.group(1)}" if resumed else
               "after the stage had completed, run again" if done else
               "started again (no checkpoint yet)")
        expect(f"wave seed {seed}: kill -9 of {n_killed} processes at {at:.1f} s, {how}: equal to "
               "the uninterrupted wave",
               not bad, ", ".join(bad) + "\n" + log)
        n_resumed += bool(resumed)
    # Kills before the first checkpoint or after the stage completed test no
    # resume: at least one seed must have resumed from a checkpoint.
    expect(f"wave: {n_resumed} of {WAVE_SEEDS} kills resumed from a checkpoint (at least 1)",
           n_resumed >= 1)

# 1c. kill -9 and SIGTERM aimed inside the dispersion stage (the tiny one
# takes 0.03 s, so that the kills above never land in it): 40,000
# macro-particles instead of 200 make it last seconds (4.5 s here). On a copy
# of the fixture with the fixture's own parameters but these, so that the
# ejecta, dispersion, photometry and report stages run again. The kill comes
# at a random fraction (0.05-0.95) of the uninterrupted stage's wall time
# after the pipeline says it starts; the manifest then says whether the kill
# came while the stage ran. A checkpoint every 0.5 s of wall time (not part
# of the stage's identity: the fixture's dispersion is not up to date only
# because of the macro-particles).
DISPERSION = ["--set", "Coupling/Ejecta/Number of macro-particles=40000",
              "--set", "Dispersion/Checkpoint/Interval=0.5"]
RESUMED = re.compile(r"dispersion: resuming the late phase from \S+: (\d+) of (\d+) particles done")
DISPERSION_FILES = dict(h5=["ejecta/ejecta.h5", "dispersion/states.h5"],
                        text=["dispersion/heights.csv", "photometry/lightcurve.csv"])


def started(out, name):
    """The fixture's command with DISPERSION in @p out, started, its output
    going to out/NAME.log: (process, log path)."""
    path = os.path.join(out, name + ".log")
    with open(path, "w") as f:
        p = subprocess.Popen(h.command(out, ["--set", "Pipeline/Make figures=false"], *DISPERSION),
                             stdout=f, stderr=subprocess.STDOUT, start_new_session=True)
    return p, path


def when_dispersion_starts(p, path, timeout=120):
    """Waits for the line saying that the dispersion stage starts; False if
    the run ended or the time ran out before it."""
    t0 = time.time()
    while time.time() - t0 < timeout and p.poll() is None:
        with open(path) as f:
            if "cocoa: stage dispersion starts" in f.read():
                return True
        time.sleep(0.01)
    return False


def dead_pid():
    """A process id no process has (for a planted stale temporary)."""
    with open("/proc/sys/kernel/pid_max") as f:
        pid = int(f.read()) - 1
    while pid > 1:
        try:
            os.kill(pid, 0)
        except ProcessLookupError:
            return pid
        except PermissionError:
            pass
        pid -= 1
    return None


def stage_seconds(out, stage):
    with open(os.path.join(out, "pipeline_timing.csv")) as f:
        return {r.split(",")[0]: float(r.split(",")[1]) for r in f.read().split()[1:]}[stage]


if "dispersion" in PARTS:
    disp_ref = copy("dispersion_reference")
    rc, log = run_fixture(disp_ref, *DISPERSION)
    expect("the uninterrupted run with a long dispersion completes", rc == 0, log)
    stage_length = stage_seconds(disp_ref, "dispersion")
    expect(f"its dispersion stage lasts seconds ({stage_length:.1f} s)", stage_length > 2)
    with open(os.path.join(disp_ref, "dispersion", "dispersion_summary.json")) as f:
        n = json.load(f)["n_particles"]
    print(f"     uninterrupted dispersion: {n:.0f} macro-particles in {stage_length:.1f} s")
    n_resumed = 0
    for seed in range(1, DISPERSION_SEEDS + 1):
        out = copy("dispersion_kill")
        frac = random.Random(200 + seed).uniform(0.05, 0.95)
        p, path = started(out, "killed")
        ok = when_dispersion_starts(p, path)
        time.sleep(frac * stage_length)
        kill_all(p)
        manifest = os.path.join(out, "dispersion", "dispersion.run.json")
        running = ok and os.path.exists(manifest) and h.status(manifest) == "running"
        written = [f for f in ("states.h5", "dispersion_summary.json")
                   if os.path.exists(os.path.join(out, "dispersion", f))]
        left = h.temporaries(out)
        # A temporary a killed process left behind (NAME.tmp-PID of a pid no
        # process has): the rerun must remove it with its own.
        # Both namings (NAME.tmp-PID of earlier runs, NAME.tmp-HOST-PID), and
        # one of another host, which must be kept (on a shared file system
        # that host's process may still be writing it).
        pid = dead_pid()
        for name in (f"states.h5.tmp-{pid}", f"states.h5.tmp-{socket.gethostname()}-{pid}",
                     f"states.h5.tmp-another-node-{pid}"):
            with open(os.path.join(out, "dispersion", name), "wb") as f:
                f.write(b"partial")
        rc, log = run_fixture(out, *DISPERSION)
        other = os.path.join(out, "dispersion", f"states.h5.tmp-another-node-{pid}")
        expect(f"dispersion seed {seed}: another host's temporary kept", os.path.exists(other))
        if os.path.exists(other):
            os.remove(other)
        bad = h.differences(out, disp_ref, **DISPERSION_FILES) if rc == 0 else ["(the rerun failed)"]
        resumed = RESUMED.search(log)
        n_resumed += bool(resumed)
        what = (f"dispersion seed {seed}: kill -9 at {frac:.2f} of the stage "
                f"({frac * stage_length:.1f} s in; already written: {written or 'nothing'}; "
                f"temporaries left: {len(left)}; "
                + (f"resumed from {resumed.group(1)} of {resumed.group(2)} particles)" if resumed
                   else "started again: no checkpoint yet)"))
        expect(f"{what}: the stage was running at the kill", running)
        expect(f"{what}: the rerun equals the uninterrupted run", not bad,
               ", ".join(bad) + "\n" + log)
        expect(f"{what}: no temporary left after the rerun (the planted one removed)",
               h.temporaries(out) == [], str(h.temporaries(out)))
        expect(f"{what}: no checkpoint left after the rerun",
               not os.path.exists(os.path.join(out, "dispersion", "dispersion_checkpoint.h5")))
    # Kills before the first checkpoint test no resume: at least one must.
    expect(f"dispersion: {n_resumed} of {DISPERSION_SEEDS} kills resumed from a checkpoint "
           "(at least 1)", n_resumed >= 1)

    # SIGTERM to every rank in the middle of the stage: a checkpoint at the
    # signal, then the stage stops; nothing under a result's name.
    out = copy("dispersion_sigterm")
    p, path = started(out, "sigterm")
    ok = when_dispersion_starts(p, path)
    time.sleep(0.5 * stage_length)
    signalled = term_ranks(p)
    rc = p.wait(timeout=120)
    wait_dead(signalled)
    with open(path) as f:
        log = f.read()
    rec = os.path.join(out, "interrupted.json")
    record = json.load(open(rec)) if os.path.exists(rec) else {}
    expect("SIGTERM in the dispersion stage: exit code 143", ok and rc == 143, log)
    stop = re.search(r"cocoa: interrupted: interrupted by signal 15 \(SIGTERM\): the dispersion "
                     r"stage stopped in its late phase after (\d+) of (\d+) particles; checkpoint "
                     r"written to (\S+): rerun the same command", log)
    checkpoint = os.path.join(out, "dispersion", "dispersion_checkpoint.h5")
    expect("SIGTERM in the dispersion stage: the message names the stage, the particles done and "
           "the checkpoint written at the signal",
           stop is not None and stop.group(3) == checkpoint and os.path.exists(checkpoint), log)
    expect("SIGTERM in the dispersion stage: interrupted.json names the stage and the signal",
           record.get("stage") == "dispersion" and record.get("signal") == 15, str(record))
    left = sorted(os.listdir(os.path.join(out, "dispersion")))
    expect("SIGTERM in the dispersion stage: no result (states.h5, heights.csv, "
           "dispersion_summary.json) and no temporary",
           not any(f in left for f in ("states.h5", "heights.csv", "dispersion_summary.json"))
           and h.temporaries(out) == [], str(left))
    expect("SIGTERM in the dispersion stage: its manifest says running",
           h.status(os.path.join(out, "dispersion", "dispersion.run.json")) == "running")
    rc, log = run_fixture(out, *DISPERSION)
    expect("SIGTERM in the dispersion stage: the same command completes and says the last "
           "run was interrupted", rc == 0 and "cocoa: the last run was interrupted" in log, log)
    resumed = RESUMED.search(log)
    expect("SIGTERM in the dispersion stage: the rerun resumes from the checkpoint of the signal "
           f"({resumed.group(1) if resumed else None} of {n:.0f} particles)",
           resumed is not None and stop is not None and resumed.groups() == stop.groups()[:2], log)
    bad = h.differences(out, disp_ref, **DISPERSION_FILES) if rc == 0 else ["(the rerun failed)"]
    expect("SIGTERM in the dispersion stage: the rerun equals the uninterrupted run", not bad,
           ", ".join(bad))
    expect("SIGTERM in the dispersion stage: interrupted.json and the checkpoint removed once "
           "complete", not os.path.exists(rec) and not os.path.exists(checkpoint))

# 2. Truncated and flipped exchange files: the stage reading each stops.
if "damage" in PARTS:
    readers = {"wave": "floor", "floor": "dem", "dem": "ejecta", "ejecta": "dispersion",
               "dispersion": "photometry", "photometry": "report"}
    base = copy("damage")
    files = []
    for stage, reader in readers.items():
        for m in [os.path.join(base, stage, f"{stage}.run.json")] + \
                 (glob.glob(os.path.join(base, "dem", "theta_*", "dem.run.json")) if stage == "dem" else []):
            with open(m) as f:
                for name in json.load(f).get("checksums", {}):
                    files.append((reader, os.path.relpath(os.path.join(os.path.dirname(m), name), base)))
    # The files a later stage reads (the others, e.g. logs and figures, no stage reads).
    read = re.compile(r"(surface_history\.h5|floor_bins\.csv|theta_\d+\.\d\.csv|launches\.h5|"
                      r"final_state\.h5|ejecta\.h5|ejecta_summary\.json|states\.h5|heights\.csv|"
                      r"optical_depth\.csv|lightcurve\.csv|line_of_sight\.csv)$")
    files = [(r, f) for r, f in files if read.search(f)]
    # ejecta_summary.json is read by the photometry (the population's share of
    # the brightening), not by the dispersion.
    files = [("photometry" if f.endswith("ejecta_summary.json") else r, f) for r, f in files]
    print(f"     {len(files)} exchange files to damage")
    rng = random.Random(20)
    for reader, rel in files:
        path = os.path.join(base, rel)
        with open(path, "rb") as f:
            good = f.read()
        for how in ("truncated", "flipped"):
            data = bytearray(good)
            at = rng.randrange(1, max(2, len(good) - 1))
            if how == "truncated":
                data = data[:at]
            else:
                at = min(at, max(0, len(data) - 200))
                for i in range(at, min(len(data), at + 200)):
                    data[i] ^= 0x5A
            with open(path, "wb") as f:
                f.write(data)
            rc, log = run_fixture(base, "--only", reader)
            name = os.path.basename(rel)
            expect(f"{rel} {how} at {at}: --only {reader} stops with exit code 2 naming it",
                   rc == 2 and name in log and "internal error" not in log, log)
        with open(path, "wb") as f:
            f.write(good)
    rc, log = run_fixture(base, "--only", "report")
    expect("control: the restored files pass", rc == 0, log)

# 3. A full disk: writes beyond 64 KiB fail. The limit is set in each rank
# only (a wrapper that sets it and execs cocoa), not in mpirun, whose PMIx
# store then cannot be created; shared-memory transport off, whose segments
# the ranks could not create either (both measured: MPI_Init failed).
if "disk" in PARTS:
    out = copy("full")
    shutil.rmtree(os.path.join(out, "dispersion"))
    LIMIT = ("import os, resource, signal, sys; signal.signal(signal.SIGXFSZ, signal.SIG_IGN); "
             "resource.setrlimit(resource.RLIMIT_FSIZE, (64 * 1024, 64 * 1024)); "
             "os.execv(sys.argv[1], sys.argv[1:])")
    rc, log = h.run([h.MPI, "--mca", "btl", "self,tcp", "-np", "2", sys.executable, "-c", LIMIT,
                     os.path.join(h.BIN, "cocoa"), h.PRM, "--set", "Output directory=" + out,
                     "--set", "Pipeline/Make figures=false", "--only", "dispersion"])
    expect("full disk: exit code 3 (a failed run, not a crash)", rc == 3, log)
    expect("full disk: the message names a file it could not write",
           re.search(r"(disk full|HDF5 error|Cannot write|failed)", log) is not None, log)
    left = os.listdir(os.path.join(out, "dispersion")) if os.path.isdir(os.path.join(out, "dispersion")) else []
    expect("full disk: no states.h5 and no temporary", "states.h5" not in left and
           not any(".tmp-" in f for f in left), str(left))
    with open(os.path.join(out, "dispersion", "dispersion.run.json")) as f:
        expect("full disk: the stage is not complete", json.load(f)["status"] == "running")

checks.finish("all fault checks passed")
