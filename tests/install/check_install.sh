#!/usr/bin/env bash
# The installed cocoa (ctest install.quick_pipeline): `cmake --install` to a
# temporary prefix, the prefix moved elsewhere (the executables must find
# their data relative to themselves), then the tiny pipeline case run from an
# empty folder with the source and build trees hidden (a private mount
# namespace, when `unshare -m` is allowed) and nothing in the environment
# pointing at cocoa's data.
# usage: check_install.sh BUILD_DIR SOURCE_DIR
set -u
build=$1 src=$2
work=$(mktemp -d /tmp/cocoa-install-test.XXXXXX)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

cmake --install "$build" --prefix "$work/first" >"$work/install.log" 2>&1 ||
  { cat "$work/install.log"; fail "cmake --install failed"; }
mv "$work/first" "$work/prefix"
prefix=$work/prefix
for f in bin/cocoa bin/cocoa-wave bin/cocoa-dem bin/cocoa-dispersion bin/cocoa-photometry \
         bin/cocoa-compare share/cocoa/meshes/ball.geo share/cocoa/tools/make_figures.py \
         share/cocoa/prm/dimorphos.prm share/doc/cocoa/LICENSE share/doc/cocoa/results.ipynb; do
  [[ -e $prefix/$f ]] || fail "$f was not installed"
done
echo "ok: installed $(find "$prefix" -type f | wc -l) files, prefix moved after the install"

cp "$src/tests/coupling/prm/tiny_pipeline.prm" "$work/tiny_pipeline.prm"
mkdir "$work/run"
unset COCOA_DATA_DIR COCOA_MESH_DIR COCOA_BIN COCOA_SOURCE
# then the installed cocoa-compare (a Python script finding tools/cocoapy in
# share/cocoa/tools) compares the run's wave record with itself
run="cd '$work/run' && '${COCOA_MPIEXEC:-mpirun}' -np 2 '$prefix/bin/cocoa' ../tiny_pipeline.prm \
     && '$prefix/bin/cocoa-compare' results/tiny_pipeline/wave results/tiny_pipeline/wave --out compare --no-plot"
if unshare -m true 2>/dev/null; then
  hide="mount -t tmpfs none '$build' && mount -t tmpfs none '$src'"
  echo "ok: the source tree $src and the build tree $build are hidden during the run"
  unshare -m sh -c "$hide && $run" >"$work/run.log" 2>&1
else
  echo "note: unshare -m is not allowed here: the source tree is not hidden"
  sh -c "$run" >"$work/run.log" 2>&1
fi
status=$?
tail -5 "$work/run.log"
[[ $status -eq 0 ]] || { cat "$work/run.log"; fail "the installed cocoa exited with $status"; }
grep -q "cocoa: finished" "$work/run.log" || fail "no 'cocoa: finished' in the log"
grep -qF "'$prefix/share/cocoa/tools/make_figures.py'" "$work/run.log" ||
  fail "the figures were not drawn by the installed tools/make_figures.py"
[[ -f $work/run/results/tiny_pipeline/report/index.html ]] || fail "no report/index.html"
revision=$(/usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['provenance']['cocoa_revision'])" \
           "$work/run/results/tiny_pipeline/report/summary.json") || fail "summary.json has no provenance"
"$prefix/bin/cocoa" --version | grep -qF "(git $revision)" || fail "summary.json's revision '$revision' is not cocoa --version's"
echo "ok: the installed cocoa ran the tiny pipeline from an empty folder (revision $revision)"
/usr/bin/python3 - "$work/run/compare/compare.json" "$revision" <<'PY' || fail "the installed cocoa-compare's compare.json"
import json, sys
c = json.load(open(sys.argv[1]))
assert c["rms_log10_ratio_peak_vr_m_s"] == 0 and c["n_bins"] > 0, c
assert c["provenance"]["cocoa_revision"] == sys.argv[2] and c["provenance"]["written_by"] == "cocoa-compare", c["provenance"]
print(f"ok: the installed cocoa-compare compared the run's wave record with itself ({c['n_bins']} bins, RMS 0)")
PY
