"""Does the sway postprocess window bias a', b'? The linear potential-flow force of sphsim's
ramped sway motion in the sized tank's depth, start-up transient included
(sphsim/finite_depth.rectangle_sway_transient), fitted over the window postprocess uses
(sphsim/post/coefficients.default_window), over each period after the ramp, and long after it;
against the steady frequency-domain a', b' at that depth. No tank ends and no layers: what is
left in a run's window beyond this is the run's, not the window's.

    python scripts/sway_window_check.py [OMEGA_PRIMES] [--out OUT.md]   (default 0.5:1.5:0.1)
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from sphsim.config import Sway  # noqa: E402
from sphsim.finite_depth import rectangle_sway, rectangle_sway_transient  # noqa: E402
from sphsim.post.coefficients import default_window, radiation_coefficients  # noqa: E402
from sphsim.sway import sizing  # noqa: E402

G, B, T = 9.81, 0.4, 0.2
MODES = 40


def check(wp: float, dx: float = 0.005) -> dict:
    s = sizing(Sway(beam=B, draft=T, omega_prime=wp), G, dx)
    w, P, ramp = s["omega"], 2 * math.pi / s["omega"], s["ramp"]
    t, F = rectangle_sway_transient(B, T, s["depth"], w, ramp, s["end_time"] + 12 * P,
                                    modes=MODES)
    steady = rectangle_sway(B, T, s["depth"], w, G, 1.0, MODES)

    def fit(win):
        r = radiation_coefficients(t, F, 1.0, w, win, 1.0, B * T, B, G)
        return (100 * (r["a_prime"] / steady["a22_prime"] - 1),
                100 * (r["b_prime"] / steady["b22_prime"] - 1))

    win = default_window(ramp, w, s["end_time"], math.inf)
    per = [fit((ramp + k * P, ramp + (k + 1.001) * P)) for k in range(6)]
    return {"omega_prime": wp, "depth": s["depth"], "window": win, "periods": (win[1] - win[0]) / P,
            "a_prime": steady["a22_prime"], "b_prime": steady["b22_prime"],
            "window_error": fit(win), "late_error": fit((s["end_time"] + 6 * P,
                                                         s["end_time"] + 11 * P)),
            "per_period": per}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("omegas", nargs="?", default="0.5:1.5:0.1")
    ap.add_argument("--out")
    a = ap.parse_args(argv)
    if ":" in a.omegas:
        lo, hi, st = map(float, a.omegas.split(":"))
        omegas = list(np.round(np.arange(lo, hi + 0.5 * st, st), 6))
    else:
        omegas = [float(v) for v in a.omegas.split(",")]
    rows = [check(wp) for wp in omegas]
    head = ("| omega' | depth [m] | a' steady | b' steady | window [s] | periods | a' error | "
            "b' error | a' error, periods 1-6 after the ramp | long after: a', b' |")
    lines = [head, "|" + "---|" * (head.count("|") - 1)]
    for r in rows:
        per = ", ".join(f"{e[0]:+.1f}" for e in r["per_period"])
        lines.append(f"| {r['omega_prime']:.1f} | {r['depth']:.3f} | {r['a_prime']:.4f} | "
                     f"{r['b_prime']:.4f} | {r['window'][0]:.2f}-{r['window'][1]:.2f} | "
                     f"{r['periods']:.1f} | {r['window_error'][0]:+.2f}% | "
                     f"{r['window_error'][1]:+.2f}% | {per} | {r['late_error'][0]:+.3f}%, "
                     f"{r['late_error'][1]:+.3f}% |")
    text = "\n".join(lines)
    print(text)
    if a.out:
        Path(a.out).write_text(
            "# The sway fit window against the start-up transient of linear potential flow\n\n"
            f"Made by `python scripts/sway_window_check.py {a.omegas} --out {a.out}`. "
            "The rectangle B = 0.4 m, T = 0.2 m in the sway sizing's depth (sphsim/sway.py), "
            "moved by sphsim's ramp (two periods) and fitted as postprocess fits "
            "(three harmonics): errors against the steady finite-depth a', b' "
            f"({MODES} modes, sphsim/finite_depth.py). 'Periods 1-6 after the ramp': one-period "
            "fits from the ramp's end; postprocess's window starts at the second.\n\n"
            + text + "\n")
    return rows


if __name__ == "__main__":
    main()
