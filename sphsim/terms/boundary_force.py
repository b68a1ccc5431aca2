"""Force of the fluid on boundary particles, from the same pair terms as the fluid's momentum
equation (seed eq. 7, symmetric pressure form, and the viscous term), so that the force on
boundary particle w, m_w sum_f (...) grad_w W_wf, is minus the sum of what the pair terms give
the fluid. Pressure and viscous parts are kept apart. Used by ISPH after its pressure solve
(where the fluid's own gradient is the renormalised one, and these symmetric-form forces are
the measurement); WCSPH's rates loop, which visits each pair once, gives the boundary particle
of a fluid-boundary pair the same terms itself (solvers/wcsph.py make_rates).

The same loop also sums the pressure force with the still-water hydrostatic pressure
p_h = rho0 |g| (level - y)^+ taken out of both particles of every pair ("dynamic" part,
fdx, fdy). On a moving body the pair sum of a large background pressure does not cancel: the
fluid particles lag the wall (closer in front, farther behind), so sum_wf V_w V_f grad W_wf,
zero on a symmetric layout, swings with the body's velocity (measured on a submerged circle,
R = 0.2 m at 0.4 m depth, oscillating at 10 rad/s: +-0.02 m, i.e. +-250 N at the 6 kPa of its
depth, twice the 126 N of its inertia force). The horizontal hydrostatic force on a body that
only translates horizontally is zero in exact arithmetic, so the dynamic x part is the sway
force without that error (sphsim/post/coefficients.py uses it)."""

from functools import lru_cache

import numba as nb

from ..kernels import kernel_dwdr, kernel_id
from ..particles import BOUNDARY, FLUID
from .momentum import pressure_over_rho2, pressure_pair, still_water_pressure
from .viscosity import viscosity_monaghan1992, viscosity_morris1997

VISC_CODES = {"none": 0, "artificial": 1, "laminar": 2}


@nb.njit(cache=True, inline="always")
def boundary_force(K, VISC, i, x, y, u, v, rho, p, m, kind, L, cell, cell_start, nx, h,
                   h2, eta2, c0, alpha, nu, level, rg, fpx, fpy, fvx, fvy, fdx, fdy):
    """Pressure and viscous force of the fluid on boundary particle i (inlined into the
    caller's loop); K the kernel (kernels.KERNEL_IDS), VISC the viscosity model (VISC_CODES).
    Each pair's kernel gradient is renormalised by the fluid particle's matrix L_f (Bonet &
    Lok 1999): ISPH's pressure is free of the lattice moment error that WCSPH's pressure
    carries (the quartic's moment at h = 1.3 dx is 0.9775), so the plain pair sum would read
    its wall load that much low. level and rg (rho0 |g|) give the hydrostatic pressure taken
    out of the dynamic part."""
    c = cell[i]
    rho_i = rho[i]
    pr_i = p[i] / (rho_i * rho_i)
    prd_i = (p[i] - still_water_pressure(y[i], level, rg)) / (rho_i * rho_i)
    px = 0.0
    py = 0.0
    dpx = 0.0
    dpy = 0.0
    vx = 0.0
    vy = 0.0
    for dyc in range(-1, 2):
        row = c + dyc * nx
        for j in range(cell_start[row - 1], cell_start[row + 2]):
            if kind[j] != FLUID:
                continue
            dx = x[i] - x[j]
            dy = y[i] - y[j]
            r2 = dx * dx + dy * dy
            if r2 >= h2:
                continue
            r = r2 ** 0.5
            F = kernel_dwdr(r, h, K) / r
            gx = (L[j, 0, 0] * dx + L[j, 0, 1] * dy) * F
            gy = (L[j, 1, 0] * dx + L[j, 1, 1] * dy) * F
            s = pressure_pair(m[j], pr_i, pressure_over_rho2(p[j], rho[j]))
            px += s * gx
            py += s * gy
            sd = pressure_pair(m[j], prd_i,
                               pressure_over_rho2(p[j] - still_water_pressure(y[j], level, rg),
                                                  rho[j]))
            dpx += sd * gx
            dpy += sd * gy
            uij = u[i] - u[j]
            vij = v[i] - v[j]
            if VISC == 1:
                q = viscosity_monaghan1992(uij * dx + vij * dy, r2, eta2, h, alpha, c0,
                                           rho_i, rho[j], m[j])
                vx += q * dx * F
                vy += q * dy * F
            if VISC == 2:
                q = viscosity_morris1997(r2 * F, r2, eta2, nu, rho_i, rho[j], m[j])
                vx += q * uij
                vy += q * vij
    fpx[i] = m[i] * px
    fpy[i] = m[i] * py
    fvx[i] = m[i] * vx
    fvy[i] = m[i] * vy
    fdx[i] = m[i] * dpx
    fdy[i] = m[i] * dpy


@lru_cache(maxsize=None)
def make_boundary_forces_renormalised(kernel: str, viscosity: str):
    """Parallel loop filling the force arrays of all boundary particles, renormalised pairs
    (ISPH, after its pressure solve)."""
    K = kernel_id(kernel)
    VISC = VISC_CODES[viscosity]

    @nb.njit(cache=True, parallel=True)
    def boundary_forces(x, y, u, v, rho, p, m, kind, L, cell, cell_start, nx, h, c0, alpha, nu,
                        level, rg, fpx, fpy, fvx, fvy, fdx, fdy):
        h2 = 4.0 * h * h
        eta2 = 0.01 * h * h
        for i in nb.prange(x.size):
            if kind[i] == BOUNDARY:
                boundary_force(K, VISC, i, x, y, u, v, rho, p, m, kind, L, cell,
                               cell_start, nx, h, h2, eta2, c0, alpha, nu, level, rg, fpx, fpy,
                               fvx, fvy, fdx, fdy)
            else:
                fpx[i] = 0.0
                fpy[i] = 0.0
                fvx[i] = 0.0
                fvy[i] = 0.0
                fdx[i] = 0.0
                fdy[i] = 0.0

    return boundary_forces
