"""Weakly compressible SPH (WCSPH): explicit step, one force evaluation per step.

Rates: continuity (seed eq. 6) with optional delta-SPH diffusion (Molteni & Colagrossi 2009),
momentum (seed eq. 7) with Monaghan (1992) artificial or Morris (1997) laminar viscosity,
Tait equation of state, walls by Adami et al. (2012) pressure extrapolation; optionally the
hydrostatic split of the pressure term (physics.hydrostatic_split, `make_rates`).

Integration: the Verlet scheme of DualSPHysics (Verlet 1967; Monaghan 1989; Crespo et al.
2015), one force evaluation per step, rates evaluated at the state of level n:
  v^{n+1} = v^{n-1} + 2 dt a^n,  x^{n+1} = x^n + dt v^n + dt^2/2 a^n,  rho^{n+1} = rho^{n-1} + 2 dt D^n,
with a forward Euler step (v^{n+1} = v^n + dt a^n, rho likewise) every `EULER_EVERY` steps to
keep the odd and even levels from decoupling. (Kicking v and rho from the same level, as a
velocity-Verlet step would, is forward Euler for the acoustic pair and grows without bound.)

The pair loop is built once per option set by `make_rates`; switched-off terms are compiled
out (the options are closure constants, folded by numba), so they cost nothing. It visits each
pair once and gives both particles their parts (`make_rates`).
"""

from __future__ import annotations

from functools import lru_cache
import time

import numba as nb
import numpy as np

from ..damping import apply_layers
from ..kernels import kernel_f, kernel_id
from ..neighbours import bin_particles, row_strips, strip_groups
from ..motion import period_dt
from ..particles import BOUNDARY, FLUID, LOST
from ..terms.continuity import continuity_pair
from ..terms.density_diffusion import (density_diffusion_molteni2009,
                                       hydrostatic_density_difference)
from ..terms.eos import tait_pressure_into
from ..terms.momentum import (pressure_less_reference, pressure_over_rho2, pressure_pair,
                              split_pressure, still_water_pressure)
from ..terms.viscosity import viscosity_monaghan1992, viscosity_morris1997
from ..terms.boundary_force import VISC_CODES
from ..terms.wall_adami2012 import make_wall_pressure

EULER_EVERY = 40
STRIPS = 32  # row strips of the pair loop (neighbours.row_strips)


