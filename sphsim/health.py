"""Blow-up detection: NaN, particles lost or through a wall, density out of range, dt collapse.

`check` returns None while the run is healthy, or a `Diagnosis` saying what failed, which
particles, where, when and the likely cause, so the run can stop with its output intact.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .particles import FLUID, LOST


@dataclass
class Diagnosis:
    what: str
    when: float
    step: int
    particles: list  # (id, x, y)
    cause: str

    def format(self) -> str:
        pts = ", ".join(f"#{i} at ({x:.4g}, {y:.4g})" for i, x, y in self.particles[:5])
        more = f" and {len(self.particles) - 5} more" if len(self.particles) > 5 else ""
        where = f"\n  particles: {pts}{more}" if pts else ""
        return (f"run stopped at t = {self.when:.6g} s (step {self.step}): {self.what}{where}"
                f"\n  likely cause: {self.cause}")


class HealthCheck:
    def __init__(self, case, scene, dt0: float):
        so = case.solver
        self.dx = so.dx
        self.rho0 = case.physics.rho0
        self.range = so.density_range
        self.max_lost = so.max_lost_fraction
        self.dt_floor = so.dt_floor_fraction * dt0
        self.solids = scene.solid_boxes
        self.n_fluid = int(np.count_nonzero(scene.particles.kind == FLUID))

    def _pick(self, parts, sel):
        idx = np.flatnonzero(sel)
        return [(int(parts.id[k]), float(parts.x[k]), float(parts.y[k])) for k in idx[:20]]

    def check(self, state, dt: float) -> Diagnosis | None:
        parts = state.particles
        t, step = state.t, state.step
        live = parts.kind != LOST
        fluid = parts.kind == FLUID
        bad = live & ~(np.isfinite(parts.x) & np.isfinite(parts.y) & np.isfinite(parts.u)
                       & np.isfinite(parts.v) & np.isfinite(parts.rho))
        if bad.any():
            return Diagnosis(f"{int(bad.sum())} particle(s) with NaN or infinite values", t, step,
                             self._pick(parts, bad),
                             "the time step is too large for the forces (lower solver.cfl or "
                             "solver.dt) or dx is too coarse for the flow")
        if not np.isfinite(dt) or dt < self.dt_floor:
            return Diagnosis(f"time step collapsed to dt = {dt:.3g} s (floor {self.dt_floor:.3g} s)",
                             t, step, [], "accelerations are growing without bound: particles "
                             "too close together or a violent impact at too coarse a dx")
        n_lost = int(np.count_nonzero((parts.kind == LOST)))
        if self.n_fluid and n_lost > self.max_lost * self.n_fluid:
            return Diagnosis(f"{n_lost} of {self.n_fluid} fluid particles left the domain "
                             f"(limit {self.max_lost:.3g} of them)", t, step,
                             self._pick(parts, parts.kind == LOST),
                             "the tank is too low for the splash (raise domain.height) or the "
                             "flow blew up")
        through = np.zeros(parts.n, bool)
        tol = 0.5 * self.dx
        for (x0, x1, y0, y1) in self.solids:
            through |= (fluid & (parts.x > x0 + tol) & (parts.x < x1 - tol)
                        & (parts.y > y0 + tol) & (parts.y < y1 - tol))
        if through.any():
            return Diagnosis(f"{int(through.sum())} fluid particle(s) passed through a wall", t,
                             step, self._pick(parts, through),
                             "the impact is too fast for dt (lower solver.cfl) or the wall "
                             "pressure cannot hold the fluid at this dx")
        ratio = parts.rho / self.rho0
        out = fluid & ((ratio < self.range[0]) | (ratio > self.range[1]))
        if out.any():
            return Diagnosis(f"{int(out.sum())} particle(s) with density outside "
                             f"{list(self.range)} x rho0 (min {ratio[fluid].min():.4g}, max "
                             f"{ratio[fluid].max():.4g})", t, step, self._pick(parts, out),
                             "compression beyond the weakly compressible limit: raise "
                             "physics.sound_speed_factor, lower dt, or refine dx"
                             if (ratio[out] > self.range[1]).any() else
                             "expansion (tension): fluid pulled apart, as a splash leaving a "
                             "wall or a jet falling back at a coarse dx; refine dx or lower dt")
        return None
