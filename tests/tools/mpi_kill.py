"""kill -9 and SIGTERM of an mpirun run as a batch system (or a crash) would
deliver them: to every process of the run, not to mpirun's process group
alone. The one place the tests kill an MPI run (tests/coupling/check_faults.py,
check_signals.py, check_pipeline.py, tests/wave/check_checkpoint.py,
tests/dispersion/check_checkpoint.py); each run must be started with
start_new_session=True.

Open MPI 4.1 (measured with 4.1.4, two python ranks under mpirun):
- mpirun puts each rank in a process group of its own, so os.killpg of
  mpirun's group kills mpirun alone: both ranks were still alive 0.5 s after
  it (and cocoa-dispersion's ranks, measured before, finished the late
  phase and wrote ejecta_population.h5 after such a "kill -9");
- SIGTERM to mpirun is forwarded: every rank gets SIGTERM at once, but
  mpirun then kills them with SIGKILL about 2 s later (ranks whose handler
  took 5 s never finished it) and exits with 1. A batch system's SIGTERM
  (SLURM at a time limit signals every process of the job) is therefore
  term_ranks(): SIGTERM to every rank, mpirun left to exit with their code."""
import os
import signal
import subprocess
import time


def descendants(pid):
    """Every process below @p pid (children first, then theirs)."""
    out, todo = [], [pid]
    while todo:
        kids = [int(k) for k in subprocess.run(["pgrep", "-P", str(todo.pop())],
                                               stdout=subprocess.PIPE, text=True).stdout.split()]
        out += kids
        todo += kids
    return out


def _start_time(pid):
    """(pid's start time, whether it is a zombie), or None if it is gone:
    a pid that a new process took is not the one killed."""
    try:
        with open(f"/proc/{pid}/stat") as f:
            fields = f.read().rsplit(")", 1)[1].split()
        return int(fields[19]), fields[0] == "Z"
    except (FileNotFoundError, ProcessLookupError, IndexError):
        return None


def ranks(p):
    """The processes mpirun @p p started (its children): [(pid, start time)]."""
    kids = [int(k) for k in subprocess.run(["pgrep", "-P", str(p.pid)], stdout=subprocess.PIPE,
                                           text=True).stdout.split()]
    return [(k, s[0]) for k, s in ((k, _start_time(k)) for k in kids) if s is not None]


def alive(procs):
    """The processes of @p procs ([(pid, start time)]) not yet gone: running,
    or dead but not yet reaped (a zombie; not a new process under a reused
    pid). A zombie counts: kill(pid, 0) succeeds on it, so a rerun's
    OutputDirectory takes its temporaries for a live process's and keeps
    them (measured: a killed rank's partial snapshot_0002.0.vtu.tmp-HOST-PID
    left in snapshots/ after the rerun). Here the killed ranks' parent,
    mpirun, is killed too, and pid 1 reaped the orphans about 1.2 s later."""
    out = []
    for pid, start in procs:
        s = _start_time(pid)
        if s is not None and s[0] == start:
            out.append(pid)
    return out


def wait_dead(procs, timeout=30.0):
    """Waits until every process of @p procs is gone (reaped); raises
    RuntimeError naming the ones left after @p timeout seconds (a rerun
    would race them, or keep their temporaries)."""
    t0 = time.time()
    while alive(procs):
        if time.time() - t0 > timeout:
            raise RuntimeError(f"still alive {timeout:.0f} s after the kill: pids {alive(procs)}")
        time.sleep(0.01)


def kill_all(p):
    """kill -9 of mpirun @p p and of every process below it (its ranks, and
    any process they started); returns the number of processes killed once
    every one of them is dead (RuntimeError if one is not within 30 s).
    mpirun is stopped first (SIGSTOP), so that it starts no rank after the
    list is taken and cannot react to its ranks' death."""
    try:
        os.kill(p.pid, signal.SIGSTOP)
    except ProcessLookupError:
        pass
    procs = [(d, s[0]) for d, s in ((d, _start_time(d)) for d in descendants(p.pid))
             if s is not None]
    for pid, _ in procs:
        try:
            os.kill(pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
    try:
        os.killpg(p.pid, signal.SIGKILL)
    except ProcessLookupError:
        pass
    p.wait()
    wait_dead(procs)
    return len(procs) + 1


def kill_after_first_checkpoint(cmd, folder, poll=0.01, timeout=300.0):
    """Starts @p cmd (a run writing into @p folder), kill_all() once
    folder/checkpoint.h5 exists (or after @p timeout seconds); returns
    whether the run was killed before it finished (no final_state.h5): if
    not, a restart test proves nothing."""
    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, start_new_session=True)
    deadline = time.time() + timeout
    while not os.path.exists(os.path.join(folder, "checkpoint.h5")) and time.time() < deadline:
        time.sleep(poll)
    kill_all(p)
    return not os.path.exists(os.path.join(folder, "final_state.h5"))


def term_ranks(p, sig=signal.SIGTERM):
    """@p sig (SIGTERM: a batch system's warning) to every rank of mpirun @p
    p, as SLURM sends it at a time limit, not to mpirun (which would forward
    it and kill the ranks 2 s later: see above); returns the ranks signalled
    ([(pid, start time)]) for wait_dead() once mpirun has exited."""
    procs = ranks(p)
    for pid, _ in procs:
        try:
            os.kill(pid, sig)
        except ProcessLookupError:
            pass
    return procs