@lru_cache(maxsize=None)
def make_rates(kernel: str, viscosity: str, diffusion: bool, hydrostatic: bool, forces: bool,
               split: bool = False):
    """The rates loop for one option set (kernel, viscosity model, density diffusion and its
    hydrostatic correction, forces on boundaries, hydrostatic split).

    With `split` (physics.hydrostatic_split) the pair terms carry p - p_r, p_r a reference
    hydrostatic pressure (terms/momentum.py split_pressure: rho0 |g| (d - d0/2) at depths d
    below the onset d0, rising smoothly from zero at the still level above it), and its
    gradient enters exactly, dp_r/dd / rho_i upward: the zeroth-order error of the symmetric
    form, (p_i/rho_i^2 + p_j/rho_j^2) sum_j m_j grad W_ij where the particles are not evenly
    spread, no longer multiplies the hydrostatic background. Around a body the fluid
    particles sit unevenly against its wall particles (a circle's rings on the fluid's
    lattice), and that background, a few kPa at depth, turned the error into a Coulomb-like
    friction and a spring: a submerged circle (cases/submerged_circle.yaml, dx = 0.04 m) showed
    13% of its added mass without the split and 100.4% with it (d0 = 0). Near the free surface
    the split is wrong the other way (the missing neighbours above a trough count as p = p_r,
    not 0), hence the smooth onset: with p_r = p_h up to the surface a floating rectangle's
    b' fell to 0.12 (potential 0.86); with d0 = 4h it is 0.775, against 0.665 without the split
    (omega' = 1, dx = 0.02 m; docs/validation/sway.md).

    Each pair is visited once, from the particle of the lower cell (the rest of i's cell row
    to the right and the three cells above), and gives both particles their parts: half the
    distance tests and kernel evaluations of a gather over the 3 x 3 cells, the same sums to
    round-off (tests/test_wcsph_rates.py against a brute-force gather). The rows are cut into
    strips (neighbours.row_strips) run even ones in parallel, then odd ones, so no two threads
    write the same particle; each thread takes a run of strips with its share of the particles
    (neighbours.strip_groups), and the sums do not depend on the thread count. Dam break at
    dx = 0.01 m, both loops in one process: 13.9 -> 8.7 ms on one thread, 7.5 -> 4.3 ms on two;
    with the other changes of docs/validation/wcsph_profile.md the whole step is 1.57-1.85
    times shorter than session 35's (session 36).

    With `forces`, a pair of a boundary and a fluid particle also gives the boundary particle
    w its force m_w m_f (...) grad_w W_wf, exactly minus what the pair gives the fluid
    (pressure and viscous parts apart; the pressure from p itself, not p - p_r)."""
    K = kernel_id(kernel)
    VISC = VISC_CODES[viscosity]
    DIFF = bool(diffusion)
    HYDRO = bool(hydrostatic)
    FORCES = bool(forces)
    SPLIT = bool(split)

    @nb.njit(cache=True, parallel=True)
    def rates(x, y, u, v, rho, p, pq, m, kind, cell, cell_start, nx, ny, h, c0, alpha, alpha_w,
              nu, delta, gx, gy, rho0, B, gamma, level, rg, onset, ax, ay, drho, fpx, fpy, fvx,
              fvy, fdx, fdy, vol, prq, prp, prd, nth):
        n = x.size
        # per particle once, not in each pair: V = m / rho, the p / rho^2 of the pair terms
        # (of p - p_r with the split), of p itself and of p - p_h for the body forces
        for i in nb.prange(n):
            vol[i] = m[i] / rho[i]
            prq[i] = pressure_over_rho2(pq[i], rho[i])
            if FORCES:
                if SPLIT:
                    prp[i] = pressure_over_rho2(p[i], rho[i])
                prd[i] = pressure_over_rho2(p[i] - still_water_pressure(y[i], level, rg),
                                            rho[i])
                fpx[i] = 0.0
                fpy[i] = 0.0
                fvx[i] = 0.0
                fvy[i] = 0.0
                fdx[i] = 0.0
                fdy[i] = 0.0
            drho[i] = 0.0
            if kind[i] == FLUID:
                ax[i] = gx
                ay[i] = gy
                if SPLIT:
                    ay[i] += split_pressure(y[i], level, rg, onset)[1] / rho[i]
            else:
                ax[i] = 0.0
                ay[i] = 0.0
        prb = prp if SPLIT else prq
        h2 = 4.0 * h * h
        eta2 = 0.01 * h * h
        hcoef = rho0 * rho0 / (gamma * B)
        bounds = row_strips(cell_start, nx, ny, STRIPS)
        for colour in range(2):
            groups = strip_groups(bounds, cell_start, nx, colour, nth)  # a run per thread
            for g in nb.prange(nth):
                for k in range(groups[g], groups[g + 1]):
                    s = 2 * k + colour
                    for i in range(cell_start[bounds[s] * nx], cell_start[bounds[s + 1] * nx]):
                        c = cell[i]
                        fi = kind[i] == FLUID
                        xi = x[i]
                        yi = y[i]
                        ui = u[i]
                        vi = v[i]
                        m_i = m[i]
                        rho_i = rho[i]
                        vol_i = vol[i]
                        pr_i = prq[i]
                        axi = 0.0
                        ayi = 0.0
                        dri = 0.0
                        bpx = 0.0
                        bpy = 0.0
                        bvx = 0.0
                        bvy = 0.0
                        bdx = 0.0
                        bdy = 0.0
                        for half in range(2):
                            if half == 0:  # the rest of i's cell and the cell to its right
                                j0 = i + 1
                                j1 = cell_start[c + 2]
                            else:  # the three cells of the row above
                                j0 = cell_start[c + nx - 1]
                                j1 = cell_start[c + nx + 2]
                            for j in range(j0, j1):
                                fj = kind[j] == FLUID
                                if not (fi or fj):
                                    continue
                                dx = xi - x[j]
                                dy = yi - y[j]
                                r2 = dx * dx + dy * dy
                                if r2 >= h2:
                                    continue
                                r = r2 ** 0.5
                                F = kernel_f(r, h, K)
                                gwx = dx * F
                                gwy = dy * F
                                uij = ui - u[j]
                                vij = vi - v[j]
                                rho_j = rho[j]
                                m_j = m[j]
                                # per unit mass of the other particle: i gains m_j * t grad_i W,
                                # j gains -m_i * t grad_i W (grad_j W_ji = -grad_i W_ij)
                                sp = pressure_pair(1.0, pr_i, prq[j])
                                sv = 0.0
                                if VISC == 1:
                                    a_ij = alpha if fi and fj else alpha_w
                                    sv = viscosity_monaghan1992(uij * dx + vij * dy, r2, eta2, h,
                                                                a_ij, c0, rho_i, rho_j, 1.0)
                                s = sp + sv
                                if VISC == 2:
                                    q = viscosity_morris1997(r2 * F, r2, eta2, nu, rho_i, rho_j,
                                                             1.0)
                                dd = 0.0
                                if DIFF and fi and fj:
                                    dh = 0.0
                                    if HYDRO:
                                        dh = hydrostatic_density_difference(dx, dy, gx, gy, hcoef)
                                    dd = density_diffusion_molteni2009(rho_i, rho_j, dh, r2 * F,
                                                                       r2, eta2, delta, h, c0, 1.0)
                                if fi:
                                    axi += m_j * s * gwx
                                    ayi += m_j * s * gwy
                                    if VISC == 2:
                                        axi += m_j * q * uij
                                        ayi += m_j * q * vij
                                    dri += continuity_pair(rho_i, vol[j], uij, vij, gwx, gwy)
                                    dri += dd * vol[j]
                                if fj:
                                    ax[j] -= m_i * s * gwx
                                    ay[j] -= m_i * s * gwy
                                    if VISC == 2:
                                        ax[j] -= m_i * q * uij
                                        ay[j] -= m_i * q * vij
                                    drho[j] += continuity_pair(rho_j, vol_i, uij, vij, gwx, gwy)
                                    drho[j] -= dd * vol_i
                                if FORCES and not (fi and fj):
                                    # force of the fluid particle on the boundary one, m_b m_f t
                                    # grad_b W; pressure from p (not p - p_r), dynamic from p - p_h
                                    mm = m_i * m_j
                                    tp = mm * pressure_pair(1.0, prb[i], prb[j])
                                    td = mm * pressure_pair(1.0, prd[i], prd[j])
                                    tv = mm * sv
                                    if VISC == 2:
                                        tq = mm * q
                                    if fj:  # i the boundary particle, grad_i W = (gwx, gwy)
                                        bpx += tp * gwx
                                        bpy += tp * gwy
                                        bdx += td * gwx
                                        bdy += td * gwy
                                        bvx += tv * gwx
                                        bvy += tv * gwy
                                        if VISC == 2:
                                            bvx += tq * uij
                                            bvy += tq * vij
                                    else:  # j the boundary particle, grad_j W = -(gwx, gwy)
                                        fpx[j] -= tp * gwx
                                        fpy[j] -= tp * gwy
                                        fdx[j] -= td * gwx
                                        fdy[j] -= td * gwy
                                        fvx[j] -= tv * gwx
                                        fvy[j] -= tv * gwy
                                        if VISC == 2:
                                            fvx[j] -= tq * uij
                                            fvy[j] -= tq * vij
                        if fi:
                            ax[i] += axi
                            ay[i] += ayi
                            drho[i] += dri
                        elif FORCES:
                            fpx[i] += bpx
                            fpy[i] += bpy
                            fvx[i] += bvx
                            fvy[i] += bvy
                            fdx[i] += bdx
                            fdy[i] += bdy

    return rates


