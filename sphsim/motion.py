"""Prescribed rigid motions of boundaries: displacement, velocity and acceleration at time t.

Sinusoidal motion x(t) = A r(t) sin(omega t) with the smooth ramp r(t) = (1 - cos(pi t / T_r)) / 2
for t < T_r (then 1), so that displacement, velocity and acceleration all start from zero.
The piston wavemaker and the forced sway of a floating section use this.
"""

from __future__ import annotations

import math

import numpy as np

from .config import Motion
from .particles import Particles


def _ramp(t: float, T: float):
    """r, r', r'' of the half-cosine ramp."""
    if T <= 0.0 or t >= T:
        return 1.0, 0.0, 0.0
    if t <= 0.0:
        return 0.0, 0.0, 0.0
    a = math.pi / T
    return 0.5 * (1.0 - math.cos(a * t)), 0.5 * a * math.sin(a * t), 0.5 * a * a * math.cos(a * t)


def kinematics(motion: Motion, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(displacement, velocity, acceleration) as 2-vectors [m, m/s, m/s^2]."""
    d = np.zeros(2); v = np.zeros(2); a = np.zeros(2)
    if motion.type == "constant":
        V = np.asarray(motion.velocity, dtype=float)
        return V * t, V.copy(), a
    if motion.type == "sinusoidal":
        k = 0 if motion.axis == "x" else 1
        A, w = motion.amplitude, motion.omega
        r, r1, r2 = _ramp(t, motion.ramp)
        s, c = math.sin(w * t), math.cos(w * t)
        d[k] = A * r * s
        v[k] = A * (r1 * s + r * w * c)
        a[k] = A * (r2 * s + 2.0 * r1 * w * c - r * w * w * s)
    return d, v, a


class Motions:
    """Moves the boundary particles of every tag that has a non-fixed motion; costs nothing otherwise."""

    def __init__(self, motions: dict[int, Motion]):
        self.motions = dict(motions)

    def __bool__(self) -> bool:
        return bool(self.motions)

    def apply(self, parts: Particles, t: float) -> None:
        for tag, motion in self.motions.items():
            sel = parts.tag == tag
            d, v, a = kinematics(motion, t)
            parts.x[sel] = parts.x0[sel] + d[0]
            parts.y[sel] = parts.y0[sel] + d[1]
            parts.u[sel] = v[0]; parts.v[sel] = v[1]
            parts.bax[sel] = a[0]; parts.bay[sel] = a[1]
