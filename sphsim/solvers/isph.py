"""Incompressible SPH (ISPH): a projection step with a pressure Poisson equation (PPE).

One step from level n (particles binned at x^n); every sum over neighbours runs over the pairs
within 2h and their kernel values (neighbours.pair_list), found at x^n and again after
shifting (both from one gather over the cells within 2h plus twice the largest shift: at x^n
the candidates themselves with their kernel values, zero beyond 2h,
neighbours.candidate_pairs; after shifting neighbours.pairs_within):
1. free surface by the arc method (Dilts 2000; or the divergence / kernel-sum criteria);
2. particle shifting (Lind et al. 2012), when enabled, with the velocity carried to the
   shifted positions;
3. kernel gradient renormalisation matrices L_i (Bonet & Lok 1999);
4. prediction u* = u^n + dt (g + viscous term) for the fluid (terms/prediction.py); wall
   particles carry the virtual predicted velocity U_w + dt g, so that a wall that holds still
   water adds nothing to div u*;
5. PPE  -div(grad p / rho) = -div(u*) / dt  (+ the density-invariant source, when asked),
   solved for p itself (not an increment), with the free-surface particles as Dirichlet
   values and the wall particles within 2h of the fluid as unknowns under a discrete Neumann
   condition; every row carries the first-order consistency term of solvers/ppe.py (gradient
   of the last step's pressure in fluid rows, rho (g - a_w) in wall rows), which makes a
   linear pressure exact at the surface and the walls, so still water stays still;
   CG preconditioned with pyamg (PressureSolver);
6. correction u^{n+1} = u* - dt grad p / rho with the renormalised gradient, then collision
   control (Xu et al. 2009), when enabled;
7. advection x^{n+1} = x^n + dt u^{n+1} (symplectic Euler), damping layer, boundary motion,
   rebin. The trapezoidal x^{n+1} = x^n + dt (u^n + u^{n+1}) / 2 with the forces taken at x^n
   is not symplectic: for an oscillation it multiplies the energy by 1 + (omega dt)^2 / 2 a
   step, and in the wave tank (100 steps a period) the wave height grew by about 11% per
   wave length (measured, dx = 0.01 m); with symplectic Euler it does not grow.

Free-surface particles carry p = rho (g - a).n dx / 2, the pressure of the half spacing
between their centres and the surface (`solver.isph.surface_offset`), not p = 0, which would
put the surface at their centres and the pressure below it rho g dx / 2 low.

The source is the divergence of the intermediate velocity (ISPH_DF: Cummins & Rudman 1999,
Lind et al. 2012, the seed) by default: its pressure is smooth, while the density-invariant
source (Shao & Lo 2003) reacts to every particle-spacing error and makes the pressure noisy
(Lind et al. 2012, Xu et al. 2009); the drift in density that ISPH_DF lets through is what the
shifting removes. `solver.isph.density_invariant` adds a weighted density-invariant term
(from the kernel sum, away from the free surface) for cases that need volume conservation: a
small weight relaxes the density condition as Asai et al. (2012) do; the wave cases set 0.1
(over 30 s the divergence-free source alone let the shallow tank's water rise 1.7 dx), the
sway block 1 (docs/validation/waves.md, sway.md).

An incremental form (solving for p^{n+1} - p^n with grad p^n in the prediction) was tried
first: it keeps still water exact too, but on the dam break (dx = 0.02 m) its pressure error
fed back from step to step (the wide-stencil div-grad against the compact Laplacian): negative
pressures of -1e4 Pa by t = 0.25 s and -1e5 Pa by t = 0.42 s, when a particle went through a
wall. The form used here has no such memory and runs the dam break to t = 1 s.

The time step follows the velocity (dt <= cfl h / max|v|, no speed of sound), the
acceleration (cfl_force sqrt(h / max(|a|, |g|))) and the viscous limit.
"""

from __future__ import annotations

import time

import numpy as np

