"""Added mass of a submerged circle oscillating horizontally, against potential flow, for both
solvers: the check of the body-force measure (terms/boundary_force.py) and of each solver's
pressure field around a moving wall, on a case with an answer known in closed form.

cases/submerged_circle.yaml: a circle R = 0.2 m, its centre 0.6 m under the surface of 1.2 m
of water in a 3 m tank, moves
x = A sin(omega t), A = 0.01 m, omega = 10 rad/s, after a one-period ramp. kR = omega^2 R / g = 2
and the waves it makes carry e^{-2 k d} = 1e-5 of their deep-water energy: the force is the
inertia of the added mass of potential flow, rho pi R^2 = 125.7 kg/m (unbounded fluid; the
images of the bottom and of the surface change it by about +-5%, with opposite signs), and
the damping is nil. Each run is fitted over two periods after one more (sphsim.post.coefficients):
with the dynamic force (hydrostatic background taken out) at the step's own time, and with
the plain pair sum of the pressures for comparison. Writes docs/validation/submerged.md.

    python scripts/submerged_added_mass.py            # about 12 minutes on two cores
    python scripts/submerged_added_mass.py --quick    # the dx = 0.04 m rows only
"""

from __future__ import annotations

import math
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from sphsim.config import load_case  # noqa: E402
from sphsim.post.coefficients import radiation_coefficients  # noqa: E402
from sphsim.post.result import open_result  # noqa: E402
from sphsim.simulation import Simulation  # noqa: E402

DOCS = ROOT / "docs" / "validation"
OMEGA, A, R = 10.0, 0.01, 0.2
T = 2 * math.pi / OMEGA
CASE = ROOT / "cases" / "submerged_circle.yaml"
RUNS = [  # (label, scheme, dx, overrides)
    ("ISPH, defaults", "isph", 0.04, []),
    ("ISPH, density-invariant weight 1, laminar viscosity", "isph", 0.04,
     ["solver.isph.density_invariant=1.0", "physics.viscosity.model=laminar"]),
    ("WCSPH, defaults", "wcsph", 0.04, []),
    ("WCSPH, hydrostatic split (split_onset 0)", "wcsph", 0.04,
     ["physics.hydrostatic_split=true", "physics.split_onset=0"]),
    ("WCSPH, hydrostatic split, default onset 4h", "wcsph", 0.04,
     ["physics.hydrostatic_split=true"]),
    ("WCSPH, hydrostatic split (onset 0), laminar viscosity", "wcsph", 0.04,
     ["physics.hydrostatic_split=true", "physics.split_onset=0", "physics.viscosity.model=laminar"]),
    ("ISPH, defaults", "isph", 0.02, []),
    ("ISPH, density-invariant weight 1", "isph", 0.02, ["solver.isph.density_invariant=1.0"]),
    ("ISPH, density-invariant weight 1, laminar viscosity", "isph", 0.02,
     ["solver.isph.density_invariant=1.0", "physics.viscosity.model=laminar"]),
    ("ISPH, as above, half the time step (solver.cfl_force=0.125)", "isph", 0.02,
     ["solver.isph.density_invariant=1.0", "physics.viscosity.model=laminar",
      "solver.cfl_force=0.125"]),
    ("WCSPH, defaults", "wcsph", 0.02, []),
    ("WCSPH, hydrostatic split (split_onset 0)", "wcsph", 0.02,
     ["physics.hydrostatic_split=true", "physics.split_onset=0"]),
    ("WCSPH, hydrostatic split, default onset 4h", "wcsph", 0.02,
     ["physics.hydrostatic_split=true"]),
    ("WCSPH, hydrostatic split (onset 0), alpha = 0.03", "wcsph", 0.02,
     ["physics.hydrostatic_split=true", "physics.split_onset=0", "physics.viscosity.alpha=0.03"]),
    ("WCSPH, hydrostatic split (onset 0), laminar viscosity", "wcsph", 0.02,
     ["physics.hydrostatic_split=true", "physics.split_onset=0", "physics.viscosity.model=laminar"]),
]


