#!/usr/bin/env bash
# Run an executable on a .prm file and compare outputs with expected files.
# usage: run_prm_test.sh EXE NP PRM OUTDIR EXPECTED_DIR "NUMDIFF_OPTIONS" "SET;SET" FILE...
# With COCOA_UPDATE_REFERENCES=1 (tools/update-references) an output that
# differs beyond the tolerance (or has no expected file yet) is copied over
# its expected file instead of failing; one within it is left alone.
set -u
exe=$1 np=$2 prm=$3 out=$4 expected=$5 tol=$6 sets=$7
shift 7
rm -rf "$out"
mkdir -p "$(dirname "$out")"
args=("$prm" --set "Output directory=$out")
IFS=';' read -r -a extra <<<"$sets"
for s in "${extra[@]}"; do [[ -n $s ]] && args+=(--set "$s"); done
if [[ $np -gt 1 ]]; then
  "${COCOA_MPIEXEC:-mpirun}" -np "$np" "$exe" "${args[@]}" || { echo "FAIL: $exe exited with $?"; exit 1; }
else
  "$exe" "${args[@]}" || { echo "FAIL: $exe exited with $?"; exit 1; }
fi
# Fields are separated by blanks and commas: numdiff's default (blanks
# only) would compare a CSV row as one text field, exactly.
ifs=$' \t\n,'
status=0
for f in "$@"; do
  if [[ ! -f $out/$f ]]; then echo "FAIL: $out/$f was not written"; status=1; continue; fi
  # shellcheck disable=SC2086
  if [[ ${COCOA_UPDATE_REFERENCES:-0} == 1 ]] &&
     ! { [[ -f $expected/$f ]] && "${COCOA_NUMDIFF:-numdiff}" -q -s "$ifs" $tol "$expected/$f" "$out/$f"; }; then
    mkdir -p "$expected" && cp "$out/$f" "$expected/$f" || { echo "FAIL: cannot write $expected/$f"; status=1; continue; }
    echo "updated: $expected/$f"
    continue
  fi
  if [[ ! -f $expected/$f ]]; then echo "FAIL: no expected file $expected/$f"; status=1; continue; fi
  # shellcheck disable=SC2086
  if ! "${COCOA_NUMDIFF:-numdiff}" -q -s "$ifs" $tol "$expected/$f" "$out/$f"; then
    echo "FAIL: $f differs from $expected/$f beyond '$tol':"
    "${COCOA_NUMDIFF:-numdiff}" -S -s "$ifs" $tol "$expected/$f" "$out/$f" | tail -20
    echo "(if a physics change is meant to move it: tools/update-references)"
    status=1
  else
    echo "ok: $f matches $expected/$f within '$tol'"
  fi
done
exit $status
