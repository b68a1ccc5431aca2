"""Damping layers (sponges) at the ends of a wave tank.

Fluid velocities in [x0, x0 + L] are relaxed toward zero after every step with the quadratic
profile DualSPHysics uses (Altomare et al. 2017):
    v <- v max(0, 1 - dt r_max ((x - x0) / L)^2),
so the strength grows smoothly from zero at the start of the layer. The previous time level
of the Verlet scheme is relaxed with the same factor, or the leapfrog would bring the removed
velocity back one step later.
"""

from __future__ import annotations

import numba as nb

from .particles import FLUID


def apply_layers(layers, x, u, v, u1, v1, kind, dt):
    """Every layer of Scene.damping, (x0, length, r_max, direction) each."""
    for x0, length, r_max, direction in layers:
        apply_damping(x, u, v, u1, v1, kind, x0, length, r_max, dt, direction)


@nb.njit(cache=True)
def apply_damping(x, u, v, u1, v1, kind, x0, length, r_max, dt, direction):
    """Relax fluid velocities in the layer starting at x0, extending `length` in `direction`
    (+1: toward larger x, -1: toward smaller x)."""
    for i in range(x.size):
        if kind[i] != FLUID:
            continue
        s = (x[i] - x0) * direction / length
        if s <= 0.0:
            continue
        if s > 1.0:
            s = 1.0
        f = 1.0 - dt * r_max * s * s
        if f < 0.0:
            f = 0.0
        u[i] *= f
        v[i] *= f
        u1[i] *= f
        v1[i] *= f
