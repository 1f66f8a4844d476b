#!/usr/bin/env bash
# wave.snapshots_paraview: the nominal case's wave stage (prm/dimorphos.prm,
# its snapshot interval and end time) on a coarse mesh of degree-2 elements,
# elastic (the elastoplastic coarse body flows almost steadily, so its
# snapshots would look alike at every time) and with 4 subdivisions (for a
# probe close to the field), then ParaView's readers on its snapshots
# (check_snapshots_paraview.py).
#   check_snapshots_nominal.sh BIN_DIR NOMINAL_PRM
set -euo pipefail
bin=$1; prm=$2
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
out=$PWD/snapshots_nominal
rm -rf "$out"
"${COCOA_MPIEXEC:-mpirun}" -np 2 "$bin/cocoa" "$prm" --only wave --set "Output directory=$out" \
  --set "Wave/Mesh/Element size=30" --set "Wave/Discretization/Degree=2" \
  --set "Wave/Material/Rheology=elastic" --set "Wave/Output/Snapshot subdivisions=4" \
  > snapshots_nominal.log 2>&1 || { tail -20 snapshots_nominal.log; echo "FAIL: the wave stage failed"; exit 1; }
exec /usr/bin/python3 "$here/check_snapshots_paraview.py" "$out/wave" --min-snapshots 4
