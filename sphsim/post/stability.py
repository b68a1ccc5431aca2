"""Stability criteria of a finished run, read from its result file.

Each criterion is a number, its limit and a verdict, so a hard case (a long still-water run,
a dam-break impact, steep waves, large-amplitude sway) can be checked automatically:

- status: the run finished (a run stopped by the health check fails here with its diagnosis);
- finite: no NaN or infinite value in any snapshot field of a live particle or in the series;
- lost: no particle left the domain (particles_lost stays 0);
- outside: no fluid particle beyond the outermost boundary particles of its frame;
- penetration: no fluid particle deeper than dx/2 inside a wall, a body (at its prescribed
  position in that frame) or behind the piston, in any snapshot;
- mass: the total mass is conserved to round-off and the fluid particle count is constant;
- energy: E(t) - E(0) - W(t) <= 1% of M g d, with E kinetic plus potential energy, W the work
  the moving boundaries did on the fluid (integral of the recorded power; 0 without moving
  boundaries) and d the fluid depth; damping layers and viscosity only remove energy, so any
  growth beyond the input is spurious (compression energy of WCSPH is not counted in E);
- dt: the smallest step stays above the health check's floor (solver.dt_floor_fraction of the
  first step);
- still water only (no wavemaker, no moving body, one flat fluid top): the largest speed stays
  below 1% of sqrt(g d) over the whole run ("still speed") and after the start-up, two crossing
  times L / sqrt(g d) ("settled speed"), and the free surface (top fluid particle of each 2h-wide column, 2h away
  from the side walls) stays flat within dx/4 at every snapshot, and no two fluid particles
  come closer than dx/2 in any snapshot ("spacing": the clustering and pairing that shifting
  is there to prevent; Lind et al. 2012).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..particles import FLUID, LOST

ENERGY_TOL = 0.01
STILL_SPEED_TOL = 0.01
FLAT_TOL = 0.25  # of dx
SPACING_TOL = 0.5  # of dx


@dataclass
class Criterion:
    name: str
    value: float
    limit: float
    passed: bool
    detail: str

    def format(self) -> str:
        return f"{'ok  ' if self.passed else 'FAIL'} {self.name:<12} {self.detail}"


def is_still_water(case) -> bool:
    """No wavemaker, no moving boundary, fluid blocks with one common flat top over the tank."""
    if case.wavemaker is not None or any(b.motion.type != "fixed" for b in case.boundaries):
        return False
    if case.sway is not None:
        return False
    tops = {round(b.y[1], 12) for b in case.fluid}
    x0 = min(b.x[0] for b in case.fluid)
    x1 = max(b.x[1] for b in case.fluid)
    return len(tops) == 1 and x0 <= 1e-9 and x1 >= case.domain.length - 1e-9


def _solids(case):
    """The solids fluid may not enter, as a function of time t giving (kind, params, rotation)
    for each: half-planes of the walls, bodies at their prescribed place, the piston; the
    rotation (centre, angle) of a rolling body, its params then at rest. The kinematics are
    built once, not per frame."""
    from ..motion import boundary_kinematics
    from ..scene import resolve_wavemaker
    L = case.domain.length
    walls = []
    if "left" in case.domain.walls:
        walls.append(("box", (-np.inf, 0.0, -np.inf, np.inf), None))
    if "right" in case.domain.walls:
        walls.append(("box", (L, np.inf, -np.inf, np.inf), None))
    if "bottom" in case.domain.walls:
        walls.append(("box", (-np.inf, np.inf, -np.inf, 0.0), None))
    bodies = [(b, boundary_kinematics(b)) for b in case.boundaries]
    wm = resolve_wavemaker(case)
    piston = wm.kinematics() if wm is not None else None

    def at(t):
        out = list(walls)
        for b, kin in bodies:
            d = kin(t)[0] if b.motion.type != "fixed" else np.zeros(2)
            rot = (kin.centre, kin.series(t)[0]) if kin.rolls else None
            if b.shape == "circle":
                out.append(("circle", (0.5 * (b.x[0] + b.x[1]) + d[0],
                                       0.5 * (b.y[0] + b.y[1]) + d[1], 0.5 * (b.x[1] - b.x[0])),
                            rot))
            else:
                out.append(("box", (b.x[0] + d[0], b.x[1] + d[0], b.y[0] + d[1], b.y[1] + d[1]),
                            rot))
        if piston is not None:
            out.append(("box", (-np.inf, wm.x + piston(t)[0][0], -np.inf, np.inf), None))
        return out

    return at


def _inside(x, y, solids, tol):
    hit = np.zeros(x.size, bool)
    for kind, s, rot in solids:
        px, py = x, y
        if rot is not None:  # back to the body's frame at rest: rotate by -theta about c
            (xc, yc), th = rot
            c, sn = np.cos(th), np.sin(th)
            px = xc + c * (x - xc) + sn * (y - yc)
            py = yc - sn * (x - xc) + c * (y - yc)
        if kind == "box":
            a0, a1, b0, b1 = s
            hit |= (px > a0 + tol) & (px < a1 - tol) & (py > b0 + tol) & (py < b1 - tol)
        else:
            xc, yc, R = s
            hit |= np.hypot(px - xc, py - yc) < R - tol
    return hit


def _surface_spread(x, y, case) -> float:
    w, L = 2.0 * case.h, case.domain.length
    keep = (x > w) & (x < L - w)
    if not keep.any():
        return 0.0
    nb = max(int((L - 2 * w) // w), 1)  # equal bins at least 2h wide: none without a top
    col = np.minimum(((x[keep] - w) / ((L - 2 * w) / nb)).astype(np.int64), nb - 1)
    top = np.full(nb, -np.inf)
    np.maximum.at(top, col, y[keep])
    top = top[np.isfinite(top)]
    return float(top.max() - top.min())


def assess(res, still: bool | None = None) -> list[Criterion]:
    """The criteria above for an open `Result`; `still` overrides the still-water detection."""
    case = res.case
    dx = case.solver.dx
    sn, se = res.snapshots, res.series
    still = is_still_water(case) if still is None else still
    out: list[Criterion] = []
    status = res.status
    out.append(Criterion("status", 0.0 if status == "finished" else 1.0, 0.0,
                         status == "finished", status))

    kind = sn["kind"].values
    X, Y = sn["x"].values, sn["y"].values
    times = sn["time"].values
    live = kind != LOST
    n_bad = 0
    for q in ("x", "y", "u", "v", "p", "rho"):
        n_bad += int(np.count_nonzero(live & ~np.isfinite(sn[q].values)))
    cols = [v for v in se.data_vars if se[v].dtype.kind == "f"]
    # a column a resumed run added holds NaN before its first row (output.ResultWriter)
    bad_cols = [v for v in cols
                if not np.all(np.isfinite(se[v].values[int(se[v].attrs.get("first_row", 0)):]))]
    out.append(Criterion("finite", float(n_bad + len(bad_cols)), 0.0, n_bad == 0 and not bad_cols,
                         f"{n_bad} non-finite snapshot value(s)"
                         + (f"; non-finite series: {', '.join(bad_cols)}" if bad_cols else "")))

    lost = float(np.nanmax(se["particles_lost"].values)) if "particles_lost" in se else 0.0
    lost = max(lost, float(np.count_nonzero(kind[-1] == LOST)))
    out.append(Criterion("lost", lost, 0.0, lost == 0, f"{lost:.0f} particle(s) left the domain"))

    n_out = n_pen = 0
    worst = None
    solids_at = _solids(case)
    for f in range(times.size):
        fl = kind[f] == FLUID
        bnd = (kind[f] != FLUID) & live[f]
        x, y = X[f][fl].astype(float), Y[f][fl].astype(float)
        if bnd.any():
            bx, by = X[f][bnd], Y[f][bnd]
            o = (x < bx.min()) | (x > bx.max()) | (y < by.min())
            n_out = max(n_out, int(o.sum()))
        hit = _inside(x, y, solids_at(float(times[f])), 0.5 * dx)
        if hit.sum() > n_pen:
            n_pen = int(hit.sum())
            k = np.flatnonzero(hit)[0]
            worst = (float(times[f]), x[k], y[k])
    out.append(Criterion("outside", float(n_out), 0.0, n_out == 0,
                         f"at most {n_out} fluid particle(s) beyond the boundary particles"))
    where = (f" (first at t = {worst[0]:.4g} s, ({worst[1]:.4g}, {worst[2]:.4g}) m)"
             if worst else "")
    out.append(Criterion("penetration", float(n_pen), 0.0, n_pen == 0,
                         f"at most {n_pen} fluid particle(s) more than dx/2 inside a solid{where}"))

    mass = se["total_mass"].values
    dm = float(np.max(np.abs(mass - mass[0])) / mass[0]) if mass.size else 0.0
    counts = np.count_nonzero((kind == FLUID) | (kind == LOST), axis=1)
    same = bool(np.all(counts == counts[0]))
    out.append(Criterion("mass", dm, 1e-12, dm <= 1e-12 and same,
                         f"relative mass change {dm:.2e}; fluid count "
                         f"{'constant' if same else 'changed'} ({counts.min()}-{counts.max()})"))

    g = math.hypot(*case.physics.gravity)
    ytop = max(b.y[1] for b in case.fluid)
    ybot = min(b.y[0] for b in case.fluid)
    depth = ytop - ybot
    t = se["time"].values
    E = se["kinetic_energy"].values + se["potential_energy"].values
    W = np.zeros_like(E)
    powers = [v for v in se.data_vars if str(v).startswith("power_")]
    for v in powers:
        P = se[v].values
        W[1:] += np.cumsum(0.5 * (P[1:] + P[:-1]) * np.diff(t))
    scale = mass[0] * g * depth
    growth = float(np.max(E - E[0] - W) / scale) if E.size else 0.0
    moving = (case.wavemaker is not None or case.sway is not None
              or any(b.motion.type != "fixed" for b in case.boundaries))
    unbalanced = moving and not powers
    out.append(Criterion("energy", growth, ENERGY_TOL, growth <= ENERGY_TOL and not unbalanced,
                         f"max (E - E0 - W) = {100 * growth:.3f}% of M g d"
                         + (f", W from {', '.join(powers)} ({W[-1] / scale:.3g} M g d in all)"
                            if powers else "")
                         + ("; moving boundaries without recorded power (set "
                            "probes.boundary_forces: true)" if unbalanced else "")))

    dts = se["dt"].values
    dts = dts[np.isfinite(dts) & (dts > 0)]
    frac = case.solver.dt_floor_fraction
    ratio = float(dts.min() / dts[0]) if dts.size else float("nan")
    out.append(Criterion("dt", ratio, frac, bool(ratio > frac),
                         f"smallest dt {dts.min():.3g} s = {ratio:.3g} of the first "
                         f"(floor {frac:g})" if dts.size else "no dt recorded"))

    if still:
        c = math.sqrt(g * depth)
        vmax = float(np.max(se["max_velocity"].values)) / c
        out.append(Criterion("still speed", vmax, STILL_SPEED_TOL, vmax < STILL_SPEED_TOL,
                             f"max speed {vmax:.3g} sqrt(g d) (limit {STILL_SPEED_TOL:g})"))
        late = t > 2.0 * crossing_time(case)
        if late.any():
            vl = float(np.max(se["max_velocity"].values[late])) / c
            out.append(Criterion("settled speed", vl, STILL_SPEED_TOL, vl < STILL_SPEED_TOL,
                                 f"max speed after two crossing times {vl:.3g} sqrt(g d)"))
        spread = max(_surface_spread(X[f][kind[f] == FLUID].astype(float),
                                     Y[f][kind[f] == FLUID].astype(float), case)
                     for f in range(times.size))
        drop = float(np.mean(Y[-1][kind[-1] == FLUID]) - np.mean(Y[0][kind[0] == FLUID]))
        out.append(Criterion("flat surface", spread / dx, FLAT_TOL, spread / dx < FLAT_TOL,
                             f"largest spread of the surface {spread / dx:.3g} dx (limit "
                             f"{FLAT_TOL:g} dx); mean particle height moved {drop / dx:+.3g} dx"))
        gap = min(_closest_pair(X[f][kind[f] == FLUID].astype(float),
                                Y[f][kind[f] == FLUID].astype(float)) for f in range(times.size))
        out.append(Criterion("spacing", gap / dx, SPACING_TOL, gap / dx > SPACING_TOL,
                             f"closest fluid pair {gap / dx:.3g} dx over the run (limit "
                             f"{SPACING_TOL:g} dx: particles that pair up or cluster)"))
    return out


def _closest_pair(x, y) -> float:
    """The smallest distance between two fluid particles of a frame."""
    from scipy.spatial import cKDTree
    if x.size < 2:
        return float("inf")
    xy = np.stack([x, y], axis=1)
    return float(cKDTree(xy).query(xy, k=2)[0][:, 1].min())


def crossing_time(case) -> float:
    """Time a long gravity wave takes to cross the tank, L / sqrt(g d)."""
    g = math.hypot(*case.physics.gravity)
    depth = max(b.y[1] for b in case.fluid) - min(b.y[0] for b in case.fluid)
    return case.domain.length / math.sqrt(g * depth)
