#!/usr/bin/env bash
# The rectangle's sway curve (a22', b22' over omega' = 0.5-1.5, cases/sway_rectangle.yaml as it
# is: ISPH, the default amplitude at Keulegan-Carpenter 0.08, no artificial viscosity on the
# walls) at the resolutions that come nearest the potential flow (docs/validation/sway.md,
# sessions 23-25): dx = T / 20 = 0.01 m below omega' = 0.8 and T / 40 = 0.005 m from 0.8 up.
# The two sweeps run side by side, one core and one numba thread each (their loads are about
# equal: 65 and 70 minutes of one thread), then scripts/sway_depth.py writes OUT.md / OUT.csv
# with each point against the reference at its tank's depth, its cycle scatter and wall time.
# Resumable: a point already finished in OUT_DIR is not run again (sphsim sweep).
# Usage: [LOW="0.5,0.6,0.7"] [HIGH="0.8:1.5:0.1"] [DX_LOW=0.01] [DX_HIGH=0.005]
#        scripts/sway_curve.sh [OUT_DIR [OUT.md]]   (default out/sway_curve, docs/validation/sway_curve.md)
# Cost: about 70 minutes on the two cores (session 25).
set -euo pipefail
cd "$(dirname "$0")/.."
PY=${PY:-.venv/bin/python}
LOW=${LOW:-0.5,0.6,0.7}
HIGH=${HIGH:-0.8:1.5:0.1}
DX_LOW=${DX_LOW:-0.01}
DX_HIGH=${DX_HIGH:-0.005}
OUT=${1:-out/sway_curve}
DOC=${2:-docs/validation/sway_curve.md}
mkdir -p "$OUT"
sweep() {  # omega' list, dx
  NUMBA_NUM_THREADS=1 "$PY" -m sphsim.cli sweep cases/sway_rectangle.yaml \
    --vary "sway.omega_prime=$1" --set solver.scheme=isph --set "solver.dx=$2" \
    --workers 1 --out "$OUT/dx$2" > "$OUT/dx$2.log" 2>&1
}
start=$(date +%s)
sweep "$LOW" "$DX_LOW" & low=$!
sweep "$HIGH" "$DX_HIGH" & high=$!
status=0
wait "$low" || status=$?
wait "$high" || status=$?
echo "both sweeps ended after $(( $(date +%s) - start )) s (exit $status); logs in $OUT/dx*.log"
cp "$OUT/dx$DX_LOW/sweep.csv" "$OUT/curve_dx$DX_LOW.csv"
cp "$OUT/dx$DX_HIGH/sweep.csv" "$OUT/curve_dx$DX_HIGH.csv"
"$PY" scripts/sway_depth.py "$DOC" "$OUT/curve_dx$DX_LOW.csv" "$OUT/curve_dx$DX_HIGH.csv" \
  --made "scripts/sway_curve.sh (LOW=$LOW at dx $DX_LOW, HIGH=$HIGH at dx $DX_HIGH; the two sweeps took $(( $(date +%s) - start )) s of wall time side by side)"
exit "$status"
