#!/bin/bash
# A study (tools/study.py, prm/studies/*.json) as a job array: task K runs
# the study's K-th run; then one more job writes the tables and figures
# (doc/cluster.md). Submit with one task per run:
#
#   n=$(/usr/bin/python3 -c "import json,sys; print(len(json.load(open(sys.argv[1]))['runs']))" prm/studies/refinement.json)
#   jid=$(sbatch --parsable --array=1-$n tools/slurm/cocoa-study-array.sbatch prm/studies/refinement.json)
#   sbatch --dependency=afterany:$jid tools/slurm/cocoa-study-array.sbatch prm/studies/refinement.json
#
# (the second submission has no array index: it skips the complete runs,
# runs any that are missing and writes the tables). A task that timed out is
# resubmitted the same way: complete runs are skipped. Without SLURM:
# SLURM_ARRAY_TASK_ID=K bash tools/slurm/cocoa-study-array.sbatch STUDY.json.
#
#SBATCH --job-name=cocoa-study
#SBATCH --nodes=1
#SBATCH --ntasks=8
#SBATCH --time=12:00:00
#SBATCH --output=cocoa-study-%A_%a.log
set -u
if [ $# -lt 1 ]; then
  echo "usage: $0 STUDY.json [study.py options...]" >&2
  exit 2
fi
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
PYTHON=${COCOA_PYTHON:-/usr/bin/python3}
study=$1
shift
task=()
if [ -n "${SLURM_ARRAY_TASK_ID:-}" ]; then
  task=(--task "$SLURM_ARRAY_TASK_ID")
fi
np=(${SLURM_NTASKS:+--np "$SLURM_NTASKS"})
exec "$PYTHON" "$here/tools/study.py" "$study" "${np[@]}" "${task[@]}" "$@"
