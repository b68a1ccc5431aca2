"""Prediction step of the projection method (Shao & Lo 2003; Cummins & Rudman 1999):
u* = u^n + dt (g + viscous term), the viscous term being Monaghan's (1992) artificial one
(with the case's c0 as its velocity scale, as in WCSPH) or Morris et al.'s (1997) laminar one,
compiled for the chosen model only; alpha_w (alpha times physics.viscosity.wall_factor) takes
alpha's place in fluid-wall pairs. Wall particles get the virtual predicted velocity U_w + dt g:
the velocity a fluid particle at rest against the wall would have before the pressure holds
it, so that a wall holding still water adds nothing to div u*."""

from functools import lru_cache

import numba as nb

from ..particles import BOUNDARY, FLUID, LOST
from .boundary_force import VISC_CODES
from .renormalisation import invert_moment
from .viscosity import viscosity_monaghan1992, viscosity_morris1997


@lru_cache(maxsize=None)
def make_predict(viscosity: str):
    """One pass over the pairs of neighbours.pair_list that gives, for every particle that is not LOST, the
    renormalisation matrix L_i (terms/renormalisation.py), and for the fluid the renormalised
    gradient of the pressure p of the last step and the predicted velocity; for the wall
    particles the predicted velocity and whether a fluid particle lies within 2h (`reach`, the
    walls that take part in the pressure solve). Each of these is a sum over the same pairs,
    so one pass costs about what one of them would alone. vol = m / rho per particle."""
    VISC = VISC_CODES[viscosity]

    @nb.njit(cache=True, parallel=True)
    def predict(x, y, u, v, rho, m, vol, kind, p, start, jj, pf, h, c0, alpha, alpha_w, nu, gx,
                gy, dt, us, vs, L, gpx, gpy, reach):
        n = x.size
        eta2 = 0.01 * h * h
        for i in nb.prange(n):
            us[i] = 0.0
            vs[i] = 0.0
            gpx[i] = 0.0
            gpy[i] = 0.0
            reach[i] = 0
            L[i, 0, 0] = 1.0
            L[i, 0, 1] = 0.0
            L[i, 1, 0] = 0.0
            L[i, 1, 1] = 1.0
            ki = kind[i]
            if ki == LOST:
                continue
            fluid_i = ki == FLUID
            axi = gx
            ayi = gy
            ma = 0.0
            mb = 0.0
            md = 0.0
            sx = 0.0
            sy = 0.0
            touch = False
            for k in range(start[i], start[i + 1]):
                j = jj[k]
                dx = x[i] - x[j]
                dy = y[i] - y[j]
                F = pf[k]
                Fv = F * vol[j]
                ma -= dx * dx * Fv
                mb -= dx * dy * Fv
                md -= dy * dy * Fv
                if not fluid_i:
                    if kind[j] == FLUID:
                        touch = True
                    continue
                Fp = Fv * (p[j] - p[i])
                sx += dx * Fp
                sy += dy * Fp
                if VISC != 0 and (kind[j] == FLUID or kind[j] == BOUNDARY):
                    uij = u[i] - u[j]
                    vij = v[i] - v[j]
                    r2 = dx * dx + dy * dy
                    if VISC == 1:
                        a_ij = alpha if kind[j] == FLUID else alpha_w
                        s = viscosity_monaghan1992(uij * dx + vij * dy, r2, eta2, h, a_ij,
                                                   c0, rho[i], rho[j], m[j])
                        axi += s * dx * F
                        ayi += s * dy * F
                    else:
                        q = viscosity_morris1997(r2 * F, r2, eta2, nu, rho[i], rho[j], m[j])
                        axi += q * uij
                        ayi += q * vij
            l00, l01, l10, l11 = invert_moment(ma, mb, mb, md)
            L[i, 0, 0] = l00
            L[i, 0, 1] = l01
            L[i, 1, 0] = l10
            L[i, 1, 1] = l11
            if fluid_i:
                gpx[i] = l00 * sx + l01 * sy
                gpy[i] = l10 * sx + l11 * sy
                us[i] = u[i] + dt * axi
                vs[i] = v[i] + dt * ayi
            elif ki == BOUNDARY:
                us[i] = u[i] + dt * gx
                vs[i] = v[i] + dt * gy
                if touch:
                    reach[i] = 1

    return predict
