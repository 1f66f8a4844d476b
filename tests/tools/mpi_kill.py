"""kill -9 of an mpirun and of its ranks (tests/coupling/check_faults.py,
tests/dispersion/check_checkpoint.py). Open MPI's mpirun puts each rank in
a process group of its own: a kill of mpirun's group alone leaves the
ranks running until they next write to their output (measured: both ranks
of cocoa-dispersion still ran 0.2 s after such a kill, finished the late
phase and wrote ejecta_population.h5)."""
import os
import signal
import subprocess
import time


def kill_all(p):
    """SIGKILL to the ranks of mpirun @p p (a subprocess.Popen started with
    start_new_session=True) and to its process group; returns when every
    one of them is dead."""
    ranks = [int(r) for r in subprocess.run(["pgrep", "-P", str(p.pid)], stdout=subprocess.PIPE,
                                            text=True).stdout.split()]
    for r in ranks:
        try:
            os.kill(r, signal.SIGKILL)
        except ProcessLookupError:
            pass
    os.killpg(p.pid, signal.SIGKILL)
    p.wait()
    for r in ranks:
        while True:
            try:
                with open(f"/proc/{r}/status") as f:
                    if "zombie" in f.read():
                        break
            except FileNotFoundError:
                break
            time.sleep(0.01)