def fit(t, F):
    r = radiation_coefficients(t, F, A, OMEGA, (2 * T, 4 * T))
    return r["a"], r["b"]


def main(quick: bool):
    a_ref = 1000.0 * math.pi * R * R
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for k, (label, scheme, dx, over) in enumerate(RUNS):
            if quick and dx < 0.04:
                continue
            out = Path(tmp) / f"run{k}.nc"
            case = load_case(CASE, [f"solver.scheme={scheme}", f"solver.dx={dx}",
                                    f"output.path={out}", *over])
            t0 = time.time()
            res = Simulation(case).run()
            wall = time.time() - t0
            r = open_result(out)
            s = r.series
            tf = s["force_time"].values if "force_time" in s else s["time"].values
            visc = s["force_viscous_x_body"].values
            a, b = fit(tf, s["force_dynamic_x_body"].values + visc)
            a0, b0 = fit(s["time"].values, s["force_pressure_x_body"].values + visc)
            steps = int(s["step"].values[-1])
            r.close()
            rows.append((label, scheme, dx, a, b, a0, b0, steps, wall, res.status))
            print(f"{label} dx {dx}: a = {a:.1f} ({a / a_ref - 1:+.1%}), b = {b:.1f}; "
                  f"pair sum a = {a0:.1f}, b = {b0:.1f}; {steps} steps, {wall:.0f} s")
    cmd = "python scripts/submerged_added_mass.py" + (" --quick" if quick else "")
    lines = [
        "# Added mass of a submerged oscillating circle: both solvers against potential flow",
        "",
        f"Made by `{cmd}` (the case: cases/submerged_circle.yaml). A circle "
        "R = 0.2 m, centre 0.6 m under the surface of 1.2 m of water (tank 3 m), "
        "x = 0.01 sin(10 t) after a one-period ramp, fitted over t = 2T..4T. Reference: "
        f"a = rho pi R^2 = {a_ref:.1f} kg/m (unbounded fluid; the bottom's and the surface's "
        "images move it by about +-5%, opposite ways), b = 0 (the radiated waves carry "
        "e^(-2kd) = 1e-5 of a surface body's). 'dynamic': the force with the still-water "
        "hydrostatic pressure taken out of every pair, fitted at the step's own time "
        "(force_time, ISPH); 'pair sum': the plain symmetric pair sum of the pressures, fitted "
        "at the row's time, as sway results were fitted before. 'hydrostatic split' "
        "(physics.hydrostatic_split, WCSPH): a reference hydrostatic pressure taken out of the "
        "pair terms of the momentum equation and its gradient added exactly (with split_onset "
        "0 the still-water pressure itself; by default it rises from zero at the level over "
        "4h and leaves rho |g| 2h in the pair terms below), so the zeroth-order "
        "error of the symmetric form where the fluid particles sit unevenly against the body "
        "no longer multiplies the 6 kPa background (solvers/wcsph.py make_rates). Wall time "
        "as measured on the two-core machine.",
        "",
        "| run | dx [m] | a [kg/m] (dynamic) | a error | b [kg/(m s)] (dynamic) | b / (a omega) "
        "| a (pair sum) | b (pair sum) | steps | wall [s] | status |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for label, scheme, dx, a, b, a0, b0, steps, wall, status in rows:
        lines.append(f"| {label} | {dx:g} | {a:.1f} | {a / a_ref - 1:+.1%} | {b:.1f} | "
                     f"{b / (a * OMEGA):.3f} | {a0:.1f} | {b0:.1f} | {steps} | {wall:.0f} | "
                     f"{status} |")
    DOCS.mkdir(parents=True, exist_ok=True)
    (DOCS / "submerged.md").write_text("\n".join(lines) + "\n")
    print(f"wrote {DOCS / 'submerged.md'}")


if __name__ == "__main__":
    main("--quick" in sys.argv)
