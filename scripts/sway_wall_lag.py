"""How closely the water beside a swaying rectangle follows it, two ways, in bands of dx from
each side, over the snapshots in the coefficient window, each as a complex ratio to the body's
motion (in-phase part and quadrature, negative when the water lags) beside the eigenfunction
potential's at the tank's depth (sphsim/finite_depth.py):
- displacement: the particles in the band at the window's first snapshot, followed (snapshots
  are in particle-id order): the first harmonic of their x against the body's;
- velocity: the first harmonic of the mean horizontal velocity of whatever particles are in the
  band at each snapshot, against the body's velocity.
The step moves a particle by dt u^(n+1) (ISPH, solvers/isph.py), so the velocity a snapshot holds
is the mean over the step that ended there and reads about omega dt / 2 late beside the
particles' own motion; the displacement is the measure of whether the water keeps up.

    python scripts/sway_wall_lag.py RESULT.nc [RESULT.nc ...] [--bands 0,1,2,3,5]

The run needs snapshots a few times a period (`--set output.snapshot_interval=...`, 16 a period
or more). Heights: from 2 dx above the keel to 4 dx below the still level (--margins), away
from the corners and the contact line. docs/validation/sway.md, session 33: at omega' 1.0, dx 0.005
the velocity reads 0.04-0.045 rad beyond the potential, the displacement 0.003-0.006 in the
first band.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from sphsim.finite_depth import rectangle_sway_field  # noqa: E402
from sphsim.post.coefficients import sway_analysis  # noqa: E402
from sphsim.post.result import open_result  # noqa: E402
from sphsim.post.waves import harmonic_fit  # noqa: E402


def _phasor(t, f, omega):
    """The complex amplitude c of f = Re(c e^(i omega t)) + mean + second harmonic."""
    _, cos, sin, _ = harmonic_fit(t, f, omega, 2)
    return complex(cos[0], -sin[0])


def analyse(path, edges, margins=(2.0, 4.0)):
    res = open_result(path)
    try:
        r = sway_analysis(res)[0]
        case = res.case
        body = next(b for b in case.boundaries if b.name == r["body"])
        if body.shape != "rectangle":
            raise SystemExit(f"{path}: the potential beside it is the rectangle's only")
        omega, beam, draft, depth = body.motion.omega, r["beam"], r["draft"], r["depth"]
        dx = float(case.solver.dx)
        level = max(b.y[1] for b in case.fluid)
        snaps = res.snapshots
        t = snaps["time"].values
        t0, t1 = r["window"]
        keep = np.flatnonzero((t >= t0) & (t <= t1))
        if keep.size < 8:
            raise SystemExit(f"{path}: {keep.size} snapshots in the window {t0:.3g}-{t1:.3g} s; "
                             "run it with output.snapshot_interval a sixteenth of a period")
        names = str(snaps.attrs["tags"]).split(",")
        tag = snaps["tag"].values
        on_body = tag == names.index(body.name)
        water = tag == names.index(case.fluid[0].name)
        x_rest = snaps["x"][0].values[on_body].mean()
        centre = 0.5 * (body.x[0] + body.x[1])
        lo, hi = -draft + margins[0] * dx, -margins[1] * dx
        if lo >= hi:
            raise SystemExit(f"{path}: no height between {margins[0]:g} dx above the keel and "
                             f"{margins[1]:g} dx below the level at dx {dx:g} (--margins)")
        shift = np.empty(keep.size)
        speeds = np.full((2, len(edges) - 1, keep.size), np.nan)
        moves = np.full((2, len(edges) - 1, keep.size), np.nan)
        tracked = {}
        for n, k in enumerate(keep):
            x = snaps["x"][k].values
            y = snaps["y"][k].values - level
            u = snaps["u"][k].values
            shift[n] = x[on_body].mean() - x_rest
            rows = water & (y > lo) & (y < hi)
            for s, side in enumerate((1.0, -1.0)):
                gap = side * (x - centre - shift[n]) - 0.5 * beam
                for b in range(len(edges) - 1):
                    m = rows & (gap > edges[b] * dx) & (gap <= edges[b + 1] * dx)
                    if m.any():
                        speeds[s, b, n] = u[m].mean()
                    if n == 0:
                        tracked[s, b] = np.flatnonzero(m)
                    if tracked[s, b].size:
                        moves[s, b, n] = x[tracked[s, b]].mean()
        dt = float(np.median(res.series["dt"].values))
    finally:
        res.close()
    tt = t[keep]
    xb = _phasor(tt, shift, omega)
    ub = 1j * omega * xb  # the body's velocity phasor
    ys = np.linspace(lo, hi, 25)
    rows = []
    for b in range(len(edges) - 1):
        xm = 0.5 * beam + 0.5 * (edges[b] + edges[b + 1]) * dx
        e = 1e-6 * beam
        dphi = (rectangle_sway_field(beam, draft, depth, omega, np.full(ys.size, xm + e), ys)
                - rectangle_sway_field(beam, draft, depth, omega, np.full(ys.size, xm - e), ys))
        dphi = (dphi / (2 * e)).mean()
        pot = complex(dphi.real, -dphi.imag)  # u = U (Re phi_x cos + Im phi_x sin)
        sph = [_phasor(tt, speeds[s, b], omega) / ub for s in range(2)]
        dis = [_phasor(tt, moves[s, b], omega) / xb for s in range(2)]
        rows.append({"band": f"{edges[b]:g}-{edges[b + 1]:g}", "right": sph[0], "left": sph[1],
                     "right_x": dis[0], "left_x": dis[1], "potential": pot})
    return {"path": str(path), "dx": dx, "omega": omega, "depth": depth, "dt": dt,
            "snapshots": int(keep.size), "amplitude": abs(xb), "rows": rows}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("results", nargs="+")
    ap.add_argument("--bands", default="0,1,2,3,5", help="band edges in dx from the side")
    ap.add_argument("--margins", default="2,4",
                    help="dx above the keel, dx below the still level: the heights kept")
    a = ap.parse_args(argv)
    edges = [float(v) for v in a.bands.split(",")]
    margins = tuple(float(v) for v in a.margins.split(","))
    for p in a.results:
        out = analyse(p, edges, margins)
        print(f"{out['path']}: dx {out['dx']:g} m, omega {out['omega']:.4g} rad/s, depth "
              f"{out['depth']:.4g} m, {out['snapshots']} snapshots, body amplitude "
              f"{out['amplitude']:.5g} m, median dt {out['dt']:.4g} s (omega dt "
              f"{out['omega'] * out['dt']:.4f})")
        print("| band [dx] | potential | displacement, right | left | lag beyond the potential "
              "[rad] | velocity, right | left | lag beyond the potential [rad] |")
        print("|---|---|---|---|---|---|---|---|")

        def z(c):
            return f"{c.real:.4f} {c.imag:+.4f}i"
        for r in out["rows"]:
            P = r["potential"]
            lag_x = P.imag - 0.5 * (r["right_x"].imag + r["left_x"].imag)
            lag_u = P.imag - 0.5 * (r["right"].imag + r["left"].imag)
            print(f"| {r['band']} | {z(P)} | {z(r['right_x'])} | {z(r['left_x'])} | {lag_x:.4f} "
                  f"| {z(r['right'])} | {z(r['left'])} | {lag_u:.4f} |")


if __name__ == "__main__":
    main()