from ..buffers import ArrayPool
from ..damping import apply_layers
from ..health import Diagnosis
from ..neighbours import PairBuffer, candidate_pairs, pair_list, pairs_within
from ..motion import period_dt
from ..particles import BOUNDARY, FLUID, LOST
from ..terms.boundary_force import make_boundary_forces_renormalised
from ..terms.collision import collision_control
from ..terms.free_surface import dry_walls, make_free_surface, near_surface
from ..terms.prediction import make_predict
from ..terms.reflection import reflect_from_piston, reflect_out_of_solids
from ..terms.renormalisation import divergence, gradient
from ..terms.shifting import make_shifting
from ..terms.wall_adami2012 import make_wall_pressure
from .ppe import (DIRICHLET, IGNORED, UNKNOWN_FLUID, UNKNOWN_WALL, PressureSolver, SolveFailed,
                  system_matrix)
from .wcsph import fluid_extremes, rebin


class SolverDiverged(RuntimeError):
    """A step that cannot be completed; carries the diagnosis for the run's status."""

    def __init__(self, diagnosis: Diagnosis):
        super().__init__(diagnosis.what)
        self.diagnosis = diagnosis


SERIES = {"ppe_iterations": ("1", "CG iterations of the last pressure solve"),
          "ppe_residual": ("1", "relative residual of the last pressure solve"),
          "ppe_setup_time": ("s", "wall time spent building AMG hierarchies so far"),
          "ppe_solve_time": ("s", "wall time spent in CG so far"),
          "ppe_rebuilds": ("1", "AMG hierarchies built so far"),
          "ppe_refreshes": ("1", "Galerkin refreshes of the AMG hierarchy so far (coarse "
                                 "matrices recomputed, interpolation kept)"),
          "ppe_fine_updates": ("1", "pressure solves so far whose AMG hierarchy got the new "
                                    "system as its finest level alone (solver.isph.fine_update)"),
          "ppe_fallbacks": ("1", "pressure solves so far that fell back to Jacobi-"
                                 "preconditioned CG (the AMG set-up failed, or CG with a fresh "
                                 "hierarchy did not converge)"),
          "surface_particles": ("1", "fluid particles flagged as free surface (Dirichlet)"),
          "particles_reflected": ("1", "fluid particles put back out of a wall so far "
                                       "(terms/reflection.py)")}


def surface_pressure(gcx, gcy, gx, gy, rho0, dx):
    """Pressure of free-surface particles, whose centres lie half a spacing inside the surface:
    p = rho0 g . n_in dx / 2 (n_in = grad C / |grad C| the inward normal from the kernel sum),
    at least 0. The particle's own acceleration is left out (p = rho0 (g - a) . n_in dx / 2
    would be exact): lagged by a step, it fed back in the dam-break splash, where a surface
    particle thrown outward got a higher pressure and was thrown harder. Without it the surface sits at the particle centres and the pressure
    below it is rho0 g dx / 2 low (1.2% of the bottom pressure of the 0.5 m hydrostatic tank at
    dx = 0.0125 m)."""
    norm = np.hypot(gcx, gcy)
    ok = norm > 0
    dot = np.where(ok, (gx * gcx + gy * gcy) / np.where(ok, norm, 1.0), 0.0)
    return np.maximum(rho0 * dot * 0.5 * dx, 0.0)


