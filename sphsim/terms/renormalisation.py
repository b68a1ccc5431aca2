"""Kernel gradient renormalisation (Bonet & Lok 1999; seed §2):

    grad~_i W_ij = L_i grad_i W_ij,   L_i = [ sum_j V_j (x_j - x_i) (x) grad_i W_ij ]^-1,

so that sum_j V_j (f_j - f_i) grad~_i W_ij is exact for linear f wherever the 2x2 moment matrix
is invertible. Where it is near singular (a particle with too few neighbours, e.g. spray), L_i
is the identity and the plain gradient is used.

The sums take each particle's volume V = m / rho from an array made once a step: a division in
every pair's term cost about a fifth of the gradient's time (8.4 -> 6.4 ms on 139,000 particles
on one thread; docs/validation/isph_profile.md, session 35).
"""

from __future__ import annotations

import numba as nb

from ..particles import FLUID, LOST


@nb.njit(cache=True, inline="always")
def invert_moment(a, b, c, d):
    """L = M^-1 for the moment matrix M = [[a, b], [c, d]]; the identity where M is near
    singular (too few neighbours), so the plain gradient is used there."""
    det = a * d - b * c
    if abs(det) > 1e-6 * (a * a + d * d) and abs(det) > 0.0:
        return d / det, -b / det, -c / det, a / det
    return 1.0, 0.0, 0.0, 1.0


@nb.njit(cache=True, parallel=True)
def renormalisation(x, y, vol, kind, start, jj, pf, out):
    """Fill out[i] (n x 2 x 2) with L_i for every particle that is not LOST, over the pairs
    (start, jj, pf) of neighbours.pair_list; vol = m / rho per particle."""
    for i in nb.prange(x.size):
        a = 0.0
        b = 0.0
        c = 0.0
        d = 0.0
        if kind[i] != LOST:
            for k in range(start[i], start[i + 1]):
                j = jj[k]
                dx = x[i] - x[j]
                dy = y[i] - y[j]
                F = pf[k] * vol[j]
                # (x_j - x_i) (x) grad_i W = -(dx, dy) (x) (dx, dy) F
                a -= dx * dx * F
                b -= dx * dy * F
                c -= dy * dx * F
                d -= dy * dy * F
        out[i, 0, 0], out[i, 0, 1], out[i, 1, 0], out[i, 1, 1] = invert_moment(a, b, c, d)


@nb.njit(cache=True, parallel=True)
def gradient(x, y, vol, kind, f, L, start, jj, pf, gx, gy):
    """Renormalised SPH gradient of a scalar field, sum_j V_j (f_j - f_i) L_i grad_i W_ij, over
    the pairs (start, jj, pf) of neighbours.pair_list."""
    for i in nb.prange(x.size):
        sx = 0.0
        sy = 0.0
        for k in range(start[i], start[i + 1]):
            j = jj[k]
            F = pf[k] * vol[j] * (f[j] - f[i])
            sx += (x[i] - x[j]) * F
            sy += (y[i] - y[j]) * F
        gx[i] = L[i, 0, 0] * sx + L[i, 0, 1] * sy
        gy[i] = L[i, 1, 0] * sx + L[i, 1, 1] * sy


@nb.njit(cache=True, parallel=True)
def divergence(x, y, vol, kind, fu, fv, L, start, jj, pf, out):
    """Renormalised SPH divergence of a vector field, sum_j V_j (u_j - u_i) . L_i grad_i W_ij,
    for the fluid particles (others get 0), over the pairs of neighbours.pair_list; exact for
    linear fields like `gradient`."""
    for i in nb.prange(x.size):
        out[i] = 0.0
        if kind[i] != FLUID:
            continue
        s00 = 0.0
        s01 = 0.0
        s10 = 0.0
        s11 = 0.0
        for k in range(start[i], start[i + 1]):
            j = jj[k]
            dx = x[i] - x[j]
            dy = y[i] - y[j]
            F = pf[k] * vol[j]
            du = (fu[j] - fu[i]) * F
            dv = (fv[j] - fv[i]) * F
            s00 += du * dx
            s01 += du * dy
            s10 += dv * dx
            s11 += dv * dy
        # div = d(fu)/dx + d(fv)/dy with the gradient rows L_i (s0., s1.)
        out[i] = (L[i, 0, 0] * s00 + L[i, 0, 1] * s01) + (L[i, 1, 0] * s10 + L[i, 1, 1] * s11)
