"""ISPH time step against error and cost: the dam break (and any other case of the
speed-against-error study) run at several velocity CFL numbers, each run's error, cost and
stability criteria side by side.

ISPH's step follows the particle velocity, not the sound speed (solvers/isph.py), so on the
dam break, where the front runs at several m/s, the CFL number sets the step count; this study
measures how large it may be before the error or the stability criteria (no particle through a
wall, energy, ...: sphsim/post/stability.py) suffer.

    python scripts/cfl_study.py [--case dam_break] [--dx 0.02 ...] [--cfl 0.2 0.3 0.4 0.5]
                                [--scheme isph] [--again]

Each run is a child process (`scripts/speed_vs_error.py --one`), one at a time; rows already in
docs/validation/cfl_study.json are kept unless --again. Writes docs/validation/cfl_study.md.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

DOC = ROOT / "docs" / "validation"
STORE = DOC / "cfl_study.json"


def _criteria(path: str) -> dict:
    """Stability verdict and, for ISPH, the pressure solver's effort, from the result file."""
    import numpy as np

    from sphsim.post.result import open_result
    from sphsim.post.stability import assess
    r = open_result(path)
    try:
        crit = assess(r)
        se = r.series
        out = {}
        if "ppe_iterations" in se:
            out["cg_mean"] = float(np.nanmean(se["ppe_iterations"].values))
            out["amg_builds"] = int(np.nanmax(se["ppe_rebuilds"].values))
    finally:
        r.close()
    bad = [c for c in crit if not c.passed]
    out["stability"] = ("pass" if not bad else
                        "FAIL " + "; ".join(f"{c.name} {c.detail}" for c in bad))
    return out


NOTES = [
    "The dam-break rows (session 14, 2026-12-13) ran with `--set domain.height=4.0`: in the "
    "case's 3 m tank, open at the top, the jet that runs up the far wall leaves the domain "
    "through the top by t = 1 s at every CFL number (12 to 47 particles at dx 0.02; 'lost' "
    "in the stability criteria), which says nothing about the time step. In the 4 m tank the "
    "only losses left are the 2 tip particles of the dx 0.01, cfl 0.2 jet, above 4 m at t = 1 "
    "s (x 3.73-3.79 m): the open top again, not a wall.",
    "",
    "The front error hardly moves with the step (the gate-free release sets it: 7-9% once "
    "shifted by the gate time, speed_vs_error.md); the cost falls by less than the step count "
    "because a longer step changes the pressure system more from step to step: more CG "
    "iterations and AMG rebuilds per step. At dx 0.01, cfl 0.4 halves the steps (3064 -> "
    "1456) and cuts the loop 1.79x (546.9 -> 305.9 s), front error 18.2% -> 18.8% (WCSPH "
    "18.9% at the same dx, speed_vs_error.md). cases/dam_break.yaml therefore sets "
    "`solver.isph.cfl: 0.4` (the key replaces solver.cfl in ISPH's velocity limit only; "
    "WCSPH's acoustic step is unchanged). The solver.cfl default stays 0.2 for every other "
    "case: at fine dx the wave tank's ISPH step is velocity-limited too (h / max|v| near the "
    "force limit at dx 0.01), and its wave-height results were not re-run at a longer step.",
    "",
    "Session 30 (2026-12-21), cfl 0.8, 0.6 and 0.4 again at dx 0.01 (the 0.4 row replaces "
    "session 14's 1456 steps, 305.9 s, 17.1 CG iterations, 691 builds, pass: the solver "
    "changes of sessions 15-19 since cut the iterations and rebuilds). The step stays "
    "velocity-limited at every CFL number (the median dt of each 0.2 s equals cfl h / "
    "max|v| within 1%), but a longer step does not pay beyond 0.6. At 0.8 the splash throws "
    "single particles at 43-62 m/s after t = 0.8 s (14.6 m/s at most at 0.6), and their "
    "velocity limit makes the last 0.2 s take 443 steps against 324: 936 steps against 972 "
    "in all. At 0.6 the front error (19.3%) is above WCSPH's 18.9% at this dx "
    "(speed_vs_error.md), so 0.6 does not meet issue 4's 'equal or smaller error' either. "
    "All three lose 1-2 particles through the open top at 4 m (the jet at 12 m/s upward, "
    "x 3.2-3.9 m), none through a wall. The wall times of this call are not comparable with "
    "one another: the cfl 0.4 run took 135 ms a step at 11.1 CG iterations, the cfl 0.6 run "
    "89 ms at 11.8 (the machine's speed varied during the call; `scripts/profile_isph.py` "
    "on the t = 0.5 s state gave 71-76 ms a step the same hour). So the velocity CFL "
    "does not take ISPH to 3x WCSPH on the dam break: at most 1.5x fewer steps than the case's "
    "0.4, at a larger error.",
    "",
    "Timings vary from session to session on this machine: the dx 0.02, cfl 0.2 run took "
    "41.2 s in session 12 (02:51 UTC, the speed_vs_error.md row it then had), 54.7 s at 22:57 "
    "UTC in the 3 m tank and 64.2 s here, each alone on the cores; compare rows of one call.",
]


