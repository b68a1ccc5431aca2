"""a', b' of a sway run fitted over one period at a time, sliding by a quarter period from the
end of the ramp to the end of the run: what the postprocess window averages, as it evolves.

    python scripts/sway_sliding_fit.py RESULT.nc [RESULT.nc ...] [--step 0.25]

Steady radiation gives flat rows; anything that comes and goes (waves returned by the
tank's ends, the start-up transient, slower wander) shows as a drift or a beat of a' and b'
through the run. At omega' 1.0 every run wanders by about +- 0.01 in a' over two or three
periods (docs/validation/sway.md, session 29). Each fit is postprocess's own
(sphsim/post/coefficients.radiation_coefficients, three harmonics) on the force postprocess
fits (dynamic pressure plus viscous part)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from sphsim.post.coefficients import radiation_coefficients, sway_analysis, sway_force  # noqa: E402
from sphsim.post.result import open_result  # noqa: E402


def sliding(path: str, step: float = 0.25):
    """(t - ramp) / period, a', b' of each one-period fit, and the run's postprocess summary."""
    res = open_result(path)
    try:
        base = sway_analysis(res)[0]
        t, F, _ = sway_force(res.series, base["body"])
        mo = res.case.boundaries[0].motion
        period = 2 * np.pi / mo.omega
        rows = []
        t0 = mo.ramp
        while t0 + period <= t[-1] + 1e-9:
            q = radiation_coefficients(t, F, mo.amplitude, mo.omega, (t0, t0 + period + 1e-9),
                                       res.case.physics.rho0, base["beam"] * base["draft"],
                                       base["beam"], res.case.g)
            rows.append(((t0 - mo.ramp) / period, q["a_prime"], q["b_prime"]))
            t0 += step * period
        return np.array(rows), base
    finally:
        res.close()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("results", nargs="+")
    ap.add_argument("--step", type=float, default=0.25, help="slide, in periods")
    a = ap.parse_args()
    for path in a.results:
        rows, base = sliding(path, a.step)
        ref = base.get("a_prime_finite_depth", float("nan"))
        print(f"{path}: window {base['window'][0]:.3f}-{base['window'][1]:.3f} s, a' "
              f"{base['a_prime']:.4f} (tank-depth reference {ref:.4f}), b' {base['b_prime']:.4f}")
        print("  (t - ramp) / T " + " ".join(f"{x:6.2f}" for x in rows[:, 0]))
        print("  a'             " + " ".join(f"{x:6.3f}" for x in rows[:, 1]))
        print("  b'             " + " ".join(f"{x:6.3f}" for x in rows[:, 2]))


if __name__ == "__main__":
    main()
