#!/usr/bin/env bash
# The production wave run against its kernel (issue 16, item 6): the nominal
# case (prm/wave/dimorphos.prm, receivers, energy budget, projectile contact)
# for its first END seconds without snapshots, elastic and elastoplastic +
# constant Q, on 1 and 2 MPI ranks. Each run's wave_summary.json splits the
# time loop's wall time into its parts (loop_wall_time_s: "kernel" is the
# operator's leapfrog step as cocoa-bench-wave times it; kernel_alone_s its
# total, the largest over the ranks). This prints, per run, the loop's and
# the kernel's rate and what the loop costs beyond the kernel, and writes
# bench/results/wave_production.csv. With BASE_BUILD set
# (another build, e.g. of the base commit), each case also runs with that
# build's cocoa-wave right after, side by side, and the CSV gets its loop time
# (it may not split the loop into parts); BASE_PRM=FILE gives that build its
# own case file (default: this tree's prm/wave/dimorphos.prm; an older build
# may not know all of its entries).
#   [BASE_BUILD=DIR [BASE_PRM=FILE]] bench/run_wave_production.sh [BUILD_DIR] [END_S]
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${1:-$here/build}
end=${2:-0.4}
out=$here/bench/results
mkdir -p "$out"
flags=(--oversubscribe)
[[ $(id -u) -eq 0 ]] && flags+=(--allow-run-as-root)
csv=$out/wave_production.csv
# run_case BUILD DIR [PRM]: the case of $np and $rheology into DIR
run_case() {
  mpirun "${flags[@]}" -np $np "$1/bin/cocoa-wave" "${3:-$here/prm/wave/dimorphos.prm}" \
    --overwrite --set "Output directory=$2" --set "Wave/Time stepping/End time=$end" \
    --set "Wave/Output/Snapshot interval=0" --set "Wave/Material/Rheology=$rheology" \
    --set "Wave/Attenuation/Model=$att" > "$2.log" 2>&1 ||
    { echo "cocoa-wave failed: see $2.log" >&2; exit 1; }
}
echo "ranks,rheology,loop_s,kernel_s,beyond_kernel_percent,loop_Mdof_per_s,kernel_Mdof_per_s,parts,base_loop_s,base_beyond_kernel_percent" > "$csv"
for np in 1 2; do
  for rheology in elastic elastoplastic; do
    if [[ $rheology == elastic ]]; then att=none; else att="constant Q"; fi
    dir=$out/wave_production/np$np-$rheology
    mkdir -p "$out/wave_production"
    run_case "$build" "$dir"
    base_loop=""
    if [[ -n ${BASE_BUILD:-} ]]; then
      run_case "$BASE_BUILD" "$dir-base" "${BASE_PRM:-}"
      # its loop, and how far beyond its kernel (if it times the kernel)
      base_loop=$(/usr/bin/python3 -c "import json,sys; s=json.load(open(sys.argv[1])); k=s.get('kernel_alone_s', 0); print(s['wall_time_loop_s'], f'{100 * (s[\"wall_time_loop_s\"] / k - 1):.1f}' if k else '', sep=',')" "$dir-base/wave_summary.json")
    fi
    /usr/bin/python3 - "$dir/wave_summary.json" "$np" "$rheology" "$csv" "$base_loop" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
parts = s["loop_wall_time_s"]["max_over_ranks"]
loop, kernel = s["wall_time_loop_s"], s["kernel_alone_s"]
beyond = 100 * (loop / kernel - 1)
row = [sys.argv[2], sys.argv[3], f"{loop:.3f}", f"{kernel:.3f}", f"{beyond:.1f}",
       f"{s['dof_updates_per_second'] / 1e6:.2f}", f"{s['kernel_dof_updates_per_second'] / 1e6:.2f}",
       "; ".join(f"{k} {v:.3g}" for k, v in parts.items())]
base_loop, _, base_beyond = sys.argv[5].partition(",")
base = (f"; base build's loop {float(base_loop):.2f} s" +
        (f" ({base_beyond} % beyond its kernel)" if base_beyond else "")) if base_loop else ""
print(f"{sys.argv[2]} rank(s), {sys.argv[3]:13s}: loop {loop:7.2f} s, kernel {kernel:7.2f} s, "
      f"{beyond:5.1f} % beyond the kernel; {row[5]} vs {row[6]} M dof-updates/s{base}; {row[7]}")
with open(sys.argv[4], "a") as f:
    f.write(",".join(row[:7]) + ',"' + row[7] + '",' + base_loop + "," + base_beyond + "\n")
PY
  done
done
echo "wrote $csv"
