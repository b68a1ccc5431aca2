"""Speed against error: each reference case at three resolutions with both solvers.

For every run: error against the reference, particles, steps, wall time (run loop, JIT and
set-up apart, and the whole process), wall time per simulated second, particle-steps per
second and peak memory (the run's own process: each run is a child process). Writes
docs/validation/speed_vs_error.{md,csv,json} and speed_vs_error.png (error against wall time
per simulated second, one line per solver, one panel per case) with the observed convergence
order (slope of log error against log dx).

    python scripts/speed_vs_error.py [--only CASE ...] [--again]

Rows already in the JSON file are not re-run (so a session that ends mid-study keeps its
rows); runs go cheapest first.

Errors:
- hydrostatic: |p / rho g (H - y) - 1| of the bottom particles over the second half of 2 s;
- dam break: the largest relative error of the surge front against Martin & Moyce (1952);
- wave tank (8 s, gauges up to 1.5 wave lengths with full steady windows): |H / H_Biesel - 1|
  at the first gauge two depths from the paddle, and the decay per wave length beside it;
- sway of the B/T = 2 rectangle at omega' = 0.75 and 1.25: |b22' / b22'_ref - 1| against the
  potential flow at the tank's own depth (sphsim/finite_depth.py; rows before session 26:
  against the deep-water panel method), with a22' and its error beside it (a22' is small at
  1.25 and its cycle-to-cycle scatter is of the order of its value at the coarse dx).
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import resource
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

DOC = ROOT / "docs" / "validation"
WAVE = ["solver.end_time=8.0", "output.snapshot_interval=1.0",
        "probes.gauges=[1.1,1.855,2.61,3.365]", "probes.points=[[2.61,0.35]]"]
STUDY = {
    "hydrostatic": ("hydrostatic.yaml", [0.05, 0.025, 0.0125], ["solver.end_time=2.0"]),
    "dam_break": ("dam_break.yaml", [0.04, 0.02, 0.01], []),
    "wave_tank": ("wave_tank.yaml", [0.04, 0.02, 0.01], WAVE),
    "sway_0.75": ("sway_rectangle.yaml", [0.04, 0.02], ["sway.omega_prime=0.75",
                                                         "output.snapshot_interval=1.0"]),
    "sway_1.25": ("sway_rectangle.yaml", [0.04, 0.02], ["sway.omega_prime=1.25",
                                                         "output.snapshot_interval=1.0"]),
}
SCHEMES = ("wcsph", "isph")


def one(spec: dict) -> dict:
    """Run one case in this process and return its row (called in a child process)."""
    from sphsim.config import load_case
    from sphsim.post.dam_break import front_comparison
    from sphsim.post.hydrostatic import hydrostatic_comparison
    from sphsim.post.result import open_result
    from sphsim.post.waves import wave_analysis
    from sphsim.post.coefficients import sway_analysis
    from sphsim.simulation import Simulation

    out = Path(spec["out"])
    case = load_case(ROOT / "cases" / spec["file"], spec["sets"])
    t0 = time.perf_counter()
    sim = Simulation(case, overwrite=True)
    res = sim.run()
    wall = time.perf_counter() - t0
    row = {k: spec[k] for k in ("case", "scheme", "dx")}
    row.update(status=res.status, particles=res.n_particles, fluid=res.n_fluid, steps=res.steps,
               t=res.t, loop_s=res.wall, process_wall_s=wall, startup_s=res.startup,
               wall_per_sim_s=res.wall / res.t, particle_steps_per_s=res.n_particles * res.steps
               / res.wall, peak_rss_mb=resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024)
    if res.diagnosis is not None:
        row["diagnosis"] = res.diagnosis.what
    r = open_result(out)
    try:
        if spec["case"] == "hydrostatic":
            hc = hydrostatic_comparison(r)
            row["error"] = abs(hc["particle_bottom_pressure_ratio"] - 1)
            row["detail"] = f"bottom p ratio {hc['particle_bottom_pressure_ratio']:.4f}"
        elif spec["case"] == "dam_break":
            fc = front_comparison(r)
            row["error"] = fc["max_abs_relative_error"]
            row["detail"] = (f"front max err {100 * fc['max_abs_relative_error']:.1f}% "
                             f"(gate-shifted {100 * fc['max_abs_relative_error_gate_shifted']:.1f}%)")
        elif spec["case"] == "wave_tank":
            wa = wave_analysis(r)
            fg = wa.get("first_gauge")
            row["error"] = abs(fg["H_error"]) if fg else float("nan")
            row["H_error"] = fg["H_error"] if fg else float("nan")
            row["decay_per_wavelength"] = wa.get("decay_per_wavelength", float("nan"))
            row["detail"] = (f"H/dx {wa['H_over_dx']:.2g}; first gauge {100 * row['H_error']:+.1f}%; "
                             f"decay {100 * row['decay_per_wavelength']:.1f}%/L over "
                             f"{wa.get('decay_span_wavelengths', float('nan')):.2g} L")
        else:
            s = sway_analysis(r)[0]
            row["a_prime"], row["b_prime"] = s["a_prime"], s["b_prime"]
            row["a_prime_potential"] = s["a_prime_potential"]
            row["b_prime_potential"] = s["b_prime_potential"]
            a_ref = s.get("a_prime_finite_depth", s["a_prime_potential"])
            b_ref = s.get("b_prime_finite_depth", s["b_prime_potential"])
            row["a_prime_reference"], row["b_prime_reference"] = a_ref, b_ref
            row["error"] = abs(s["b_prime"] / b_ref - 1)
            row["a_error"] = s["a_prime"] / a_ref - 1
            row["detail"] = (f"a' {s['a_prime']:.3f} ({100 * row['a_error']:+.1f}%; tank-depth "
                             f"ref {a_ref:.3f}, deep {s['a_prime_potential']:.3f}), b' "
                             f"{s['b_prime']:.3f} (ref {b_ref:.3f}, deep "
                             f"{s['b_prime_potential']:.3f}); A {s.get('amplitude', float('nan')):.4g} m")
    finally:
        r.close()
    if "diagnosis" in row:
        row["detail"] = f"stopped at t = {res.t:.3g} s: {row['diagnosis']}; " + row["detail"]
    return row


def run_child(spec: dict) -> dict | None:
    """`one(spec)` in a child process (its own peak memory, a crash costs one row); None, with
    the child's error printed, when it failed."""
    p = subprocess.run([sys.executable, __file__, "--one", json.dumps(spec)],
                       capture_output=True, text=True)
    got = [ln[4:] for ln in p.stdout.splitlines() if ln.startswith("ROW ")]
    if p.returncode != 0 or not got:
        print(f"  failed (exit {p.returncode}): {p.stderr[-2000:]}", flush=True)
        return None
    return json.loads(got[0])


