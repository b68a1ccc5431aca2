"""Prescribed rigid motions of boundaries: displacement, velocity and acceleration at time t.

Every motion is a `Kinematics`: constant velocity, or a sum of harmonics along one axis
    X(t) = r(t) sum_n A_n sin(n omega t + phi_n)
with the smooth ramp r(t) = (1 - cos(pi t / T_r)) / 2 for t < T_r (then 1), so displacement,
velocity and acceleration all start from zero. Sinusoidal sway (one harmonic) and the piston
wavemaker (one or two harmonics, `wavemaker.py`) are both of this form.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .config import Motion
from .particles import Particles


def ramp(t: float, T: float):
    """r, r', r'' of the half-cosine ramp of duration T."""
    if T <= 0.0 or t >= T:
        return 1.0, 0.0, 0.0
    if t <= 0.0:
        return 0.0, 0.0, 0.0
    a = math.pi / T
    return 0.5 * (1.0 - math.cos(a * t)), 0.5 * a * math.sin(a * t), 0.5 * a * a * math.cos(a * t)


@dataclass
class Kinematics:
    axis: int = 0
    omega: float = 0.0
    amplitudes: list = field(default_factory=list)  # A_n for harmonics n = 1, 2, ...
    phases: list = field(default_factory=list)
    ramp_time: float = 0.0
    velocity: tuple = (0.0, 0.0)  # constant velocity (no harmonics)

    def __call__(self, t: float):
        """(displacement, velocity, acceleration) as 2-vectors [m, m/s, m/s^2]."""
        d = np.zeros(2); v = np.zeros(2); a = np.zeros(2)
        if not self.amplitudes:
            V = np.asarray(self.velocity, dtype=float)
            return V * t, V.copy(), a
        r, r1, r2 = ramp(t, self.ramp_time)
        X = X1 = X2 = 0.0
        for n, (A, phi) in enumerate(zip(self.amplitudes, self.phases), start=1):
            w = n * self.omega
            s, c = math.sin(w * t + phi), math.cos(w * t + phi)
            X += A * s
            X1 += A * w * c
            X2 -= A * w * w * s
        k = self.axis
        d[k] = r * X
        v[k] = r1 * X + r * X1
        a[k] = r2 * X + 2.0 * r1 * X1 + r * X2
        return d, v, a


def from_config(m: Motion) -> Kinematics:
    if m.type == "constant":
        return Kinematics(velocity=tuple(m.velocity))
    if m.type == "sinusoidal":
        return Kinematics(axis=0 if m.axis == "x" else 1, omega=m.omega,
                          amplitudes=[m.amplitude], phases=[0.0], ramp_time=m.ramp)
    return Kinematics()


def kinematics(m: Motion, t: float):
    return from_config(m)(t)


class Motions:
    """Moves the boundary particles of every tag that has a motion; costs nothing otherwise."""

    def __init__(self, motions: dict[int, Kinematics]):
        self.motions = {tag: (k if isinstance(k, Kinematics) else from_config(k))
                        for tag, k in motions.items()}

    def __bool__(self) -> bool:
        return bool(self.motions)

    def apply(self, parts: Particles, t: float) -> None:
        for tag, kin in self.motions.items():
            sel = parts.tag == tag
            d, v, a = kin(t)
            parts.x[sel] = parts.x0[sel] + d[0]
            parts.y[sel] = parts.y0[sel] + d[1]
            parts.u[sel] = v[0]; parts.v[sel] = v[1]
            parts.bax[sel] = a[0]; parts.bay[sel] = a[1]
