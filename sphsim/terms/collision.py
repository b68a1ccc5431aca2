"""Collision control (Xu, Stansby & Laurence 2009; Shao 2010): a fluid pair that comes closer
than a set distance while still approaching loses its relative normal velocity as in a
perfectly inelastic collision of equal masses (each particle takes half); a fluid particle
approaching a wall particle loses all of it. Velocities are changed only along the line of
centres, so tangential motion and the pair's momentum are kept. With `fluid_pairs` false only
the fluid-wall pairs are controlled: the fluid is kept off the walls, and the water's own motion
(waves, whose particles come within the distance of one another without colliding) is not
damped (docs/validation/waves.md, session 38)."""

import numba as nb

from ..particles import BOUNDARY, FLUID


@nb.njit(cache=True, parallel=True)
def collision_control(x, y, u, v, kind, start, jj, dist, du, dv, fluid_pairs=True):
    """Velocity changes (du, dv) of the fluid particles, over the pairs (start, jj) of
    neighbours.pair_list (dist < 2h); returns nothing, changes nothing else."""
    d2 = dist * dist
    for i in nb.prange(x.size):
        du[i] = 0.0
        dv[i] = 0.0
        if kind[i] != FLUID:
            continue
        a = 0.0
        b = 0.0
        for k in range(start[i], start[i + 1]):
            j = jj[k]
            if kind[j] != BOUNDARY and (kind[j] != FLUID or not fluid_pairs):
                continue
            dx = x[i] - x[j]
            dy = y[i] - y[j]
            r2 = dx * dx + dy * dy
            if r2 >= d2 or r2 == 0.0:
                continue
            vr = (u[i] - u[j]) * dx + (v[i] - v[j]) * dy
            if vr >= 0.0:
                continue
            f = (0.5 if kind[j] == FLUID else 1.0) * vr / r2
            a -= f * dx
            b -= f * dy
        du[i] = a
        dv[i] = b
