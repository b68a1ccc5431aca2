"""Table of sway results against the potential-flow reference: a', b', their cycle-to-cycle
scatter, the mean vertical force over the window against the buoyancy rho g B T, and the cost.

    python scripts/sway_report.py RESULT.nc [RESULT.nc ...] [--label TEXT ...] \
        [--out docs/validation/sway.md]

Each result is a run of cases/sway_rectangle.yaml (or a sweep point); --label, given once per
result, says what differs in it (the commands that made them belong in the labels).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from sphsim.post.coefficients import sway_analysis  # noqa: E402
from sphsim.post.result import open_result  # noqa: E402


def row(path, label):
    r = open_result(path)
    try:
        (s,) = sway_analysis(r)
        ser = r.series
        t = ser["time"].values
        body = s["body"]
        m = (t >= s["window"][0]) & (t <= s["window"][1])
        fy = ser[f"force_pressure_y_{body}"].values + ser[f"force_viscous_y_{body}"].values
        area = (0.5 * np.pi * (0.5 * s["beam"]) ** 2 if s.get("section") == "circle"
                else s["beam"] * s["draft"])
        buoy = r.case.physics.rho0 * r.case.g * area
        wall = float(ser["wall_time"].values[-1])
        return (f"| {label} | {r.case.solver.scheme} | {r.case.solver.dx:g} | "
                f"{r.snapshots.sizes['particle']} | {int(ser['step'].values[-1])} | {wall:.0f} | "
                f"{s['omega_prime']:.3f} | {s['a_prime']:.3f} ± {s['a_prime_scatter']:.3f} | "
                f"{s['a_prime_potential']:.3f} | {s['b_prime']:.3f} ± {s['b_prime_scatter']:.3f} | "
                f"{s['b_prime_potential']:.3f} | "
                f"{(s['b_prime'] / s['b_prime_potential'] - 1):+.1%} | {s['cycles']} | "
                f"{float(np.mean(fy[m])) / buoy:.3f} |")
    finally:
        r.close()


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("results", nargs="+")
    ap.add_argument("--label", action="append", default=[])
    ap.add_argument("--out", default=str(ROOT / "docs" / "validation" / "sway.md"))
    ap.add_argument("--note", action="append", default=[])
    a = ap.parse_args(argv)
    labels = a.label + [Path(p).stem for p in a.results[len(a.label):]]
    lines = ["# Forced sway: the B/T = 2 rectangle (cases/sway_rectangle.yaml) and the "
             "half-immersed circle (cases/sway_circle.yaml)", "",
             "Made by `python scripts/sway_report.py " + " ".join(sys.argv[1:]) + "`. "
             "Reference: Frank close-fit potential flow, deep water (sphsim/potential.py). "
             "± is the standard deviation of the per-cycle fits; Fy / rho g B T is the mean "
             "vertical force over the window against the buoyancy. Wall time as measured "
             "(see the notes for runs that shared the cores).", "",
             "| run | scheme | dx [m] | particles | steps | wall [s] | omega' | a' | a' potential "
             "| b' | b' potential | b' error | cycles | Fy / rho g B T |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    lines += [row(p, lab) for p, lab in zip(a.results, labels)]
    if a.note:
        lines += [""] + [f"- {n}" for n in a.note]
    Path(a.out).write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