def plan(only, dx_only=None, scheme_only=None):
    runs = []
    for name, (file, dxs, sets) in STUDY.items():
        if only and name not in only:
            continue
        for scheme in SCHEMES:
            if scheme_only and scheme not in scheme_only:
                continue
            for dx in dxs:
                if dx_only and not any(abs(dx - d) < 1e-12 for d in dx_only):
                    continue
                runs.append({"case": name, "file": file, "scheme": scheme, "dx": dx,
                             "sets": sets + [f"solver.dx={dx}", f"solver.scheme={scheme}"]})
    cost = {"hydrostatic": 0, "dam_break": 2, "sway_0.75": 3, "sway_1.25": 3, "wave_tank": 4}
    runs.sort(key=lambda r: (-math.log(r["dx"]) * 3 + cost[r["case"]], r["scheme"]))
    return runs


def order_of(rows):
    """Observed order p in error ~ dx^p, least squares over the resolutions of one line."""
    pts = [(r["dx"], r["error"]) for r in rows if r.get("error", 0) > 0
           and r.get("status") == "finished"
           and math.isfinite(r.get("error", float("nan")))]
    if len(pts) < 2:
        return float("nan")
    import numpy as np
    x = np.log([p[0] for p in pts])
    y = np.log([p[1] for p in pts])
    return float(np.polyfit(x, y, 1)[0])


