"""Prescribed rigid motions of boundaries: displacement, velocity and acceleration at time t.

Every motion is a `Kinematics`: constant velocity, or a sum of harmonics along one axis
    X(t) = r(t) sum_n A_n sin(n omega t + phi_n)
with the smooth ramp r(t) = (1 - cos(pi t / T_r)) / 2 for t < T_r (then 1), so displacement,
velocity and acceleration all start from zero. Sinusoidal sway and heave (one harmonic) and the
piston wavemaker (one or two harmonics, `wavemaker.py`) are of this form; roll is the same
series for the angle theta(t) about a centre c, each particle at c + R(theta) (x0 - c) with
velocity theta' k x r and acceleration theta'' k x r - theta'^2 r (r = x - c).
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
    centre: tuple = (0.0, 0.0)  # reference point: centre of roll and of the moment at rest

    ROLL = 2

    @property
    def rolls(self) -> bool:
        return self.axis == self.ROLL and bool(self.amplitudes)

    def series(self, t: float):
        """X, X', X'' of the harmonic series with its ramp (angle for roll)."""
        r, r1, r2 = ramp(t, self.ramp_time)
        X = X1 = X2 = 0.0
        for n, (A, phi) in enumerate(zip(self.amplitudes, self.phases), start=1):
            w = n * self.omega
            s, c = math.sin(w * t + phi), math.cos(w * t + phi)
            X += A * s
            X1 += A * w * c
            X2 -= A * w * w * s
        return r * X, r1 * X + r * X1, r2 * X + 2.0 * r1 * X1 + r * X2

    def reference(self, t: float):
        """Where the reference point (`centre` at rest) is at time t."""
        if self.rolls:
            return np.asarray(self.centre, float)
        return np.asarray(self.centre, float) + self(t)[0]

    def __call__(self, t: float):
        """(displacement, velocity, acceleration) as 2-vectors [m, m/s, m/s^2]."""
        d = np.zeros(2); v = np.zeros(2); a = np.zeros(2)
        if not self.amplitudes:
            V = np.asarray(self.velocity, dtype=float)
            return V * t, V.copy(), a
        if self.axis == self.ROLL:  # no translation; the angle is in `series`
            return d, v, a
        k = self.axis
        d[k], v[k], a[k] = self.series(t)
        return d, v, a

    def rigid(self, x0, y0, t: float):
        """Positions, velocities and accelerations of points at (x0, y0) at rest."""
        if not self.rolls:
            d, v, a = self(t)
            n = np.size(x0)
            return (x0 + d[0], y0 + d[1], np.full(n, v[0]), np.full(n, v[1]), np.full(n, a[0]),
                    np.full(n, a[1]))
        th, w, al = self.series(t)
        xc, yc = self.centre
        c, s = math.cos(th), math.sin(th)
        rx = c * (x0 - xc) - s * (y0 - yc)
        ry = s * (x0 - xc) + c * (y0 - yc)
        return (xc + rx, yc + ry, -w * ry, w * rx, -al * ry - w * w * rx, al * rx - w * w * ry)

    def power(self, fx: float, fy: float, mz: float, t: float) -> float:
        """Power the motion gives the fluid when the fluid exerts (fx, fy) and the moment mz
        about the reference point on the boundary: -(F . V + M theta')."""
        if self.rolls:
            return -mz * self.series(t)[1]
        V = self(t)[1]
        return -(fx * V[0] + fy * V[1])


def shortest_period(kinematics) -> float:
    """The shortest period among the harmonic motions given (that of each one's highest
    harmonic); inf when none oscillates."""
    periods = [2.0 * math.pi / (len(k.amplitudes) * k.omega) for k in kinematics
               if k.amplitudes and k.omega > 0]
    return min(periods, default=math.inf)


def period_dt(kinematics, steps_per_period) -> float:
    """The step limit P / steps_per_period of solver.steps_per_period (inf when unset): the
    acceleration limit of ISPH binds at a fixed fraction of sqrt(h / g) whatever the motion's
    period, so a coarse run of a fast motion needs this one to resolve the period
    (docs/validation/sway.md, session 27)."""
    if steps_per_period is None:
        return math.inf
    return shortest_period(kinematics) / steps_per_period


def from_config(m: Motion, centre=(0.0, 0.0)) -> Kinematics:
    """Kinematics of a configured motion; `centre` is the boundary's centre, used when the
    motion gives none."""
    c = tuple(m.centre) if m.centre is not None else tuple(centre)
    if m.type == "constant":
        return Kinematics(velocity=tuple(m.velocity), centre=c)
    if m.type == "sinusoidal":
        return Kinematics(axis={"x": 0, "y": 1, "roll": Kinematics.ROLL}[m.axis], omega=m.omega,
                          amplitudes=[m.amplitude], phases=[0.0], ramp_time=m.ramp, centre=c)
    return Kinematics(centre=c)


def boundary_kinematics(b) -> Kinematics:
    """Kinematics of a configured boundary, its reference point at its rectangle's centre."""
    return from_config(b.motion, (0.5 * (b.x[0] + b.x[1]), 0.5 * (b.y[0] + b.y[1])))


def kinematics(m: Motion, t: float):
    return from_config(m)(t)


class Motions:
    """Moves the boundary particles of every tag that has a motion; costs nothing otherwise."""

    def __init__(self, motions: dict[int, Kinematics]):
        self.motions = {tag: (k if isinstance(k, Kinematics) else from_config(k))
                        for tag, k in motions.items()}

    def __bool__(self) -> bool:
        return bool(self.motions)

    def kinematics(self):
        return self.motions.values()

    def apply(self, parts: Particles, t: float) -> None:
        for tag, kin in self.motions.items():
            sel = parts.tag == tag
            x, y, u, v, ax, ay = kin.rigid(parts.x0[sel], parts.y0[sel], t)
            parts.x[sel] = x; parts.y[sel] = y
            parts.u[sel] = u; parts.v[sel] = v
            parts.bax[sel] = ax; parts.bay[sel] = ay
