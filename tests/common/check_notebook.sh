#!/usr/bin/env bash
# doc.notebook: doc/results.ipynb executed by jupyter nbconvert on a run's
# results: every cell must run (its last cell fails unless the numbers it
# recomputes from the raw files equal the run's report/summary.json), and
# the executed notebook must hold its figures.
#   check_notebook.sh SOURCE_DIR RESULTS_DIR
set -euo pipefail
src=$1 run=$2
command -v jupyter-nbconvert >/dev/null ||
  { echo "FAIL: no jupyter-nbconvert (tools/setup installs jupyter-nbconvert and python3-ipykernel)"; exit 1; }
out=$PWD/notebook
rm -rf "$out" && mkdir -p "$out"
export PYDEVD_DISABLE_FILE_VALIDATION=1 # the kernel's debugger notes on frozen modules
COCOA_RUN=$run jupyter-nbconvert --to notebook --execute "$src/doc/results.ipynb" \
  --output-dir "$out" --output results.ipynb
exec /usr/bin/python3 - "$out/results.ipynb" <<'PY'
import sys
import nbformat
nb = nbformat.read(sys.argv[1], 4)
outputs = [o for c in nb.cells if c.cell_type == "code" for o in c.outputs]
images = sum("image/png" in o.get("data", {}) for o in outputs)
text = "".join(o.get("text", "") for o in outputs if o.output_type == "stream")
errors = [o.ename for o in outputs if o.output_type == "error"]
figure_cells = sum("plt.subplots" in c.source for c in nb.cells if c.cell_type == "code")
ok = not errors and images == figure_cells and "the notebook's numbers equal the run's summary" in text
print(f"{'ok' if ok else 'FAIL'}: {images} figures drawn by {figure_cells} figure cells, errors {errors or 'none'}")
print(text[text.rfind("lofted_mass_kg"):])
sys.exit(0 if ok else 1)
PY
