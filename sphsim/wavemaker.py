"""Piston wavemaker: stroke from the wave asked for, and the paddle's motion.

First order: X(t) = (S/2) r(t) sin(omega t), with S = H / (H/S)_Biesel (`theory.py`).
Second order (Madsen 1971, in the form of Altomare et al. 2017, eq. 10), which removes the
spurious free second harmonic a first-order paddle radiates:
    X(t) = (S/2) sin(omega t) + [H^2 / (32 h) (3 cosh(kh) / sinh^3(kh) - 2 / m1)] sin(2 omega t),
    m1 = H / S = 2 sinh^2(kh) / (sinh(kh) cosh(kh) + kh).
The far-field linear wave is eta = (H/2) cos(k (x - x_p) - omega t), in phase with the paddle
velocity.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from . import theory
from .motion import Kinematics


@dataclass(frozen=True)
class PistonDesign:
    H: float        # target (or resulting) wave height [m]
    S: float        # full stroke [m]
    omega: float    # [rad/s]
    k: float        # [rad/m]
    depth: float    # [m]
    x: float        # rest position of the paddle face [m]
    ramp_time: float
    second_order: bool
    A2: float       # second-order displacement amplitude [m] (0 without the correction)
    g: float = theory.G

    @property
    def period(self) -> float:
        return 2 * math.pi / self.omega

    @property
    def kh(self) -> float:
        return self.k * self.depth

    @property
    def wavelength(self) -> float:
        return 2 * math.pi / self.k

    @property
    def cg(self) -> float:
        return float(theory.group_speed(self.omega, self.depth, self.g))

    def kinematics(self) -> Kinematics:
        amps = [0.5 * self.S] + ([self.A2] if self.second_order else [])
        return Kinematics(axis=0, omega=self.omega, amplitudes=amps, phases=[0.0] * len(amps),
                          ramp_time=self.ramp_time)

    def wave(self) -> theory.LinearWave:
        return theory.LinearWave(height=self.H, omega=self.omega, depth=self.depth, g=self.g)

    def describe(self) -> str:
        s = (f"piston wavemaker: H = {self.H:.4g} m, T = {self.period:.4g} s, kh = {self.kh:.3f}, "
             f"L = {self.wavelength:.4g} m, H/L = {self.H / self.wavelength:.4f}, "
             f"H/S (Biesel) = {self.H / self.S:.4f}, stroke S = {self.S:.4g} m, "
             f"paddle face at x = {self.x:.4g} m, ramp {self.ramp_time:.3g} s")
        if self.second_order:
            s += f", second-order amplitude {self.A2:.3g} m (Madsen 1971)"
        return s


def madsen_second_order(H: float, kh: float, depth: float) -> float:
    """Amplitude of the 2-omega paddle displacement that cancels the free second harmonic."""
    m1 = float(theory.biesel_piston(kh))
    return H * H / (32.0 * depth) * (3.0 * math.cosh(kh) / math.sinh(kh) ** 3 - 2.0 / m1)


def design(wm, depth: float, dx: float, g: float) -> PistonDesign:
    """Resolve a `config.Wavemaker` for a tank of still-water depth `depth`."""
    if wm.period is not None:
        omega = 2 * math.pi / wm.period
        k = float(theory.wavenumber(omega, depth, g))
    else:
        k = wm.kh / depth
        omega = float(theory.omega_from_k(k, depth, g))
    hs = float(theory.biesel_piston(k * depth))
    if wm.wave_height is not None:
        H = wm.wave_height
        S = H / hs
    else:
        S = wm.stroke
        H = S * hs
    x = wm.x if wm.x is not None else math.ceil((0.5 * S + 3 * dx) / dx - 1e-9) * dx
    A2 = madsen_second_order(H, k * depth, depth) if wm.second_order else 0.0
    T = 2 * math.pi / omega
    return PistonDesign(H, S, omega, k, depth, x, wm.ramp_periods * T, wm.second_order, A2, g)
