#!/usr/bin/env bash
# The rectangle's sway curve (a22', b22' over omega' = 0.5-1.5, cases/sway_rectangle.yaml as it
# is: ISPH, the default amplitude at Keulegan-Carpenter 0.08, no artificial viscosity on the
# walls, and water's viscosity instead of the artificial term at dx <= T / 20, sphsim/sway.py,
# session 31), each frequency at the dx its resolution study asks for (docs/validation/sway.md,
# sessions 23-25): one `sphsim sweep --zip` pairing omega' with dx, two workers of one numba
# thread each, the longest points first; then scripts/sway_depth.py writes OUT.md / OUT.csv
# with each point against the reference at its tank's depth, its cycle scatter and wall time.
# Resumable: a point already finished in OUT_DIR is not run again (sphsim sweep).
# Usage: [OMEGAS=0.5,...] [DXS=0.01,...] scripts/sway_curve.sh [OUT_DIR [OUT.md]]
#        (default out/sway_curve and docs/validation/sway_curve.md)
# Cost: with water's viscosity (session 32, docs/validation/sway_curve_laminar.md) 262 minutes
# of one-thread runs, at least 131 on the two cores; with the artificial term about 155
# minutes from the points' session-25 runs (docs/validation/sway_curve.md), about 124 with
# five dx 0.0025 points re-timed in session 26; the dx 0.0025 points from omega' 1.0 up are
# most of it.
set -euo pipefail
cd "$(dirname "$0")/.."
PY=${PY:-.venv/bin/python}
OMEGAS=${OMEGAS:-0.5,0.6,0.7,0.8,0.9,1.0,1.1,1.2,1.3,1.4,1.5}
DXS=${DXS:-0.01,0.01,0.01,0.005,0.005,0.0025,0.0025,0.0025,0.0025,0.0025,0.0025}
OUT=${1:-out/sway_curve}
DOC=${2:-docs/validation/sway_curve.md}
start=$(date +%s)
status=0
NUMBA_NUM_THREADS=1 "$PY" -m sphsim.cli sweep cases/sway_rectangle.yaml --zip \
  --vary "sway.omega_prime=$OMEGAS" --vary "solver.dx=$DXS" --set solver.scheme=isph \
  --workers 2 --out "$OUT" || status=$?
took=$(( $(date +%s) - start ))
echo "the sweep ended after $took s (exit $status)"
"$PY" scripts/sway_depth.py "$DOC" "$OUT/sweep.csv" --made "scripts/sway_curve.sh \
(OMEGAS=$OMEGAS, DXS=$DXS; the sweep took $took s of wall time on two workers)"
exit "$status"
