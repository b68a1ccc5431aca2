"""When does ISPH's load on a moving body belong? The submerged circle of
cases/submerged_circle.yaml (pure inertia: b = 0 in potential flow, its waves e^(-2kd) = 1e-5
weak) at dx 0.02 m, ISPH with the sway block's density-invariant weight 1 and water's
viscosity, at three steps (and with the weight 0 at two), fitted with the dynamic force read c
steps before its recorded time (force_time, the start of the step) for c = 0, 1/4, 1/2, 3/4,
1. A reading whose damping is nil at every step is the time the load belongs to.

    python scripts/submerged_force_timing.py     # five runs, about 70 s of one core in all

Writes docs/validation/submerged_force_timing.md (docs/validation/sway.md, session 34).
"""

from __future__ import annotations

import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(Path(__file__).resolve().parent))

from sphsim.config import load_case  # noqa: E402
from sphsim.post.coefficients import force_step, radiation_coefficients  # noqa: E402
from sphsim.post.result import open_result  # noqa: E402
from sphsim.simulation import Simulation  # noqa: E402
from submerged_added_mass import A, CASE, OMEGA, T  # noqa: E402

SHIFTS = (0.0, 0.25, 0.5, 0.75, 1.0)
BASE = ["solver.scheme=isph", "solver.dx=0.02", "physics.viscosity.model=laminar"]
RUNS = [("weight 1", ["solver.isph.density_invariant=1.0"]),
        ("weight 1, half the step", ["solver.isph.density_invariant=1.0", "solver.cfl_force=0.125"]),
        ("weight 1, a quarter of the step", ["solver.isph.density_invariant=1.0",
                                             "solver.cfl_force=0.0625"]),
        ("weight 0", ["solver.isph.density_invariant=0.0"]),
        ("weight 0, half the step", ["solver.isph.density_invariant=0.0", "solver.cfl_force=0.125"])]


def main():
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for k, (label, over) in enumerate(RUNS):
            out = Path(tmp) / f"run{k}.nc"
            case = load_case(CASE, [*BASE, f"output.path={out}", *over])
            t0 = time.time()
            Simulation(case, overwrite=True).run()
            wall = time.time() - t0
            r = open_result(out)
            s = r.series
            dt = force_step(s)
            F = s["force_dynamic_x_body"].values + s["force_viscous_x_body"].values
            fits = [radiation_coefficients(s["force_time"].values - c * dt, F, A, OMEGA,
                                           (2 * T, 4 * T)) for c in SHIFTS]
            r.close()
            rows.append((label, dt, fits, wall))
            print(label, dt, [(round(f["a"], 1), round(f["b"], 1)) for f in fits], flush=True)
    lines = ["# ISPH's load on a submerged oscillating circle read at shifted times", "",
             "Made by `python scripts/submerged_force_timing.py` (cases/submerged_circle.yaml, "
             "R = 0.2 m, x = 0.01 sin(10 t), dx 0.02 m, ISPH, water's viscosity; fitted over "
             "t = 2T..4T). The force is read c steps before the time ISPH records for it "
             "(force_time, the start of its step). Potential flow: a = rho pi R^2 = 125.7 kg/m "
             "within the images' +-5%, b = 0. b / (a omega) is the phase error in radians.", "",
             "| run | dt [s] | " + " | ".join(f"b, c = {c:g} [kg/(m s)]" for c in SHIFTS)
             + " | b / (a omega), c = 0 | c = 1/2 | a, c = 0 [kg/m] | wall [s] |",
             "|---|---|" + "---|" * len(SHIFTS) + "---|---|---|---|"]
    for label, dt, fits, wall in rows:
        a0 = fits[0]["a"]
        lines.append(f"| {label} | {dt:.2e} | " + " | ".join(f"{f['b']:.1f}" for f in fits)
                     + f" | {fits[0]['b'] / (a0 * OMEGA):.4f} | "
                     f"{fits[2]['b'] / (fits[2]['a'] * OMEGA):+.4f} | {a0:.1f} | {wall:.0f} |")
    path = ROOT / "docs" / "validation" / "submerged_force_timing.md"
    path.write_text("\n".join(lines) + "\n")
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
