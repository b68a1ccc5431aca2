"""What a sway run's force keeps beyond postprocess's fit (the mean and three harmonics over its
window), and how much of it the fit's a' takes up: the residual's size against the first
harmonic, its part below 1.5 omega, its autocorrelation from one series row to the next, and
how far a' and b' move when a sinusoid at a fraction of omega is fitted with the harmonics
(what that part of the residual leaks into them over the window; over whole periods 0.6 and 0.8
omega leak nothing in a five-period window, 0.7 and 0.75 do).

    python scripts/sway_residual.py RESULT.nc [RESULT.nc ...] [--extra 0.5,0.6,0.7,0.75,0.8]

docs/validation/sway.md, session 32: at dx 0.005 the residual is 5-8% of the first harmonic,
1.5-2.6% of it below 1.5 omega, and a 0.7 omega sinusoid moves a' by 2% at omega' 1.0, 5-7%
at 1.3.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from sphsim.post.coefficients import sway_analysis, sway_force  # noqa: E402
from sphsim.post.result import open_result  # noqa: E402

HARMONICS = 3


def _design(t, omega, extra):
    cols = [np.ones_like(t)]
    for k in range(1, HARMONICS + 1):
        cols += [np.sin(k * omega * t), np.cos(k * omega * t)]
    for e in extra:
        cols += [np.sin(e * omega * t), np.cos(e * omega * t)]
    return np.array(cols).T


def analyse(path, extra):
    res = open_result(path)
    try:
        r = sway_analysis(res)[0]
        body = next(b for b in res.case.boundaries if b.name == r["body"])
        w = body.motion.omega
        t, F, _ = sway_force(res.series, body.name)
    finally:
        res.close()
    t0, t1 = r["window"]
    m = (t >= t0) & (t <= t1)
    tt, FF = t[m], F[m]
    M = _design(tt, w, [])
    c, *_ = np.linalg.lstsq(M, FF, rcond=None)
    amp = math.hypot(c[1], c[2])
    e = FF - M @ c
    E = np.fft.rfft(e)
    fr = np.fft.rfftfreq(e.size, np.diff(tt).mean()) * 2 * math.pi / w
    slow = np.fft.irfft(np.where(fr < 1.5, E, 0), e.size)
    ec = e - e.mean()
    acf = [float(np.dot(ec[:-k], ec[k:]) / np.dot(ec, ec)) for k in (1, 2, 3, 6)]
    print(f"{path}: a' {r['a_prime']:.4f} b' {r['b_prime']:.4f}, window {t0:.2f}-{t1:.2f} s "
          f"({(t1 - t0) * w / (2 * math.pi):.1f} periods, {m.sum()} rows)")
    print(f"  residual {e.std() / amp:.3f} of the first harmonic, below 1.5 omega "
          f"{slow.std() / amp:.3f}; autocorrelation at 1, 2, 3, 6 rows "
          + ", ".join(f"{v:.2f}" for v in acf))
    for x in extra:
        cx, *_ = np.linalg.lstsq(_design(tt, w, [x]), FF, rcond=None)
        size = math.hypot(cx[-2], cx[-1]) / amp
        print(f"  with {x:g} omega fitted too: a' x {cx[1] / c[1]:.3f}, b' x {cx[2] / c[2]:.3f} "
              f"(that sinusoid {size:.3f} of the first harmonic)")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("results", nargs="+")
    ap.add_argument("--extra", default="0.5,0.6,0.7,0.75,0.8")
    a = ap.parse_args(argv)
    extra = [float(v) for v in a.extra.split(",") if v]
    for p in a.results:
        analyse(p, extra)


if __name__ == "__main__":
    main()