NOTES = [  # what the rows' dates alone do not say; kept here so a re-run keeps them
    "The sway rows were fitted on the dynamic force (the pair sum with the hydrostatic "
    "background taken out; docs/validation/sway.md, session 7). The ISPH sway rows dated "
    "2026-12-13 05:01-05:08 UTC **shared the cores with short diagnostic runs**: their wall "
    "times are high by up to 2-3x (ISPH sway_1.25 at dx 0.02: 42.9 s against 11.3 s in "
    "session 6), so their cost ratios are not to be trusted; their errors are.",
    "Since 07:55 UTC the WCSPH sway rows run with the hydrostatic split that "
    "cases/sway_rectangle.yaml sets (physics.hydrostatic_split; sway.md, session 8), "
    "alone on the cores. Before it, at dx 0.02 m: sway_0.75 21.0% error (a' 0.331, b' 0.777), "
    "sway_1.25 13.0% (a' 0.043, b' 0.558).",
    "Since 10:49 UTC the WCSPH wave_tank rows run with the hydrostatic split that "
    "cases/wave_tank.yaml sets (onset 0.3 m; waves.md, session 9), alone on the cores. "
    "Before it: dx 0.04 stopped at t = 1.16 s (a particle through a wall; with the split at "
    "6.86 s), dx 0.02 5.50% error, 24.78 s per simulated second, decay 10.5%/L.",
    "Since 13:18 UTC the sway_1.25 rows run with the amplitude the sway block sizes "
    "from the radiated waves' steepness (A = 0.0040 m instead of B / 20 = 0.02 m; sway.md, "
    "session 10), alone on the cores. Before it, at dx 0.02 m: ISPH 16.6% error (a' 0.015, "
    "b' 0.535), WCSPH 16.8% (a' 0.060, b' 0.534). The sway_0.75 rows keep B / 20: the sized "
    "amplitude there is 0.0195 m, 2% smaller.",
    "Session 14 (2026-12-13 23:19 - 2026-12-14 00:10 UTC): all WCSPH rows but wave_tank at "
    "dx 0.01 (never run: about an hour) re-run with the session-13 wall code (|W| weights and "
    "the mirror floor, terms/wall_adami2012.py), and the ISPH dam_break rows with the "
    "case's new `solver.isph.cfl: 0.4` (cfl_study.md). The machine ran slower than in the "
    "earlier rows: `sphsim bench --steps 1000 --threads 2` gave 94.6 steps/s at 23:55 UTC "
    "against 185.7 in bench.txt, and the wave tank at dx 0.02 to t = 1 s took 29.4 s with the "
    "code of the 10:52 UTC row (commit 4358daa) and 29.7 s with this one, back to back: the "
    "code is not slower, the machine is. Compare wall times within one session's rows only; "
    "the ISPH / WCSPH ratios of the dam break come from runs 10-40 minutes apart. Before the "
    "wall change, at the same dx (steps equal within 0.2%): dam_break 0.02 17.71% error, 0.04 "
    "15.35%; wave_tank 0.02 first gauge -4.2%, decay 9.9%/L (now -5.4%, 9.5%/L); sway_0.75 "
    "0.02 a' 0.526, b' 0.888 (now 0.513, 0.883); sway_1.25 0.02 a' 0.025, b' 0.677 (now "
    "0.034, 0.681). ISPH dam_break before cfl 0.4 (cfl 0.2, session 12): dx 0.04 16.24%, "
    "0.02 17.41%, 0.01 18.20% at 7.5, 41.2 and 522.5 s.",
    "Session 15 (2026-12-14 01:15 - 03:29 UTC; bench 91.8 steps/s at 01:13, the machine as "
    "slow as in session 14): the WCSPH wave_tank row at dx 0.01 (first run; 36 min; tests and "
    "one-thread ISPH runs shared the cores for about 10 of them, which can slow a two-thread "
    "run to half speed: its wall time may be high by up to about 15%, so ISPH's 7.5x there is "
    "at least 6.4x), then all ISPH rows of dam_break and wave_tank and the WCSPH "
    "dam_break rows again, with the Galerkin refresh of the AMG hierarchy "
    "(solver.isph.refresh, amg.md, session 15; these rows with its first version, a refresh "
    "before every solve from the start, which the final rule, once a solve has slowed, "
    "follows from the second step of these cases on) and the cheaper row count of the "
    "assembly. "
    "Before the refresh: ISPH dam_break 0.01 312.5 s per simulated second (0.02: 36.6, 0.04: "
    "7.2), error the same to 0.01%. The ISPH wave_tank rows, first run with the wave cases' "
    "density-invariant weight 0.1 at 01:15 without the refresh: 0.04 8.84%, 0.02 7.20% "
    "(11.3 s, 53.4 s), 0.01 1.82% (302.7 s); the session-12 rows, with the divergence-free "
    "source alone: 0.04 5.09%, 0.02 6.03%. At dx 0.02 a change as small as the "
    "preconditioner's moves the first gauge by half a point. The ISPH rows of dam_break and "
    "wave_tank were run once more at 03:19-03:29 UTC with the final refresh rule and the "
    "V-cycle applied without pyamg's two residual products (ppe.vcycle, amg.md): before it "
    "(02:00-02:16) dam_break 0.04 6.37, 0.02 31.18, 0.01 232.76 s per simulated second; "
    "wave_tank 0.04 1.49, 0.02 6.81, 0.01 36.11, first gauge -8.8%, -7.8%, -1.9%.",
    "Session 16 (2026-12-14 04:37 - 05:32 UTC; bench 89.8 steps/s at 04:37): the ISPH rows "
    "of dam_break and wave_tank and the WCSPH rows of dam_break, then WCSPH wave_tank 0.02 and "
    "0.01, with ISPH's sums over one pair list per particle configuration "
    "(neighbours.pair_list; isph_profile.md, session 16), whose results are those of the "
    "session-15 code to round-off: the same errors to the digits shown and the same step "
    "counts, but for the dam break, whose flow amplifies round-off, at dx 0.02 (671 steps "
    "against 677) and 0.01 (1414 against 1476; per step 119.0 against 151.7 ms). Before it (session 15, 03:19-03:29 UTC): ISPH dam_break 0.04 "
    "6.08, 0.02 28.25, 0.01 223.88 s per simulated second; wave_tank 0.04 1.43, 0.02 6.30, "
    "0.01 34.97.",
    "Session 17 (2026-12-14 07:15 - 08:38 UTC; bench 108.7 steps/s at 07:15, faster than in "
    "session 16): the WCSPH rows of dam_break and wave_tank at 07:15-08:15 (`--only dam_break "
    "--scheme wcsph`, `--only wave_tank --scheme wcsph --dx 0.02 0.01 --again`), then the ISPH "
    "rows of both at 08:32-08:38 (`--only dam_break wave_tank --scheme isph --again`) with the "
    "session's solver changes (isph_profile.md and amg.md, session 17: the pair list's fill, "
    "the compiled V-cycle, the refresh's products and CG's matrix products on both threads, a "
    "refresh only when the stale hierarchy's extra iterations add up to a refresh's cost), "
    "which change the pressures at the CG tolerance where the hierarchy is refreshed less "
    "often. Dam break: the same errors to the digits shown, other step counts at dx 0.02 (691 "
    "against 671) and 0.01 (1432 against 1414; the flow amplifies round-off; from the t = 0.5 s "
    "state of isph_profile.md the steps repeat to the bit). Wave tank: 8.84% against 8.82% at "
    "dx 0.04, 7.22% against 7.19% at 0.02, first gauge -1.9% against -2.4% at 0.01 (decay 5.8 "
    "against 5.5%/L). The ISPH rows run with the code of 6b7892d (before the threaded "
    "products) at 07:32-07:42: dam_break 0.04 4.24, 0.02 20.18, 0.01 148.14; wave_tank 0.04 "
    "0.74, 0.02 3.49, 0.01 21.01 s per simulated second. ISPH against WCSPH, rows of this "
    "session (ISPH at dx 0.01 23 and 56 minutes after WCSPH): dam_break 1.55x (0.04), 1.43x "
    "(0.02), 1.50x (0.01); wave_tank 10.5x (0.02), 10.6x (0.01).",
    "Session 19 (2026-12-14 14:54 - 14:59 UTC, alone on the cores): the dam_break rows of both "
    "schemes (`--only dam_break --again`), ISPH with the session's two-block Gauss-Seidel "
    "sweeps and the finest AMG level given each new system (amg.md, session 19). The machine "
    "ran faster than in session 17, and WCSPH gained more from it than ISPH did: WCSPH "
    "3.15 / 18.20 / 134.48 s per simulated second (6.20 / 27.39 / 203.71 in session 17), ISPH "
    "2.03 / 13.50 / 105.05 (4.01 / 19.17 / 135.71). ISPH against WCSPH, rows of this session: "
    "1.55x (0.04), 1.35x (0.02), 1.28x (0.01), at the same errors as session 17 (ISPH 16.78, "
    "17.74, 18.79%; WCSPH 15.36, 17.61, 18.89%). The wave_tank rows were not re-run.",
    "Session 26 (2026-12-20 23:02 - 23:14 UTC, alone on the cores): all sway rows again "
    "(`--only sway_0.75 sway_1.25 --again`) with the sway cases as they now are (the sway "
    "block's amplitude at Keulegan-Carpenter 0.08, 0.0051 m at omega' 0.75 and 0.0040 m at "
    "1.25; no artificial viscosity on the walls, physics.viscosity.wall_factor 0; the tank "
    "sized by sphsim/sway.py), the error now against the reference at the tank's own depth "
    "(sphsim/finite_depth.py; the deep-water value beside it). The rows before it (sessions "
    "4-14) used B / 20 at 0.75, the wall drag and the deep-water reference: ISPH sway_0.75 "
    "0.02 3.13% (a' 0.516), WCSPH 10.16% (a' 0.513); sway_1.25 0.02 ISPH 5.12%, WCSPH 6.11%. "
    "At these amplitudes (0.13-0.5 dx) WCSPH's a' is lost in its particle noise (a' 0.15-0.20 "
    "against 0.72 at 0.75; README, sway): its rows are b' alone. The first row of the call, "
    "ISPH sway_0.75 at dx 0.04, ran in a fresh compile cache (the package source had "
    "changed), so its loop time counted the compilation of the loops first called inside "
    "the loop: 41.9 s; re-run alone at 23:32 (`--only sway_0.75 --scheme isph --dx 0.04 "
    "--again`): 7.5 s, the same error. ISPH against WCSPH, rows of this session: 0.10x / "
    "0.06x (dx 0.04 / 0.02) of WCSPH's wall per simulated second at omega' 0.75, 0.23x / "
    "0.08x at 1.25, with b' errors 14.4% / 1.1% against 17.1% / 8.8% and 4.7% / 6.1% against "
    "1.2% / 5.3%.",
    "Session 35 (2026-12-21), the dam_break rows with the session's faster ISPH sums "
    "(isph_profile.md, session 35: an ISPH step 6.5% shorter on the dam break, same process) "
    "and WCSPH's per-particle pre-pass (bit-identical; its loop 1.5-3% shorter): `--only "
    "dam_break --again` at 22:50-22:56 UTC, then `--only dam_break --dx 0.01 --again` at "
    "23:09-23:13, alone on the cores. The ISPH results differ from session 19's at round-off "
    "only (the sums take each particle's volume from an array), which the chaotic flow "
    "amplifies into other step counts (dx 0.02: 674 against 710; 0.01: 1428 against 1422) at "
    "the same front errors to the digits shown; WCSPH's are the same to the bit. **The "
    "machine's speed moved by up to 30% within minutes** (`sphsim bench --threads 2`: 149.9 "
    "steps/s at about 22:00, 132.1 at 22:50, 122.9 at 22:56, 158.0 at 23:09, 131.2 at 23:13),"
    " so single rows minutes apart compare poorly: ISPH against WCSPH at dx 0.01 was 1.47x "
    "with the session's starting code (103.5 against 152.1 s at 22:06-22:11; only the bit-"
    "identical count of the lists changed then), 2.43x at 22:53-22:56 (77.6 against 188.6 s, "
    "WCSPH in the slowest minutes) and 1.65x at 23:09-23:13 (83.3 against 137.5 s, the rows "
    "below). From the same-process measurements of each solver's step the expected ratio is "
    "about 1.5x (1.47 x 0.97 / 0.935). At dx 0.02 1.37x, at 0.04 1.07x (22:51, the shortest "
    "runs). The 3x of issues 4 and 6 is not met (isph_profile.md, session 35: the pressure "
    "solve alone costs more WCSPH steps than 3x allows).",
    "Session 36 (2026-12-22 01:29 - 02:03 UTC, alone on the cores): every row again "
    "(`--again`), WCSPH with the session's pair loop that visits each pair once "
    "(wcsph_profile.md: a dam-break step 1.57-1.85 times shorter than session 35's, both "
    "codes stepped in one process), whose results differ from the old loop's at round-off "
    "only: every WCSPH error of hydrostatic, dam_break and the sway rows equals the previous "
    "row's to the digits shown (dam_break 0.01: 19,736 steps against 19,741), and so do the "
    "ISPH errors of those cases. `sphsim bench --threads 2` read 213-256 steps/s in the hour "
    "before. The wave_tank rows of both schemes were last run on 2026-12-14 and the case has "
    "changed since (its tank, 53,179 particles at dx 0.01 against 45,229, and "
    "`physics.viscosity.wall_factor: 0`; waves.md, session 22): ISPH 25.79 / 4.55 / 0.52% at "
    "dx 0.04 / 0.02 / 0.01 (then 8.84 / 7.22 / 1.95%), WCSPH 10.78 / 3.82 / 2.36% (then a "
    "particle through a wall at t = 6.86 s at 0.04, 5.41 / 2.67% at 0.02 / 0.01). ISPH "
    "against WCSPH, rows of this session (wall per simulated second, WCSPH / ISPH): dam_break"
    " 0.68x / 1.17x / 1.06x at dx 0.04 / 0.02 / 0.01 (1.07x / 1.37x / 1.65x in session 35: "
    "WCSPH's shorter step took ISPH's lead), wave_tank 4.6x / 8.0x / 10.6x, at 0.01 with "
    "0.52% against 2.36% at the first gauge; sway 8.1x / 12.1x at omega' 0.75, 7.6x / 7.3x at"
    " 1.25. The dam break's two runs at dx 0.01 advanced in turns in one process "
    "(wcsph_profile.md) gave 1.06x and 0.85x: parity, not the 3x of issues 4 and 6.",
    "Session 37 (2026-12-22 03:17 - 03:23 UTC, alone on the cores): the dam_break rows of both "
    "schemes (`--only dam_break --again`), then every other ISPH row (`--only hydrostatic "
    "wave_tank sway_0.75 sway_1.25 --scheme isph --again`), with the session's pressure solve "
    "(amg.md, session 37: CG and the V-cycle in one compiled call, and the AMG hierarchy built "
    "on the system with its couplings below 0.02 sqrt(a_ii a_jj) lumped onto the diagonal, "
    "`solver.isph.sparsify`; CG still solves the system itself to rtol 1e-6). ISPH against "
    "WCSPH on the dam break, rows of this session minutes apart: 1.13x / 0.98x / 1.16x at dx "
    "0.04 / 0.02 / 0.01 (session 36: 0.68x / 1.17x / 1.06x), at the same front errors to the "
    "digits shown: parity still, not the 3x of issues 4 and 6. The ISPH dam_break 0.01 row's "
    "604 MB peak memory against 325 MB in session 36 is not the solver's: the same run by "
    "`sphsim run cases/dam_break.yaml --set solver.scheme=isph --set solver.dx=0.01` peaked at "
    "291 MB, and at 302 MB with `--set solver.isph.sparsify=0`. The wave tank's first-gauge "
    "error moved with the solve: 25.79 / 4.55 / 0.52% -> 26.97 / 5.98 / 1.44% at dx 0.04 / "
    "0.02 / 0.01. This is CG's stopping error at rtol 1e-6, not the sparsified hierarchy "
    "(waves.md, session 37: at rtol 1e-7 and 1e-8 both hierarchies give -26.8 / -6.0 / -0.5% "
    "within 0.2 points but one case), so cases/wave_tank.yaml now sets "
    "`solver.isph.rtol: 1.0e-7` and the wave_tank ISPH rows were run again with it at "
    "03:40 UTC (`--only wave_tank --scheme isph --again`): 26.83 / 5.90 / 0.53% in 3.1 / "
    "12.9 / 67.2 s. The WCSPH wave_tank rows at dx 0.04 and 0.02 were run again at 05:01-05:03 "
    "UTC, then the ISPH ones (`--only wave_tank --scheme wcsph --dx 0.04 0.02 --again`, the "
    "same with `--scheme isph`; the ISPH 0.04 row once more, its first run having compiled the "
    "solver's loops after an edit: 5.5 s, then 2.9): ISPH against WCSPH 5.7x at dx 0.04 and "
    "7.7x at 0.02, minutes apart, and 14.6x at 0.01 against session 36's WCSPH row (about 2 h "
    "earlier). ISPH's first-gauge error is larger than WCSPH's at dx 0.04 and 0.02 (26.83 "
    "against 10.78%, 5.90 against 3.82%), smaller at 0.01 (0.53 against 2.36%). "
    "Sway: the same a' and b' as session 36 to the digits shown, the rows 12-27% shorter.",
    "Session 38 (2026-12-24 12:11 - 12:19 UTC, alone on the cores): the wave_tank rows of "
    "WCSPH at dx 0.04 and 0.02, then every ISPH wave_tank row (`--only wave_tank --scheme "
    "wcsph --dx 0.04 0.02 --again`, then `--only wave_tank --scheme isph --again`), ISPH with "
    "the wave cases' collision control of fluid-wall pairs only (`solver.isph.collision.pairs: "
    "walls`; waves.md, session 38: the fluid-fluid part damped the coarse waves). ISPH's "
    "first-gauge error is now below WCSPH's at every dx: 6.04 / 1.90 / 0.64% at dx 0.04 / 0.02 "
    "/ 0.01 (26.83 / 5.90 / 0.53% before), against WCSPH's 10.78 / 3.82 / 2.36% (the same to "
    "the digits shown as session 37's). ISPH against WCSPH in wall time, rows minutes apart: "
    "5.6x at dx 0.04, 7.2x at 0.02; at 0.01 the WCSPH row is session 36's and the machine ran "
    "about twice as slow today (WCSPH at 0.02: 187.2 s against 99.0 s in session 37, ISPH at "
    "0.01 146.3 s against 67.2 s, while `sphsim bench --threads 2` read 194 steps/s at 10:20 "
    "and at 12:19), so no ratio is given there. On the wave tank the issue-4 target (3x at "
    "equal or smaller error) now holds at dx 0.04 and 0.02 by same-session rows.",
]


