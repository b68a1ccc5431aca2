#!/usr/bin/env bash
# Sweep the wave-tank case over kh on a workstation, one run after another, and collect one
# table of first-gauge height error, decay per wave length and reflection against kh
# (docs/validation/wave_sweep.md, .csv, .json). The tank, gauges and damping layer are sized
# from each kh's wave length (scripts/wave_sweep.py). Resumable: a point already in the table
# is skipped unless --again is given, and a point cut short (a session's end, a crash) that left
# a checkpoint is continued from it with `sphsim run --resume`.
# Usage: [SCHEME=isph] [DX=0.01] scripts/wave_sweep.sh [kh ...]   e.g. scripts/wave_sweep.sh 3.0 1.6 1.2
# Cost (ISPH, dx = 0.01, 2 threads): about 10 min at kh = 3, 20 min at 1.6, 30 min at 1.2
# (H/dx = 5); at H/dx = 10 (DX=0.005) 77 min at kh = 1.6;
# WCSPH takes about twice ISPH's wall time at dx = 0.01 (docs/validation/speed_vs_error.md).
set -euo pipefail
cd "$(dirname "$0")/.."
PY=${PY:-.venv/bin/python}
SCHEME=${SCHEME:-isph}
DX=${DX:-0.01}
if [ "$#" -gt 0 ]; then
  exec "$PY" scripts/wave_sweep.py --scheme "$SCHEME" --dx "$DX" --kh "$@"
fi
exec "$PY" scripts/wave_sweep.py --scheme "$SCHEME" --dx "$DX"