class ISPH:
    name = "isph"
    force_evaluations_per_step = 1

    def __init__(self, case, scene):
        ph, so = case.physics, case.solver
        self.opts = so.isph
        self.kernel = so.kernel
        self.pair_bufs = (PairBuffer(), PairBuffer(), PairBuffer())  # x^n, shifted, skin
        self.matrix_pool = ArrayPool()
        self.grid = scene.grid
        self.h = case.h
        self.dx = so.dx
        self.rho0 = ph.rho0
        self.c0 = case.c0  # only for the artificial viscosity term
        self.gamma = ph.gamma
        self.gx, self.gy = ph.gravity
        self.g = float(np.hypot(self.gx, self.gy))
        visc = ph.viscosity
        self.visc = visc.model
        self.alpha = visc.alpha if visc.model == "artificial" else 0.0
        self.alpha_wall = self.alpha * visc.wall_factor
        self.nu = visc.nu if visc.model == "laminar" else 0.0
        self.predict = make_predict(visc.model)
        self.free_surface = make_free_surface(so.kernel)
        self.shift = make_shifting(so.kernel) if self.opts.shifting.enabled else None
        # candidates for the pairs after shifting: each particle moves by at most the cap
        # (with a margin for the rounding of the capped shift)
        self.skin = 2.02 * self.opts.shifting.max_fraction * so.dx
        self.forces = bool(case.probes.boundary_forces)
        self.force_loop = make_boundary_forces_renormalised(so.kernel, visc.model) if self.forces else None
        n = scene.particles.n
        self.boundary_force = {k: np.zeros(n if self.forces else 1)
                               for k in ("px", "py", "vx", "vy", "dx", "dy")}
        self.force_time = 0.0  # the wall loads come from the pressure of the step from here
        self.level = case.still_level
        self.pressure = PressureSolver(self.opts)
        self.damping = scene.damping
        self.motions = None
        self.cell = None
        self.cell_start = None
        self.p_by_id = np.zeros(n)
        self.n_surface = 0
        self.ksum0 = None
        self.timers = {k: 0.0 for k in ("neighbours", "free_surface", "shifting", "predict",
                                        "assembly", "amg_setup", "solve", "correct", "rest")}
        self.solids = np.array(scene.solid_boxes, dtype=float).reshape(-1, 4)
        wm = scene.wavemaker
        self.piston = None if wm is None else (wm.x, wm.kinematics())
        self.n_reflected = 0
        self.stepped = False
        self.v_start = float(np.sqrt(self.g * case.fluid_depth))

    def attach_motions(self, motions):
        self.motions = motions if motions else None

    def rebin(self, parts):
        """Sort by cell; the wall loads of the step just taken (computed before the particles
        moved) are sorted with the particles, so the probes sum them over the right tags."""
        self.cell, self.cell_start, lost = rebin(parts, self.grid,
                                                 self.boundary_force if self.forces else None)
        return lost

    def prepare(self, state):
        """Start from the hydrostatic pressure of the scene's initial density (inverse Tait)
        in the fluid and its extrapolation (Adami et al. 2012) in the walls, so that still water
        starts in balance; then the density is rho0 everywhere, as it stays."""
        parts = state.particles
        if self.motions:
            self.motions.apply(parts, state.t)
        lost = self.rebin(parts)
        fluid = parts.kind == FLUID
        B = self.rho0 * self.c0**2 / self.gamma
        parts.p[:] = 0.0
        parts.p[fluid] = B * ((parts.rho[fluid] / self.rho0) ** self.gamma - 1.0)
        if np.any(parts.kind == BOUNDARY):
            make_wall_pressure(self.kernel)(parts.x, parts.y, parts.rho, parts.p, parts.kind,
                                            parts.bax, parts.bay, self.cell, self.cell_start,
                                            self.grid.nx, self.h, self.gx, self.gy, self.rho0, B,
                                            self.gamma, 0.0)
        parts.rho[:] = self.rho0
        parts.u1[:] = parts.u
        parts.v1[:] = parts.v
        return lost

    def after_settle(self, state) -> None:
        """Start the run from the settled state (sphsim/settle.py), keeping its pressure."""
        parts = state.particles
        parts.u1[:] = parts.u
        parts.v1[:] = parts.v
        self.stepped = False

    # ------------------------------------------------------------------ one step
    def _tick(self, key, t0):
        t1 = time.perf_counter()
        self.timers[key] += t1 - t0
        return t1

    def step(self, state, dt):
        self.stepped = True
        parts, o = state.particles, self.opts
        if self.cell is None:  # resumed from a checkpoint: no prepare, bin now
            self.rebin(parts)
            self.p_by_id[parts.id] = parts.p
        n, h, nx = parts.n, self.h, self.grid.nx
        cell, cs = self.cell, self.cell_start
        x, y, u, v, m, rho, kind = parts.x, parts.y, parts.u, parts.v, parts.m, parts.rho, parts.kind
        t0 = time.perf_counter()
        if self.shift is not None:  # both lists from one gather over the cells
            cand, pr = candidate_pairs(x, y, cell, cs, self.grid, h, self.skin, self.kernel,
                                       self.pair_bufs[2])
        else:
            pr = pair_list(x, y, cell, cs, self.grid, h, self.kernel, self.pair_bufs[0])
        t0 = self._tick("neighbours", t0)

        arc = np.zeros(n, np.int8)
        div_r = np.zeros(n)
        ksum = np.zeros(n)
        gcx = np.zeros(n)
        gcy = np.zeros(n)
        vol = m / rho
        self.free_surface(x, y, vol, kind, *pr, h, o.arc_radius * self.dx, arc, div_r, ksum,
                          gcx, gcy)
        fluid = kind == FLUID
        if o.free_surface == "arc":
            surface = fluid & (arc == 1)
        elif o.free_surface == "divergence":
            surface = fluid & (div_r < 1.5)
        else:
            surface = fluid & (ksum < 0.9)
        if o.surface_guard > 0:
            surface &= parts.p <= self.rho0 * self.g * o.surface_guard * self.dx
        surf8 = surface.astype(np.int8)
        near = np.zeros(n, np.int8)
        self.n_surface = int(surface.sum())
        if self.shift is None:
            near_surface(x, y, kind, surf8, pr.start, pr.j, near)
        t0 = self._tick("free_surface", t0)

        if self.shift is not None:
            sx, sy, du, dv = (np.empty(n) for _ in range(4))
            self.shift(x, y, u, v, vol, kind, surf8, *pr, h, self.dx, o.shifting.coefficient,
                       o.shifting.max_fraction * self.dx, sx, sy, du, dv, near)
            x += sx
            y += sy
            u += du
            v += dv
            pr = pairs_within(x, y, cand, h, self.kernel, self.pair_bufs[1])  # shifted
            t0 = self._tick("shifting", t0)

        walls = kind == BOUNDARY
        pn = parts.p
        pn[surface | (kind == LOST)] = 0.0
        if o.surface_offset and self.n_surface:
            pn[surface] = surface_pressure(gcx[surface], gcy[surface], self.gx, self.gy,
                                           self.rho0, self.dx)
        L = np.empty((n, 2, 2))
        gpx = np.empty(n)
        gpy = np.empty(n)
        us = np.empty(n)
        vs = np.empty(n)
        reach = np.empty(n, np.int8)
        self.predict(x, y, u, v, rho, m, vol, kind, pn, pr.start, pr.j, pr.f, h, self.c0,
                     self.alpha, self.alpha_wall, self.nu, self.gx, self.gy, dt, us, vs, L, gpx,
                     gpy, reach)
        code = np.full(n, IGNORED, np.int8)
        code[fluid] = UNKNOWN_FLUID
        code[surface] = DIRICHLET
        code[walls & (reach == 1)] = UNKNOWN_WALL
        if o.dry_walls and self.g > 0:
            dry = np.zeros(n, np.int8)
            dry_walls(x, y, kind, surf8, pr.start, pr.j, -self.gx / self.g, -self.gy / self.g,
                      0.5 * self.dx, dry)
            code[dry == 1] = DIRICHLET
            pn[dry == 1] = 0.0
        pn[code == IGNORED] = 0.0
        gpx[walls] = self.rho0 * (self.gx - parts.bax[walls])
        gpy[walls] = self.rho0 * (self.gy - parts.bay[walls])
        div = np.empty(n)
        divergence(x, y, vol, kind, us, vs, L, pr.start, pr.j, pr.f, div)
        t0 = self._tick("predict", t0)

        ids = parts.id
        b = np.zeros(n)
        inner = code == UNKNOWN_FLUID
        src = -div / dt
        if o.density_invariant > 0:
            deep = inner & (near == 0)
            if self.ksum0 is None:
                self.ksum0 = float(np.median(ksum[deep])) if deep.any() else 1.0
            src[deep] += o.density_invariant * (ksum[deep] / self.ksum0 - 1.0) / dt**2
        b[ids[inner]] = src[inner]
        A = system_matrix(parts, code, pr, h, gpx, gpy, pn, b, self.matrix_pool)
        t0 = self._tick("assembly", t0)

        setup0 = self.pressure.stats["setup_time"]
        solve0 = self.pressure.stats["solve_time"]
        try:
            sol = self.pressure.solve(A, b, self.p_by_id)
        except SolveFailed as e:
            other = ("smoothed_aggregation" if self.pressure.kind == "ruge_stuben"
                     else "ruge_stuben")
            raise SolverDiverged(Diagnosis(
                str(e), state.t, state.step, [], "the free surface fragmented or particles "
                "clustered: lower solver.cfl (solver.isph.cfl), enable shifting and collision "
                f"control, or try solver.isph.amg = {other}")) from None
        self.p_by_id = sol
        unknown = code >= 0
        pn[unknown] = sol[ids[unknown]]
        self.timers["amg_setup"] += self.pressure.stats["setup_time"] - setup0
        self.timers["solve"] += self.pressure.stats["solve_time"] - solve0
        t0 = time.perf_counter()

        gradient(x, y, vol, kind, pn, L, pr.start, pr.j, pr.f, gpx, gpy)
        un = us - dt * gpx / rho
        vn = vs - dt * gpy / rho
        parts.ax[fluid] = (un[fluid] - u[fluid]) / dt  # for the time step: collisions apart
        parts.ay[fluid] = (vn[fluid] - v[fluid]) / dt
        if o.collision.enabled:
            du = np.empty(n)
            dv = np.empty(n)
            collision_control(x, y, np.where(fluid, un, u), np.where(fluid, vn, v), kind,
                              pr.start, pr.j, o.collision.distance * self.dx, du, dv,
                              o.collision.pairs == "all")
            un += du
            vn += dv
        if self.forces:
            f = self.boundary_force
            self.force_time = state.t
            self.force_loop(x, y, u, v, rho, parts.p, m, kind, L, cell, cs, nx, h, self.c0,
                            self.alpha_wall, self.nu, self.level, self.rho0 * abs(self.gy),
                            f["px"], f["py"], f["vx"], f["vy"], f["dx"], f["dy"])
        x[fluid] += dt * un[fluid]
        y[fluid] += dt * vn[fluid]
        if self.solids.shape[0]:
            self.n_reflected += reflect_out_of_solids(x, y, un, vn, kind, self.solids,
                                                      0.1 * self.dx)
        if self.piston is not None:
            d, vel, _ = self.piston[1](state.t + dt)
            self.n_reflected += reflect_from_piston(x, un, kind, self.piston[0] + d[0], vel[0],
                                                    0.1 * self.dx)
        parts.u1[:] = u
        parts.v1[:] = v
        u[fluid] = un[fluid]
        v[fluid] = vn[fluid]
        t0 = self._tick("correct", t0)

        if self.damping is not None:
            apply_layers(self.damping, x, u, v, parts.u1, parts.v1, kind, dt)
        if self.motions:
            self.motions.apply(parts, state.t + dt)
        state.t += dt
        state.step += 1
        t0 = self._tick("rest", t0)
        lost = self.rebin(parts)
        if lost.size:
            self.p_by_id[lost] = 0.0
        self._tick("neighbours", t0)
        return lost

    def stable_dt(self, parts, so) -> float:
        """Velocity CFL, acceleration (at least gravity) and viscous limits; no sound speed.
        Before the first step the accelerations are unknown (a dam break's corner starts at
        hundreds of g), so the velocity is taken as at least sqrt(g H); dt then grows by at most
        10% a step."""
        vmax, amax = fluid_extremes(parts.u, parts.v, parts.ax, parts.ay, parts.kind)
        if not self.stepped:
            vmax = max(vmax, self.v_start)
        dt = so.force_cfl * np.sqrt(self.h / max(amax, self.g, 1e-12))
        if vmax > 0:
            dt = min(dt, so.velocity_cfl * self.h / vmax)
        if self.nu > 0:
            dt = min(dt, so.cfl_viscous * self.h**2 / self.nu)
        if self.alpha > 0:
            dt = min(dt, so.cfl_viscous * 8.0 * self.h / (self.alpha * self.c0))
        if self.motions is not None:
            dt = min(dt, period_dt(self.motions.kinematics(), so.steps_per_period))
        return float(dt)

    def series(self) -> dict:
        st = self.pressure.stats
        return {"ppe_iterations": float(st["iterations"]), "ppe_residual": st["residual"],
                "ppe_setup_time": st["setup_time"], "ppe_solve_time": st["solve_time"],
                "ppe_rebuilds": float(st["rebuilds"]), "ppe_refreshes": float(st["refreshes"]),
                "ppe_fallbacks": float(st["fallbacks"]),
                "ppe_fine_updates": float(st["fine_updates"]),
                "surface_particles": float(self.n_surface),
                "particles_reflected": float(self.n_reflected)}