def _close_in_time(a, b, hours=2.0) -> bool:
    """Whether two rows were measured within `hours` of each other (the machine's speed drifts
    by up to 2x over a day: session 14); rows without a date (session 4) only match each other."""
    from datetime import datetime
    ta, tb = a.get("measured"), b.get("measured")
    if ta is None or tb is None:
        return ta is None and tb is None
    fmt = "%Y-%m-%d %H:%M UTC"
    return abs((datetime.strptime(ta, fmt) - datetime.strptime(tb, fmt)).total_seconds()) <= hours * 3600


def write(rows, argv):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    keys = ["case", "scheme", "dx", "status", "particles", "steps", "t", "loop_s",
            "process_wall_s", "wall_per_sim_s", "particle_steps_per_s", "peak_rss_mb", "error",
            "detail", "measured"]
    with open(DOC / "speed_vs_error.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    (DOC / "speed_vs_error.json").write_text(json.dumps(rows, indent=1))
    lines = ["# Speed against error", "",
             "Made by `python scripts/speed_vs_error.py` (last call: "
             f"`python scripts/speed_vs_error.py {' '.join(argv)}`) on the project's "
             "2-core machine (numba on 2 threads, one run at a time; no other heavy job ran "
             "during the study unless noted). Wall time is the run loop's (JIT and set-up "
             "apart); peak memory is the run's own process. Errors as defined in the script's "
             "docstring.", "",
             "Rows re-run later carry their own date; the rows without one were measured in "
             "session 4 of 2026-12-12 by `python scripts/speed_vs_error.py`.", "",
             *[x for n in NOTES for x in (n, "")],
             "| case | scheme | dx [m] | particles | steps | wall [s] | wall / simulated s | "
             "particle-steps/s | peak MB | error | detail | measured |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['case']} | {r['scheme']} | {r['dx']:g} | {r['particles']} | "
                     f"{r['steps']} | {r['loop_s']:.1f} | {r['wall_per_sim_s']:.2f} | "
                     f"{r['particle_steps_per_s']:.3g} | {r['peak_rss_mb']:.0f} | "
                     f"{100 * r['error']:.2f}% | {r['detail']} | {r.get('measured', '')} |"
                     if r["status"] == "finished"
                     else f"| {r['case']} | {r['scheme']} | {r['dx']:g} | {r['particles']} | "
                     f"{r['steps']} | {r['loop_s']:.1f} | - | - | {r['peak_rss_mb']:.0f} | "
                     f"{r['status']} | {r['detail']} | {r.get('measured', '')} |")
    lines += ["", "## Observed convergence order (error ~ dx^p) and cost ratio", "",
              "A ratio marked * compares rows measured more than two hours apart (or one of "
              "them before the rows carried a date), when the machine may have run at another "
              "speed: read it as a rough figure.", "",
              "| case | scheme | p | resolutions | ISPH / WCSPH wall per simulated s (same dx) |",
              "|---|---|---|---|---|"]
    cases = list(dict.fromkeys(r["case"] for r in rows))
    for c in cases:
        for s in SCHEMES:
            sub = sorted([r for r in rows if r["case"] == c and r["scheme"] == s],
                         key=lambda r: -r["dx"])
            if not sub:
                continue
            ratio = ""
            if s == "isph":
                pairs = []
                for r in sub:
                    w = [q for q in rows if q["case"] == c and q["scheme"] == "wcsph"
                         and q["dx"] == r["dx"]]
                    if w:
                        mark = "" if _close_in_time(r, w[0]) else "*"
                        pairs.append(f"dx {r['dx']:g}: "
                                     f"{r['wall_per_sim_s'] / w[0]['wall_per_sim_s']:.2f}{mark}")
                ratio = ", ".join(pairs)
            lines.append(f"| {c} | {s} | {order_of(sub):.2f} | {len(sub)} | {ratio} |")
    n = len(cases)
    fig, axes = plt.subplots(1, max(n, 1), figsize=(4 * max(n, 1), 3.6), squeeze=False)
    for ax, c in zip(axes[0], cases):
        for s, mk in zip(SCHEMES, ("o-", "s--")):
            sub = sorted([r for r in rows if r["case"] == c and r["scheme"] == s],
                         key=lambda r: r["wall_per_sim_s"])
            sub = [r for r in sub if r["error"] > 0 and math.isfinite(r["error"])
                   and r["status"] == "finished"]
            if not sub:
                continue
            ax.loglog([r["wall_per_sim_s"] for r in sub], [r["error"] for r in sub], mk, label=s)
            for r in sub:
                ax.annotate(f"{r['dx']:g}", (r["wall_per_sim_s"], r["error"]), fontsize=7,
                            textcoords="offset points", xytext=(3, 3))
        ax.set_title(c)
        ax.set_xlabel("wall s per simulated s")
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=8)
    axes[0][0].set_ylabel("error (relative)")
    fig.tight_layout()
    fig.savefig(DOC / "speed_vs_error.png", dpi=110)
    plt.close(fig)
    (DOC / "speed_vs_error.md").write_text("\n".join(lines) + "\n\n![error against cost]"
                                           "(speed_vs_error.png)\n")


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    ap = argparse.ArgumentParser()
    ap.add_argument("--only", nargs="*")
    ap.add_argument("--again", action="store_true")
    ap.add_argument("--dx", nargs="*", type=float, help="only these resolutions")
    ap.add_argument("--scheme", nargs="*", choices=SCHEMES, help="only these solvers")
    ap.add_argument("--one", help=argparse.SUPPRESS)
    ap.add_argument("--work", default=str(ROOT / "out" / "speed_vs_error"))
    a = ap.parse_args(argv)
    if a.one:
        print("ROW " + json.dumps(one(json.loads(a.one))), flush=True)
        return 0
    work = Path(a.work)
    work.mkdir(parents=True, exist_ok=True)
    store = DOC / "speed_vs_error.json"
    rows = json.loads(store.read_text()) if store.exists() else []
    for spec in plan(a.only, a.dx, a.scheme):
        key = (spec["case"], spec["scheme"], spec["dx"])
        if not a.again and any((r["case"], r["scheme"], r["dx"]) == key for r in rows):
            continue
        spec["out"] = str(work / f"{spec['case']}_{spec['scheme']}_{spec['dx']:g}.nc")
        spec["sets"] = spec["sets"] + [f"output.path={spec['out']}"]
        print(f"running {key}", flush=True)
        row = run_child(spec)
        if row is None:
            continue
        row["measured"] = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())
        row["command"] = "python scripts/speed_vs_error.py " + " ".join(argv)
        rows = [r for r in rows if (r["case"], r["scheme"], r["dx"]) != key] + [row]
        order = {n: k for k, n in enumerate(STUDY)}
        rows.sort(key=lambda r: (order.get(r["case"], 99), r["scheme"], -r["dx"]))
        write(rows, argv)
        print(f"  {row['status']}: error {row['error']:.4g}, {row['loop_s']:.1f} s, "
              f"{row['peak_rss_mb']:.0f} MB", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
