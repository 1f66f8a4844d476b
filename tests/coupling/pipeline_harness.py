"""What the pipeline's fault and signal tests share (tests/coupling/
check_faults.py, check_signals.py; doc/cluster.md): the command on a copy of
the tiny pipeline's complete run (the coupling.pipeline fixture), the checks
and their report, and the comparison of a resumed run's results with an
uninterrupted run's, bit for bit:

- HDF5 files: every dataset's type, shape and bytes (so that NaN, which
  != NaN, compares equal to itself, and -0.0 differs from 0.0): datasets,
  not attributes (provenance, wall times);
- CSV files: their text;
- report/summary.json: its values without "provenance" (version, revision,
  the parameters' hash, which covers the output folder, and the UTC time:
  they differ between any two runs in two folders; doc/exchange.md)."""
import glob
import json
import os
import shutil
import subprocess
import sys


BIN = os.environ["COCOA_BIN"]
SRC = os.environ["COCOA_SOURCE"]
MPI = os.environ.get("COCOA_MPIEXEC") or "mpirun"
FIXTURE = os.path.abspath("output/tiny_pipeline")
PRM = os.path.join(SRC, "tests/coupling/prm/tiny_pipeline.prm")
sys.path.insert(0, os.path.join(SRC, "tools"))
from cocoapy import h5_bytes  # noqa: E402


class Checks:
    """Prints each check as it goes; finish() exits non-zero if one failed."""

    def __init__(self, detail_chars=3000):
        self.failures = []
        self.detail_chars = detail_chars

    def expect(self, what, ok, detail=""):
        print(("ok  " if ok else "FAIL") + f" {what}" +
              ("" if ok or not detail else f"\n{detail[-self.detail_chars:]}"), flush=True)
        if not ok:
            self.failures.append(what)
        return ok

    def finish(self, passed):
        if self.failures:
            sys.exit(f"FAIL ({len(self.failures)}): " + "; ".join(self.failures))
        print(passed)


def require_fixture():
    if not os.path.exists(os.path.join(FIXTURE, "report", "summary.json")):
        sys.exit(f"FAIL: no complete tiny pipeline run in {FIXTURE} (run coupling.pipeline first)")


def copy(prefix, name):
    """A fresh copy of the fixture in output/PREFIX_NAME."""
    out = os.path.abspath(f"output/{prefix}_{name}")
    shutil.rmtree(out, ignore_errors=True)
    shutil.copytree(FIXTURE, out)
    return out


def command(out, args, *extra):
    """cocoa on 2 ranks on the tiny pipeline in @p out, with @p args then @p extra."""
    return [MPI, "-np", "2", os.path.join(BIN, "cocoa"), PRM, "--set", "Output directory=" + out,
            *args, *extra]


def run(cmd, **kw):
    """Runs @p cmd to its end: (exit code, output)."""
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, **kw)
    return p.returncode, p.stdout


def same_h5(a, b):
    return os.path.exists(a) and os.path.exists(b) and h5_bytes(a) == h5_bytes(b)


def same_text(a, b):
    if not (os.path.exists(a) and os.path.exists(b)):
        return False
    with open(a) as f1, open(b) as f2:
        return f1.read() == f2.read()


def temporaries(out):
    return glob.glob(os.path.join(out, "**", "*.tmp-*"), recursive=True)


def status(manifest):
    with open(manifest) as f:
        return json.load(f)["status"]


def summary(out):
    """report/summary.json without its provenance."""
    with open(os.path.join(out, "report", "summary.json")) as f:
        s = json.load(f)
    s.pop("provenance", None)
    return s


def boxes(out):
    return sorted(os.path.basename(d) for d in glob.glob(os.path.join(out, "dem", "theta_*")))


def differences(out, ref, h5=(), text=(), with_summary=True):
    """The results of @p out that differ from @p ref's: every DEM box's
    launches.h5 and quantiles.csv (and the list of boxes), the files @p h5
    and @p text (paths under the output folder), report/summary.json."""
    bad = []
    if boxes(out) != boxes(ref):
        bad.append(f"the boxes ({len(boxes(out))} vs {len(boxes(ref))})")
    for b in boxes(ref):
        if not same_h5(os.path.join(out, "dem", b, "launches.h5"),
                       os.path.join(ref, "dem", b, "launches.h5")):
            bad.append(f"dem/{b}/launches.h5")
        if not same_text(os.path.join(out, "dem", b, "quantiles.csv"),
                         os.path.join(ref, "dem", b, "quantiles.csv")):
            bad.append(f"dem/{b}/quantiles.csv")
    bad += [f for f in h5 if not same_h5(os.path.join(out, f), os.path.join(ref, f))]
    bad += [f for f in text if not same_text(os.path.join(out, f), os.path.join(ref, f))]
    if with_summary and summary(out) != summary(ref):
        a, b = summary(out), summary(ref)
        bad.append("report/summary.json (" + ", ".join(
            f"{k}: {a.get(k)} vs {b.get(k)}" for k in sorted(set(a) | set(b))
            if a.get(k) != b.get(k)) + ")")
    return bad
