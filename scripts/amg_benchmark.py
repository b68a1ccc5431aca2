"""ISPH pressure solve: pyamg smoothed aggregation against Ruge-Stuben, and the two hierarchy
rebuild policies, on the dam break and the wave tank. Writes docs/validation/amg.md.

For each run: CG iterations per step, hierarchy builds, set-up and solve time per step, and
the loop's wall time per simulated second (JIT and set-up apart).

    python scripts/amg_benchmark.py [--out docs/validation/amg.md]
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from sphsim.config import load_case  # noqa: E402
from sphsim.post.result import open_result  # noqa: E402
from sphsim.simulation import Simulation  # noqa: E402

CASES = [("dam_break.yaml", ["solver.dx=0.02", "solver.end_time=1.0"]),
         ("wave_tank.yaml", ["solver.dx=0.01", "solver.end_time=2.0"])]
AMGS = ("smoothed_aggregation", "ruge_stuben")
POLICIES = ("cost", "iterations")


def run(case_file, overrides, tmp):
    out = Path(tmp) / "amg.nc"
    case = load_case(ROOT / "cases" / case_file, ["solver.scheme=isph", f"output.path={out}"]
                     + overrides)
    res = Simulation(case, overwrite=True).run()
    r = open_result(out)
    s = r.series
    steps = max(res.steps, 1)
    row = {"case": case.name, "dx": case.solver.dx, "particles": res.n_particles,
           "steps": res.steps, "status": res.status,
           "its_mean": float(s["ppe_iterations"].values[1:].mean()),
           "its_max": float(s["ppe_iterations"].values[1:].max()),
           "builds": int(s["ppe_rebuilds"].values[-1]),
           "setup_ms": 1e3 * float(s["ppe_setup_time"].values[-1]) / steps,
           "solve_ms": 1e3 * float(s["ppe_solve_time"].values[-1]) / steps,
           "step_ms": 1e3 * res.wall / steps,
           "wall_per_sim_s": res.wall / max(res.t, 1e-12)}
    r.close()
    return row


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default=str(ROOT / "docs" / "validation" / "amg.md"))
    a = ap.parse_args(argv)
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for case_file, over in CASES:
            for amg in AMGS:
                for pol in POLICIES:
                    row = run(case_file, over + [f"solver.isph.amg={amg}",
                                                 f"solver.isph.rebuild={pol}"], tmp)
                    row.update(amg=amg, rebuild=pol)
                    rows.append(row)
                    print(json.dumps(row), flush=True)
    lines = ["# ISPH pressure solve: AMG kind and rebuild policy", "",
             f"Made by `python scripts/amg_benchmark.py {' '.join(sys.argv[1:])}` on the "
             "project's 2-core machine (one run each; repeated runs differ by about 10% in "
             "wall time on this machine). Times per step; wall per simulated second is the "
             "run loop's.", "",
             "| case | dx [m] | particles | amg | rebuild | steps | CG its mean / max | builds "
             "| set-up [ms/step] | solve [ms/step] | step [ms] | wall / simulated s |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['case']} | {r['dx']:g} | {r['particles']} | {r['amg']} | "
                     f"{r['rebuild']} | {r['steps']} | {r['its_mean']:.1f} / {r['its_max']:.0f} "
                     f"| {r['builds']} | {r['setup_ms']:.1f} | {r['solve_ms']:.1f} | "
                     f"{r['step_ms']:.0f} | {r['wall_per_sim_s']:.1f} s |")
    Path(a.out).write_text("\n".join(lines) + "\n")
    print("wrote", a.out)


if __name__ == "__main__":
    main()
