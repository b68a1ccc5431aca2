"""Which time does a sway run's force belong to? The coefficients of each result read at the
recorded force time and half a step earlier (sway_analysis: a_prime_half_step_earlier), against
the reference at the tank's depth, in one markdown table; runs at two steps of the same case
tell which reading is consistent (a reading whose a' moves with the step carries a time error).

    python scripts/sway_force_timing.py OUT.md LABEL=RESULT.nc [LABEL=RESULT.nc ...]

docs/validation/sway.md, session 34.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from sphsim.post.coefficients import sway_analysis  # noqa: E402
from sphsim.post.result import open_result  # noqa: E402


def row(label: str, path: str) -> str:
    res = open_result(path)
    try:
        r = sway_analysis(res)[0]
        dx = res.case.solver.dx
    finally:
        res.close()
    ra = r.get("a_prime_finite_depth", r["a_prime_potential"])
    rb = r.get("b_prime_finite_depth", r["b_prime_potential"])
    n = 2 * math.pi / (r["omega"] * r["step"])
    a0, a1 = r["a_prime"], r["a_prime_half_step_earlier"]
    b0, b1 = r["b_prime"], r["b_prime_half_step_earlier"]
    return (f"| {label} | {r['omega_prime']:.2f} | {dx:g} | {r['step']:.2e} | {n:.0f} | "
            f"{a0:.4f} ± {r['a_prime_scatter']:.4f} | {a0 / ra - 1:+.1%} | {a1:.4f} | "
            f"{a1 / ra - 1:+.1%} | {ra:.4f} | {b0:.4f} | {b0 / rb - 1:+.1%} | {b1:.4f} | "
            f"{b1 / rb - 1:+.1%} | {rb:.4f} |")


def main(argv):
    out, runs = Path(argv[0]), [a.split("=", 1) for a in argv[1:]]
    lines = ["# Sway force timing: the coefficients read at the recorded time and half a step "
             "earlier", "",
             f"Made by `python scripts/sway_force_timing.py {' '.join(argv)}`. Reference: the "
             "rectangle at the tank's depth (sphsim/finite_depth.py). 'recorded': the force "
             "fitted at the time the solver records for it (ISPH: force_time, the start of its "
             "step); 'earlier': half a step earlier. Steps a period: 2 pi / (omega dt).", "",
             "| run | omega' | dx | dt [s] | steps a period | a' recorded | error | a' earlier | "
             "error | a' reference | b' recorded | error | b' earlier | error | b' reference |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    lines += [row(label, path) for label, path in runs]
    out.write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main(sys.argv[1:])
