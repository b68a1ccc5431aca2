"""Particle shifting (Lind, Xu, Stansby & Rogers 2012): a Fickian diffusion of the particles
down the gradient of their concentration,

    dr_i = -D grad C_i,  grad C_i = sum_j V_j [1 + R (W_ij / W(dx))^4] grad_i W_ij,  D = A h^2,

with R = 0.2 (the tensile-instability term of Monaghan 2000 that Lind et al. add to keep pairs
apart). At and within 2h of the free surface only the tangential part is kept,
dr <- (I - n n) dr, with n the normal of the kernel truncation, grad sum_j V_j W_ij, so the
surface is not pulled inward. The shift is capped at a fraction of dx per step. The velocity
is carried to the shifted position to first order, u_i += dr_i . grad u_i, with the
renormalised gradient (Lind et al. 2012, eq. 15). The same pair loop sums the moment matrix of
that gradient (terms/renormalisation.py) and finds whether a free-surface particle lies within
2h (`near`), so shifting costs one pass over the neighbours.
"""

from __future__ import annotations

from functools import lru_cache

import numba as nb

from ..kernels import kernel_id, kernel_w
from ..particles import FLUID
from .renormalisation import invert_moment

R_TENSILE = 0.2


@lru_cache(maxsize=None)
def make_shifting(kernel: str):
    K = kernel_id(kernel)

    @nb.njit(cache=True, parallel=True)
    def shifting(x, y, u, v, vol, kind, surface, start, jj, pw, pf, h, dx0, coef, max_shift,
                 sx, sy, du, dv, near):
        """Shift (sx, sy) and velocity change (du, dv) of every fluid particle, over the pairs
        (start, jj, pw, pf) of neighbours.pair_list; near[i] = 1 for fluid particles on or
        within 2h of a free-surface one (surface[j] = 1); vol = m / rho."""
        n = x.size
        inv_w0 = 1.0 / kernel_w(dx0, h, K)
        D = coef * h * h
        cap2 = max_shift * max_shift
        r2max = 4.0 * h * h  # the pairs may be neighbours.candidate_pairs'
        for i in nb.prange(n):
            sx[i] = 0.0
            sy[i] = 0.0
            du[i] = 0.0
            dv[i] = 0.0
            near[i] = 0
            if kind[i] != FLUID:
                continue
            close = surface[i] != 0
            ma = 0.0
            mb = 0.0
            md = 0.0
            cx = 0.0
            cy = 0.0
            nx0 = 0.0
            ny0 = 0.0
            gu0 = 0.0
            gu1 = 0.0
            gv0 = 0.0
            gv1 = 0.0
            for k in range(start[i], start[i + 1]):
                j = jj[k]
                dx = x[i] - x[j]
                dy = y[i] - y[j]
                if surface[j] and dx * dx + dy * dy < r2max:
                    close = True
                F = pf[k] * vol[j]
                ma -= dx * dx * F
                mb -= dx * dy * F
                md -= dy * dy * F
                q = pw[k] * inv_w0
                q2 = q * q
                c = 1.0 + R_TENSILE * q2 * q2
                cx += c * F * dx
                cy += c * F * dy
                nx0 += F * dx
                ny0 += F * dy
                a = (u[j] - u[i]) * F
                b = (v[j] - v[i]) * F
                gu0 += a * dx
                gu1 += a * dy
                gv0 += b * dx
                gv1 += b * dy
            ddx = -D * cx
            ddy = -D * cy
            if close:
                near[i] = 1
                nn = (nx0 * nx0 + ny0 * ny0) ** 0.5
                if nn > 0.0:
                    ex = nx0 / nn
                    ey = ny0 / nn
                    dn = ddx * ex + ddy * ey
                    ddx -= dn * ex
                    ddy -= dn * ey
            s2 = ddx * ddx + ddy * ddy
            if s2 > cap2:
                f = (cap2 / s2) ** 0.5
                ddx *= f
                ddy *= f
            sx[i] = ddx
            sy[i] = ddy
            l00, l01, l10, l11 = invert_moment(ma, mb, mb, md)
            dudx = l00 * gu0 + l01 * gu1
            dudy = l10 * gu0 + l11 * gu1
            dvdx = l00 * gv0 + l01 * gv1
            dvdy = l10 * gv0 + l11 * gv1
            du[i] = ddx * dudx + ddy * dudy
            dv[i] = ddx * dvdx + ddy * dvdy

    return shifting
