#!/usr/bin/env bash
# xdmf.paraview: a tiny DEM aggregate's receivers (surface_history.h5 and
# its .xmf), then ParaView's readers on its XDMF and on the tiny pipeline's
# (wave surface history, dust states).
#   check_xdmf_aggregate.sh BIN_DIR TINY_AGGREGATE_PRM TINY_PIPELINE_DIR
set -euo pipefail
bin=$1; prm=$2; pipeline=$3
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
out=$PWD/xdmf_aggregate
"$bin/cocoa-dem" "$prm" --overwrite --set "Output directory=$out" \
  > xdmf_aggregate.log
for f in "$out/surface_history.xmf" "$pipeline/wave/surface_history.xmf" \
         "$pipeline/dispersion/states_early.xmf" "$pipeline/dispersion/states_late.xmf"; do
  [ -f "$f" ] || { echo "FAIL no $f"; exit 1; }
done
exec /usr/bin/python3 "$here/check_xdmf_paraview.py" "$out/surface_history.xmf" \
  "$pipeline/wave/surface_history.xmf" "$pipeline/dispersion/states_early.xmf" \
  "$pipeline/dispersion/states_late.xmf"
