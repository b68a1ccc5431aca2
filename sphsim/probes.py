"""Observers measured during the run: energy and mass monitors, the dam-break surge front.

Each observer adds named, unit-carrying columns to the time series; an observer the case
does not ask for is not built and costs nothing.
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

from .particles import FLUID, LOST
from .solvers.wcsph import fluid_extremes


@nb.njit(cache=True)
def _energies(x, y, u, v, m, kind, gx, gy):
    ke = 0.0
    pe = 0.0
    mass = 0.0
    for i in range(x.size):
        if kind[i] == FLUID:
            ke += 0.5 * m[i] * (u[i] * u[i] + v[i] * v[i])
            pe -= m[i] * (gx * x[i] + gy * y[i])
            mass += m[i]
        elif kind[i] == LOST:
            mass += m[i]
    return ke, pe, mass


@nb.njit(cache=True)
def surge_front(x, kind):
    """x of the foremost fluid particle [m]."""
    xm = -np.inf
    for i in range(x.size):
        if kind[i] == FLUID and x[i] > xm:
            xm = x[i]
    return xm


class Observers:
    def __init__(self, case, scene=None):
        self.gx, self.gy = case.physics.gravity
        self.front = case.probes.surge_front
        self.fields: dict[str, tuple[str, str]] = {}
        if self.front:
            self.fields["front_x"] = ("m", "x of the foremost fluid particle (surge front)")
        self.gauges = np.asarray(case.probes.gauges, dtype=float)
        self.points = np.asarray(case.probes.points, dtype=float).reshape(-1, 2)
        self.wm = scene.wavemaker if scene is not None else None
        self.h = case.h
        self.dz = 0.25 * case.solver.dx
        self.top = case.domain.height
        if self.gauges.size or self.points.size:
            from .gauges import make_gauges
            self.gauge_levels, self.probe_values = make_gauges(case.solver.kernel)
        self.depth = max(b.y[1] for b in case.fluid)
        for k, xg in enumerate(self.gauges):
            self.fields[f"eta_{k}"] = ("m", f"free-surface elevation above still water at gauge "
                                            f"{k}, x = {xg:g} m")
            if self.wm is not None:
                self.fields[f"eta_theory_{k}"] = (
                    "m", f"linear-theory elevation at gauge {k}, x = {xg:g} m (ramp carried at "
                         "the group speed)")
        for k, (xp, yp) in enumerate(self.points):
            for q, unit, what in (("u", "m s-1", "x velocity"), ("v", "m s-1", "y velocity"),
                                  ("p", "Pa", "pressure")):
                self.fields[f"probe_{q}_{k}"] = (unit, f"{what} at probe {k}, ({xp:g}, {yp:g}) m")
        if self.wm is not None:
            self.fields["piston_x"] = ("m", "piston displacement from its rest position")
            self.fields["piston_u"] = ("m s-1", "piston velocity")
        if case.solver.scheme == "isph":
            from .solvers.isph import SERIES
            self.fields.update(SERIES)
        self.tags: list[str] = []
        self.moving: dict[str, object] = {}
        self.bodies: dict[str, object] = {}
        self.band_info: dict[str, tuple[int, float]] = {}
        self.level, self.dx = case.still_level, case.solver.dx
        if case.probes.boundary_forces:
            from .scene import build_tag_names
            names = build_tag_names(case)
            self.tags = [t for t, is_boundary in names if is_boundary]
            if scene is not None:
                self.moving = {names[k][0]: kin for k, kin in scene.motions.items()}
            from .motion import boundary_kinematics
            self.bodies = {b.name: self.moving.get(b.name, boundary_kinematics(b))
                           for b in case.boundaries}
            if case.solver.scheme == "isph":
                self.fields["force_time"] = (
                    "s", "time the boundary forces of this row belong to: ISPH's come from the "
                         "pressure solve of the step that ends at `time`, made at the positions "
                         "and wall accelerations of its start")
            for t in self.tags:
                for part, what in (("pressure", "pressure"), ("viscous", "viscous")):
                    for ax in "xy":
                        self.fields[f"force_{part}_{ax}_{t}"] = (
                            "N m-1", f"{ax} force per unit length of the fluid on '{t}', {what} part")
                    if t in self.bodies:
                        c = self.bodies[t].centre
                        self.fields[f"moment_{part}_{t}"] = (
                            "N", f"moment per unit length of the fluid on '{t}' about its reference "
                                 f"point (at rest ({c[0]:g}, {c[1]:g}) m, moving with it), "
                                 f"counter-clockwise positive, {what} part")
                if t in self.moving and case.probes.load_bands:
                    self._bands(case, t)
                if t in self.moving:
                    for ax in "xy":
                        self.fields[f"force_dynamic_{ax}_{t}"] = (
                            "N m-1", f"{ax} pressure force per unit length of the fluid on '{t}' "
                                     "with the still-water hydrostatic pressure rho0 |g| "
                                     "(level - y)^+ taken out of every pair (terms/boundary_force.py): "
                                     "free of the error a moving wall's particle layout gives the "
                                     "pair sum of that background; the hydrostatic force itself "
                                     "is not in it")
                    self.fields[f"power_{t}"] = (
                        "W m-1", f"power per unit length the moving '{t}' gives the fluid, "
                                 "-F . V (its integral is the work that may enter the fluid's energy)")

    def _bands(self, case, t):
        """Bands of dx by height below the still level over the body's rest extent
        (probes.load_bands); a particle above the level counts in band 0."""
        b = next(b for b in case.boundaries if b.name == t)
        dx = self.dx
        n = max(1, math.ceil((self.level - b.y[0]) / dx - 1e-9))
        self.band_info[t] = (n, self.bodies[t].reference(0.0)[1])
        for k in range(n):
            for ax in "xy":
                self.fields[f"load_{ax}_{t}_band_{k}"] = (
                    "N m-1", f"{ax} load on '{t}' (dynamic pressure plus viscous part) of its "
                             f"particles from {k * dx:g} to {(k + 1) * dx:g} m below the still "
                             "level at rest (band 0 also takes those above it)")

    def measure(self, state, dt: float, solver=None) -> dict:
        p = state.particles
        ke, pe, mass = _energies(p.x, p.y, p.u, p.v, p.m, p.kind, self.gx, self.gy)
        vmax, _ = fluid_extremes(p.u, p.v, p.ax, p.ay, p.kind)
        row = {"time": state.t, "step": state.step, "dt": dt, "kinetic_energy": ke,
               "potential_energy": pe, "total_mass": mass, "max_velocity": vmax,
               "particles_lost": float(np.count_nonzero(p.kind == LOST))}
        if self.front:
            row["front_x"] = surge_front(p.x, p.kind)
        if solver is not None and hasattr(solver, "series"):
            row.update(solver.series())
        if (self.gauges.size or self.points.size) and solver is not None:
            g = solver.grid
            if self.gauges.size:
                eta = self.gauge_levels(self.gauges, self.h, self.top, self.dz, p.x, p.y, p.m, p.rho,
                                        p.kind, solver.cell_start, g.xmin, g.ymin, g.size, g.nx,
                                        g.ny, self.h) - self.depth
                for k in range(self.gauges.size):
                    row[f"eta_{k}"] = eta[k]
            if self.points.size:
                vals = self.probe_values(self.points[:, 0], self.points[:, 1], p.x, p.y, p.u, p.v,
                                         p.p, p.m, p.rho, p.kind, solver.cell_start, g.xmin,
                                         g.ymin, g.size, g.nx, g.ny, self.h)
                for k in range(self.points.shape[0]):
                    row[f"probe_u_{k}"], row[f"probe_v_{k}"], row[f"probe_p_{k}"] = vals[:, k]
        if self.wm is not None:
            from .motion import ramp
            wm = self.wm
            d, v, _ = wm.kinematics()(state.t)
            row["piston_x"], row["piston_u"] = d[0], v[0]
            for k, xg in enumerate(self.gauges):
                lag = (xg - wm.x) / wm.cg
                r = ramp(state.t - lag, wm.ramp_time)[0] if state.t > lag else 0.0
                row[f"eta_theory_{k}"] = r * 0.5 * wm.H * np.cos(wm.k * (xg - wm.x)
                                                               - wm.omega * state.t)
        if self.tags and solver is not None:
            f = solver.boundary_force
            if "force_time" in self.fields:
                row["force_time"] = solver.force_time
            for k, t in enumerate(p.tags):
                if t not in self.tags:
                    continue
                sel = p.tag == k
                row[f"force_pressure_x_{t}"] = float(f["px"][sel].sum())
                row[f"force_pressure_y_{t}"] = float(f["py"][sel].sum())
                row[f"force_viscous_x_{t}"] = float(f["vx"][sel].sum())
                row[f"force_viscous_y_{t}"] = float(f["vy"][sel].sum())
                mz = 0.0
                if t in self.bodies:
                    xc, yc = self.bodies[t].reference(state.t)
                    rx, ry = p.x[sel] - xc, p.y[sel] - yc
                    for part, a, b in (("pressure", "px", "py"), ("viscous", "vx", "vy")):
                        row[f"moment_{part}_{t}"] = float((rx * f[b][sel] - ry * f[a][sel]).sum())
                        mz += row[f"moment_{part}_{t}"]
                if t in self.band_info:
                    n, y0 = self.band_info[t]
                    rest = self.level - (p.y[sel] - (self.bodies[t].reference(state.t)[1] - y0))
                    k = np.clip(np.floor(rest / self.dx).astype(np.int64), 0, n - 1)
                    bx = np.bincount(k, f["dx"][sel] + f["vx"][sel], n)
                    by = np.bincount(k, f["dy"][sel] + f["vy"][sel], n)
                    for j in range(n):
                        row[f"load_x_{t}_band_{j}"] = float(bx[j])
                        row[f"load_y_{t}_band_{j}"] = float(by[j])
                if t in self.moving:
                    row[f"force_dynamic_x_{t}"] = float(f["dx"][sel].sum())
                    row[f"force_dynamic_y_{t}"] = float(f["dy"][sel].sum())
                    fx = row[f"force_pressure_x_{t}"] + row[f"force_viscous_x_{t}"]
                    fy = row[f"force_pressure_y_{t}"] + row[f"force_viscous_y_{t}"]
                    row[f"power_{t}"] = self.moving[t].power(fx, fy, mz, state.t)
        return row
