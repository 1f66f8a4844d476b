#!/bin/bash
# The whole pipeline as one batch job; resubmit the same job after a time-out
# and it resumes (doc/cluster.md). Without SLURM (tests, a workstation) the
# same script runs under bash with COCOA_LAUNCHER="mpirun -np 2".
#
#   sbatch tools/slurm/cocoa-pipeline.sbatch prm/dimorphos.prm [--set ...]
#
#SBATCH --job-name=cocoa
#SBATCH --nodes=2
#SBATCH --ntasks-per-node=4
#SBATCH --cpus-per-task=8
#SBATCH --time=24:00:00
#SBATCH --signal=B:TERM@300
#SBATCH --requeue
#SBATCH --open-mode=append
#SBATCH --output=cocoa-%x-%j.log
#
# --signal=B:TERM@300: SLURM sends SIGTERM to this script 5 minutes before
# the time limit; the trap below passes it to cocoa, whose DEM boxes write
# their checkpoints and stop (exit code 143). --requeue: the job is then put
# back in the queue and resumes where it stopped.
set -u
if [ $# -lt 1 ]; then
  echo "usage: $0 FILE.prm [cocoa options...]" >&2
  exit 2
fi
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
COCOA=${COCOA:-$here/build/bin/cocoa}
LAUNCHER=${COCOA_LAUNCHER:-srun}
# One DEM box per task; its threads from the task's CPUs (the dem stage reads
# OMP_NUM_THREADS, then SLURM_CPUS_PER_TASK).
export OMP_NUM_THREADS=${OMP_NUM_THREADS:-${SLURM_CPUS_PER_TASK:-1}}
# mpirun kills the ranks 1 s after it forwards a SIGTERM unless told to wait.
export OMPI_MCA_odls_base_sigkill_timeout=${OMPI_MCA_odls_base_sigkill_timeout:-120}

$LAUNCHER "$COCOA" "$@" &
pid=$!
signalled=0
trap 'signalled=1; echo "cocoa-pipeline.sbatch: SIGTERM, passed to cocoa (pid $pid)"; kill -TERM $pid' TERM INT
wait $pid
rc=$?
# A trapped signal ends the first wait early: wait for cocoa's own exit.
while kill -0 $pid 2>/dev/null; do
  wait $pid
  rc=$?
done
echo "cocoa-pipeline.sbatch: cocoa exited with code $rc"
# cocoa's ranks exit with 143 (SIGTERM) or 130 (SIGINT); srun passes that
# on, mpirun (Open MPI 4.1) exits with 1 when it was signalled itself.
if [ $signalled -eq 1 ] && [ $rc -ne 0 ]; then
  rc=143
fi
if [ $rc -eq 143 ] || [ $rc -eq 130 ]; then
  if [ -n "${SLURM_JOB_ID:-}" ]; then
    echo "cocoa-pipeline.sbatch: interrupted; requeueing job $SLURM_JOB_ID to resume"
    scontrol requeue "$SLURM_JOB_ID"
  else
    echo "cocoa-pipeline.sbatch: interrupted; run the same command again to resume"
  fi
fi
exit $rc