def rebin(parts, g, carry: dict | None = None):
    """Sort the particles by cell of grid g; those that left it become LOST. Arrays in `carry`
    that are aligned with the particles (per-particle results of the step just taken) are
    permuted with them, in place of the dict's values.
    Returns (cell, cell_start, ids of the particles lost now)."""
    active = parts.kind != LOST
    perm, cs, cell, outside = bin_particles(parts.x, parts.y, active, g.xmin, g.ymin, g.size,
                                            g.nx, g.ny)
    parts.reorder(perm)
    if carry:
        for k, a in carry.items():
            if a.size == perm.size:
                carry[k] = a[perm]
    newly = np.flatnonzero(outside)
    if newly.size:
        parts.kind[newly] = LOST
        for a in (parts.u, parts.v, parts.u1, parts.v1, parts.ax, parts.ay, parts.drho):
            a[newly] = 0.0
    return cell, cs, parts.id[newly]


@nb.njit(cache=True)
def _verlet_update(x, y, u, v, rho, u1, v1, rho1, ax, ay, drho, kind, dt, euler):
    """One Verlet (or Euler, when `euler`) update of the fluid from the rates of level n;
    (u1, v1, rho1) hold level n-1 on entry and level n on exit."""
    half_dt2 = 0.5 * dt * dt
    for i in range(x.size):
        if kind[i] != FLUID:
            continue
        x[i] += dt * u[i] + half_dt2 * ax[i]
        y[i] += dt * v[i] + half_dt2 * ay[i]
        if euler:
            un = u[i] + dt * ax[i]
            vn = v[i] + dt * ay[i]
            rn = rho[i] + dt * drho[i]
        else:
            un = u1[i] + 2.0 * dt * ax[i]
            vn = v1[i] + 2.0 * dt * ay[i]
            rn = rho1[i] + 2.0 * dt * drho[i]
        u1[i] = u[i]
        v1[i] = v[i]
        rho1[i] = rho[i]
        u[i] = un
        v[i] = vn
        rho[i] = rn