def write(rows):
    lines = ["# ISPH time step: velocity CFL against error and cost", "",
             "Made by `python scripts/cfl_study.py` (the commands of the rows below) on the "
             "project's 2-core machine, one run at a time. Error as in speed_vs_error.md (dam break: the largest relative error of "
             "the surge front against Martin & Moyce 1952, with the gate-shifted one beside "
             "it). Stability: the criteria of sphsim/post/stability.py on the run's result "
             "file (no particle through a wall, energy without growth, ...).", "",
             *NOTES, "", "Commands of the rows:", ""]
    lines += [f"- `{c}`" for c in dict.fromkeys(r["command"] for r in rows)]
    lines += ["",
             "| case | scheme | dx [m] | cfl | steps | wall [s] | wall / simulated s | error | "
             "detail | CG its mean | AMG builds | stability | measured |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['case']} | {r['scheme']} | {r['dx']:g} | {r['cfl']:g} | "
                     f"{r['steps']} | {r['loop_s']:.1f} | {r['wall_per_sim_s']:.2f} | "
                     f"{100 * r['error']:.2f}% | {r.get('detail', '')} | "
                     f"{r.get('cg_mean', float('nan')):.1f} | {r.get('amg_builds', '-')} | "
                     f"{r['stability']} | "
                     f"{r['measured']} |")
    (DOC / "cfl_study.md").write_text("\n".join(lines) + "\n")
    STORE.write_text(json.dumps(rows, indent=1) + "\n")


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--case", default="dam_break")
    ap.add_argument("--dx", type=float, nargs="+", default=[0.02])
    ap.add_argument("--cfl", type=float, nargs="+", default=[0.2, 0.3, 0.4, 0.5])
    ap.add_argument("--scheme", default="isph")
    ap.add_argument("--set", action="append", default=[])
    ap.add_argument("--work", default=str(ROOT / "out" / "cfl_study"))
    ap.add_argument("--again", action="store_true")
    a = ap.parse_args(argv)
    from speed_vs_error import STUDY, run_child
    file, _, sets = STUDY[a.case]
    work = Path(a.work)
    work.mkdir(parents=True, exist_ok=True)
    rows = json.loads(STORE.read_text()) if STORE.exists() else []
    for dx, cfl in [(d, c) for d in a.dx for c in a.cfl]:
        key = (a.case, a.scheme, dx, cfl)
        if not a.again and any((r["case"], r["scheme"], r["dx"], r["cfl"]) == key for r in rows):
            continue
        out = str(work / f"{a.case}_{a.scheme}_{dx:g}_cfl{cfl:g}.nc")
        spec = {"case": a.case, "file": file, "scheme": a.scheme, "dx": dx, "out": out,
                "sets": sets + a.set + [f"solver.dx={dx}", f"solver.scheme={a.scheme}",
                                        f"solver.cfl={cfl}", f"output.path={out}"]
                + ([f"solver.isph.cfl={cfl}"] if a.scheme == "isph" else [])}
        print(f"running {key}", flush=True)
        row = run_child(spec)
        if row is None:
            continue
        row["cfl"] = cfl
        row.update(_criteria(out))
        row["measured"] = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())
        row["command"] = "python scripts/cfl_study.py " + " ".join(argv)
        rows = [r for r in rows if (r["case"], r["scheme"], r["dx"], r["cfl"]) != key] + [row]
        rows.sort(key=lambda r: (r["case"], r["scheme"], -r["dx"], r["cfl"]))
        write(rows)
        print(f"  {row['status']}: error {row['error']:.4g}, {row['loop_s']:.1f} s, "
              f"{row['stability']}", flush=True)
    if rows:
        write(rows)
    return 0


if __name__ == "__main__":
    sys.path.insert(0, str(ROOT / "scripts"))
    sys.exit(main())
