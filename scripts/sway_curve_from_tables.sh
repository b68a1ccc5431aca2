#!/usr/bin/env bash
# docs/validation/sway_curve.md from the committed sweep tables of sessions 23-25: the finest
# run of each omega' at the amplitude the case gives now (scripts/sway_curve.sh runs the same
# set of omega' and dx afresh as one sweep; this only gathers what was run).
set -euo pipefail
cd "$(dirname "$0")/.."
PY=${PY:-.venv/bin/python}
N1="How it was run. dx 0.01 m at omega' 0.5-0.7 and 0.005 m at 0.8-0.9 (session 24: sway.md, 'The low and middle frequencies at A = 0.005 m'); 0.005 m at 1.2 and 1.4 (session 23, sway_sweep_rectangle_wf0_dx0.005.csv, the same amplitude as now there); 0.0025 m at 1.0, 1.1, 1.3, 1.5 (session 25: sphsim sweep cases/sway_rectangle.yaml --vary sway.omega_prime=1.3,1.5 and then 1.0,1.1 --set solver.scheme=isph --set solver.dx=0.0025 --workers 2). scripts/sway_curve.sh with its default DXS runs this set of omega' and dx as one sweep; it has not been run whole."
N2="Cost. The wall times are each run's own, one numba thread, two or three runs sharing the two cores; omega' 0.8 ran alone on two threads (879 s; 1735 s on one thread in session 23's table). With 1735 s there, the runs add up to about 16,100 s of one thread: about 135 minutes on the two cores in the longest-first order sphsim sweep uses (greedy on these times: 8,085 s on the busier worker, 8,001 s on the other). Over the 2-hour target by about an eighth; dx 0.0025 at omega' 1.0 and 1.1 is 38% of it."
N3="What the table says. Against the reference at the tank's depth (sphsim/finite_depth.py) a' is within 5% at 9 of the 11 frequencies (not 1.0: -6.6%, 1.1: -11.6%), b' at 10 (not 0.5: +10.4%). Against the deep-water reference a' is within 5% at 10 (1.1: -7.7%) and within 1% at 0.8, 0.9, 1.0, 1.5. At the finest dx the runs sit on the deep-water values where the two references differ most (0.8-1.1, +3.0 to +6.8%); session 24's runs at 0.5, 1 and 2 wave lengths deep saw no depth effect inside the cycle scatter. Whether the tank's bed should raise a' as the eigenfunction reference says, and the SPH does not resolve it, or the reference overstates it, is not settled here. Over dx 0.01 / 0.005 / 0.0025 a' reads 0.157 / 0.137 / 0.144 at 1.0 and 0.106 / 0.083 / 0.078 at 1.1 (dx 0.01 at 1.1 from sway_sweep_rectangle_kc0.08_dx0.01_high.csv): at 1.1 it settles 8-12% low."
"$PY" scripts/sway_depth.py docs/validation/sway_curve.md \
 "docs/validation/sway_sweep_rectangle_a0.005_dx0.01.csv#omega_prime=0.5,0.6" \
 "docs/validation/sway_sweep_rectangle_w0.7_amplitude_dx0.01.csv#sway.amplitude=0.005" \
 "docs/validation/sway_sweep_rectangle_a0.005_dx0.005.csv#omega_prime=0.8,0.9" \
 "docs/validation/sway_sweep_rectangle_wf0_dx0.005.csv#omega_prime=1.2,1.4" \
 docs/validation/sway_sweep_rectangle_dx0.0025.csv \
 --title "The rectangle's sway curve (B/T = 2) at the finest resolution run" \
 --made "scripts/sway_curve_from_tables.sh (session 25): the finest run of each omega' at the amplitude the case gives now (A = 0.005 m at 0.5-1.1, the --set sway.amplitude=0.005 sweeps of session 24, 2% under the default 0.0051 m; the steepness amplitude at 1.2-1.5), all ISPH with wall factor 0, from the sweep tables named below; not one run of scripts/sway_curve.sh" --note "$N1" --note "$N2" --note "$N3"