@nb.njit(cache=True)
def fluid_extremes(u, v, ax, ay, kind):
    """(max |v|, max |a|) over fluid particles."""
    vmax = 0.0
    amax = 0.0
    for i in range(u.size):
        if kind[i] == FLUID:
            s = u[i] * u[i] + v[i] * v[i]
            a = ax[i] * ax[i] + ay[i] * ay[i]
            if s > vmax:
                vmax = s
            if a > amax:
                amax = a
    return vmax ** 0.5, amax ** 0.5


class WCSPH:
    """Explicit weakly compressible step; holds the compiled loops and the neighbour grid."""

    name = "wcsph"
    force_evaluations_per_step = 1

    def __init__(self, case, scene):
        ph, so = case.physics, case.solver
        self.grid = scene.grid
        self.h = case.h
        self.c0 = case.c0
        self.rho0 = ph.rho0
        self.gamma = ph.gamma
        self.B = ph.rho0 * self.c0**2 / ph.gamma
        self.gx, self.gy = ph.gravity
        visc = ph.viscosity
        self.alpha = visc.alpha if visc.model == "artificial" else 0.0
        self.alpha_wall = self.alpha * visc.wall_factor
        self.nu = visc.nu if visc.model == "laminar" else 0.0
        dd = ph.density_diffusion
        self.delta = dd.delta if dd.enabled and dd.delta > 0 else 0.0
        self.forces = bool(case.probes.boundary_forces)
        self.rates = make_rates(so.kernel, visc.model, self.delta > 0,
                                self.delta > 0 and dd.hydrostatic_correction, self.forces,
                                ph.hydrostatic_split)
        n = scene.particles.n
        shape = n if self.forces else 1
        self.boundary_force = {k: np.zeros(shape) for k in ("px", "py", "vx", "vy", "dx", "dy")}
        self.level = case.still_level
        self.rg = ph.rho0 * abs(self.gy)
        self.onset = case.split_onset
        self.split = bool(ph.hydrostatic_split)
        self.pq = np.empty(0)
        self._per = (np.empty(0),)
        has_boundary = bool(np.any(scene.particles.kind == BOUNDARY))
        self.wall_pressure = make_wall_pressure(so.kernel) if has_boundary else None
        self.wall_mirror = 1.0 if ph.wall_pressure_floor == "mirror" else 0.0
        self.damping = scene.damping
        self.motions = None
        self.cell = None
        self.cell_start = None
        self.timers = {"neighbours": 0.0, "walls": 0.0, "rates": 0.0, "integrate": 0.0}

    def attach_motions(self, motions):
        self.motions = motions if motions else None

    def _per_particle(self, n: int):
        """Storage for the rates' per-particle V and p / rho^2 (of the pair terms, of p and
        of p - p_h for the body forces), kept from step to step."""
        if self._per[0].size != n:
            nf = n if self.forces else 1
            self._per = (np.empty(n), np.empty(n), np.empty(nf if self.split else 1),
                         np.empty(nf))
        return self._per

    def rebin(self, parts) -> np.ndarray:
        """Sort particles by cell; a particle that left the grid becomes LOST. Returns lost ids."""
        self.cell, self.cell_start, lost = rebin(parts, self.grid)
        return lost

    def evaluate(self, parts) -> np.ndarray:
        """Rebin, wall pressure, fluid rates at the current state; returns ids that were lost."""
        t0 = time.perf_counter()
        lost = self.rebin(parts)
        t1 = time.perf_counter()
        tait_pressure_into(parts.rho, parts.p, parts.kind, self.rho0, self.B, self.gamma, FLUID)
        if self.wall_pressure is not None:
            self.wall_pressure(parts.x, parts.y, parts.rho, parts.p, parts.kind, parts.bax,
                               parts.bay, self.cell, self.cell_start, self.grid.nx, self.h,
                               self.gx, self.gy, self.rho0, self.B, self.gamma, self.wall_mirror)
        t2 = time.perf_counter()
        pq = parts.p
        if self.split:
            pq = self.pq if self.pq.size == parts.n else np.empty(parts.n)
            self.pq = pq
            pressure_less_reference(parts.y, parts.p, self.level, self.rg, self.onset, pq)
        self.rates(parts.x, parts.y, parts.u, parts.v, parts.rho, parts.p, pq, parts.m, parts.kind,
                   self.cell, self.cell_start, self.grid.nx, self.grid.ny, self.h, self.c0,
                   self.alpha, self.alpha_wall, self.nu, self.delta, self.gx, self.gy, self.rho0,
                   self.B, self.gamma, self.level,
                   self.rg, self.onset, parts.ax, parts.ay, parts.drho,
                   *self.boundary_force.values(), *self._per_particle(parts.n),
                   nb.get_num_threads())
        t3 = time.perf_counter()
        self.timers["neighbours"] += t1 - t0
        self.timers["walls"] += t2 - t1
        self.timers["rates"] += t3 - t2
        return lost

    def prepare(self, state) -> np.ndarray:
        """First force evaluation of a fresh run."""
        if self.motions:
            self.motions.apply(state.particles, state.t)
        p = state.particles
        p.u1[:] = p.u; p.v1[:] = p.v; p.rho1[:] = p.rho
        return self.evaluate(p)

    def after_settle(self, state) -> None:
        """Start the run from the settled state (sphsim/settle.py): rates at rest, Verlet's
        previous level equal to the current one."""
        self.prepare(state)

    def step(self, state, dt: float) -> np.ndarray:
        """Advance state by dt from the rates at its current level, then evaluate the rates of
        the new level; returns the ids of particles lost in this step."""
        parts = state.particles
        t0 = time.perf_counter()
        _verlet_update(parts.x, parts.y, parts.u, parts.v, parts.rho, parts.u1, parts.v1,
                       parts.rho1, parts.ax, parts.ay, parts.drho, parts.kind, dt,
                       state.step % EULER_EVERY == 0)
        if self.damping is not None:
            apply_layers(self.damping, parts.x, parts.u, parts.v, parts.u1, parts.v1, parts.kind,
                         dt)
        if self.motions:
            self.motions.apply(parts, state.t + dt)
        state.t += dt
        state.step += 1
        self.timers["integrate"] += time.perf_counter() - t0
        return self.evaluate(parts)

    def stable_dt(self, parts, so) -> float:
        """Largest dt allowed by the acoustic CFL, force and viscous limits (Monaghan 1992)."""
        vmax, amax = fluid_extremes(parts.u, parts.v, parts.ax, parts.ay, parts.kind)
        dt = so.cfl * self.h / (self.c0 + vmax)
        if amax > 0:
            dt = min(dt, so.cfl_force * np.sqrt(self.h / amax))
        if self.nu > 0:
            dt = min(dt, so.cfl_viscous * self.h**2 / self.nu)
        if self.motions is not None:
            dt = min(dt, period_dt(self.motions.kinematics(), so.steps_per_period))
        return float(dt)
