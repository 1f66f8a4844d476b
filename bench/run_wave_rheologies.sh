#!/usr/bin/env bash
# The nominal wave case (prm/wave/dimorphos.prm, 3 s) in each rheology, for
# doc/wave.md "Rheology of the nominal case": $RHEOLOGY_OUT/<name>/ (default
# results/wave/rheology/), each with <name>.log beside it; the runs are niced
# (nice -n ${RHEOLOGY_NICE:-10}: the machine is shared).
#   [RHEOLOGY_OUT=DIR] bench/run_wave_rheologies.sh [BUILD_DIR] [NAMES...]
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${1:-$here/build}
shift || true
flags=(--oversubscribe)
[[ $(id -u) -eq 0 ]] && flags+=(--allow-run-as-root)
# Every run states its rheology and attenuation: prm/wave/dimorphos.prm itself
# is the nominal (elastoplastic + Q = 10), so "elastic" must switch both off.
el="Wave/Material/Rheology=elastic|Wave/Attenuation/Model=none"
ep="Wave/Material/Rheology=elastoplastic|Wave/Attenuation/Model=none"
q="Wave/Attenuation/Model=constant Q"
contact="Wave/Source/Model=projectile contact"
declare -A sets=(
  [elastic_traction]="$el|Wave/Source/Model=prescribed traction"
  [elastic]="$el|$contact"
  [constant_q]="$el|$contact|$q|Wave/Attenuation/Qp=10|Wave/Attenuation/Qs=10"
  [elastoplastic]="$ep|$contact"
  [elastoplastic_q]="$ep|$contact|$q|Wave/Attenuation/Qp=10|Wave/Attenuation/Qs=10"
  [elastoplastic_q5]="$ep|$contact|$q|Wave/Attenuation/Qp=5|Wave/Attenuation/Qs=5"
)
names=("$@")
((${#names[@]})) || names=(elastic_traction elastic constant_q elastoplastic elastoplastic_q)
cd "$here"
out=${RHEOLOGY_OUT:-results/wave/rheology}
mkdir -p "$out"
for n in "${names[@]}"; do
  [[ -v "sets[$n]" ]] || { echo "run_wave_rheologies.sh: unknown run '$n' (known: ${!sets[*]})" >&2; exit 2; }
  args=(--overwrite --set "Output directory=$out/$n" --set "Wave/Output/Snapshot interval=0"
        --set "Wave/Mesh/Cache directory=$out/mesh_cache")
  IFS='|' read -ra kv <<< "${sets[$n]}"
  for s in "${kv[@]}"; do args+=(--set "$s"); done
  echo "== $n: ${sets[$n]}"
  /usr/bin/time -f "$n: %e s wall" nice -n "${RHEOLOGY_NICE:-10}" mpirun "${flags[@]}" -np 2 \
    "$build/bin/cocoa-wave" prm/wave/dimorphos.prm "${args[@]}" > "$out/$n.log" 2>&1 || { tail -20 "$out/$n.log"; exit 1; }
  grep -E "energy budget|projectile leaves|elastoplastic|prestress:|wall" "$out/$n.log" || true
done
