#!/bin/sh
# ctest wave.refinement_plastic (label long, about 25 min on 2 loaded cores):
# runs tools/study.py on prm/studies/refinement_plastic.json (a complete run is
# skipped), then checks it (check_refinement_plastic.py).
set -e
SRC=$1 BIN=$2 OUT=$3
/usr/bin/python3 "$SRC/tools/study.py" "$SRC/prm/studies/refinement_plastic.json" --bin "$BIN" --out "$OUT"
exec /usr/bin/python3 "$SRC/tests/wave/check_refinement_plastic.py" "$OUT"
