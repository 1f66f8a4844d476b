#!/bin/bash
# Weak probes of the small aggregate prm/dem/aggregate_probe.prm (issue 17,
# doc/cross_validation.md "Small-strain properties"): one packing, its calm
# twin (the projectile kept 10 km away) and probes of relative impulse 1, 0.1
# and 0.01 (the projectile's speed scaled; k_n from the target P speed, so the
# packing does not depend on the projectile), then the analysis.
#   bench/run_aggregate_probe.sh [OUT=results/dem/probe] [--set ...]...
# A few minutes on 2 cores; run it with nice (it is a long run, not under the
# build lock).
set -e
OUT=${1:-results/dem/probe}; shift || true
BIN=${COCOA_BIN:-build/bin}
PRM=prm/dem/aggregate_probe.prm
EXTRA=("$@")
mkdir -p "$OUT"
"$BIN/cocoa-dem" $PRM "${EXTRA[@]}" --set "Output directory=$OUT/pack" \
  --set "DEM/Packing/Stop after packing=true" --overwrite > "$OUT/pack.log"
PACK=(--set "DEM/Packing/File=$OUT/pack/packing.h5")
"$BIN/cocoa-dem" $PRM "${EXTRA[@]}" "${PACK[@]}" --set "Output directory=$OUT/calm" \
  --set "DEM/Aggregate/Projectile/Initial gap=1e4" --overwrite > "$OUT/calm.log"
for s in 1 0.1 0.01; do
  V=$(/usr/bin/python3 -c "print(6600 * $s)")
  "$BIN/cocoa-dem" $PRM "${EXTRA[@]}" "${PACK[@]}" --set "Output directory=$OUT/i$s" \
    --set "System/Projectile/Spacecraft speed=$V" --overwrite > "$OUT/i$s.log"
done
/usr/bin/python3 tools/aggregate_probe.py "$OUT/i1" --calm "$OUT/calm" --out "$OUT/probe.json"
/usr/bin/python3 tools/aggregate_probe.py --linearity "$OUT/i1=1" "$OUT/i0.1=0.1" "$OUT/i0.01=0.01" \
  --calm "$OUT/calm" --out "$OUT/linearity.json"
