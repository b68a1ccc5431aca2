"""Linear (Airy) water-wave theory for the numerical wave tank.

Dispersion relation, phase and group speeds, the piston-wavemaker transfer function and the
kinematics of a progressive linear wave. Coordinates: x along the tank, z upward from the
still water level (bottom at z = -h). Phase theta = k x - omega t + phase.

References: Dean & Dalrymple (1991), Water Wave Mechanics for Engineers and Scientists, ch. 3-4, 6;
Biesel & Suquet (1951), La Houille Blanche 6; Fenton & McKee (1990), Coastal Eng. 14, 499-513.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

G = 9.81


def _positive(name: str, value) -> np.ndarray:
    a = np.asarray(value, dtype=float)
    if not np.all(a > 0.0):
        raise ValueError(f"{name} must be > 0, got {value!r}")
    return a


def _x_over_sinh(x: np.ndarray) -> np.ndarray:
    """x / sinh(x) = 2x e^-x / (1 - e^-2x), equal to 1 at x = 0 and free of overflow for large x."""
    x = np.asarray(x, dtype=float)
    with np.errstate(invalid="ignore", divide="ignore"):
        r = 2.0 * x * np.exp(-x) / -np.expm1(-2.0 * x)
    return np.where(x == 0.0, 1.0, r)


def wavenumber(omega, depth, g: float = G, *, rtol: float = 1e-15, maxiter: int = 50):
    """Wavenumber k [rad/m] solving the linear dispersion relation omega^2 = g k tanh(k h).

    Newton iteration on x tanh x = y (x = k h, y = omega^2 h / g) from the explicit approximation
    of Fenton & McKee (1990), x0 = y coth(y^(3/4))^(2/3), which is within 1.5 % of the root
    from shallow to deep water, so a few iterations reach machine precision. Scalars and
    broadcastable arrays are accepted. Raises ValueError for omega <= 0 or depth <= 0.
    """
    w = _positive("omega", omega)
    h = _positive("depth", depth)
    g = float(_positive("g", g))
    w, h = np.broadcast_arrays(w, h)
    y = w * w * h / g
    x = y / np.tanh(y ** 0.75) ** (2.0 / 3.0)
    for _ in range(maxiter):
        t = np.tanh(x)
        dx = (x * t - y) / (t + x * (1.0 - t * t))
        x = x - dx
        if np.all(np.abs(dx) <= rtol * x):
            break
    return (x / h)[()]


def omega_from_k(k, depth, g: float = G):
    """Angular frequency omega = sqrt(g k tanh(k h)) [rad/s] (linear dispersion relation)."""
    k = _positive("k", k)
    h = _positive("depth", depth)
    return np.sqrt(g * k * np.tanh(k * h))[()]


def wavelength(omega, depth, g: float = G):
    """Wavelength L = 2 pi / k [m], k from the dispersion relation."""
    return (2.0 * np.pi / wavenumber(omega, depth, g))[()]


def phase_speed(omega, depth, g: float = G):
    """Phase speed c = omega / k [m/s]."""
    return (np.asarray(omega, dtype=float) / wavenumber(omega, depth, g))[()]


def group_speed(omega, depth, g: float = G):
    """Group speed cg = c/2 (1 + 2kh / sinh 2kh) [m/s] (Dean & Dalrymple 1991, sec. 4.9)."""
    k = wavenumber(omega, depth, g)
    n = 0.5 * (1.0 + _x_over_sinh(2.0 * k * np.asarray(depth, dtype=float)))
    return (n * np.asarray(omega, dtype=float) / k)[()]


def bottom_layer_attenuation(omega, depth, nu, g: float = G):
    """Spatial amplitude attenuation k_i [1/m] of a linear progressive wave by the laminar
    boundary layer on a no-slip bottom: a(x) = a0 exp(-k_i x), with
    k_i = 2 k^2 sqrt(nu / 2 omega) / (2 k h + sinh 2 k h).

    Hunt (1952), La Houille Blanche 7, 836-842, without side walls: the Stokes layer's mean
    dissipation rho U_b^2 sqrt(nu omega / 2) / 2 (U_b = a omega / sinh kh) drains the energy
    flux rho g a^2 cg / 2. Used to tell a wall's viscous damping from the rest of a wave
    tank's decay (an artificial viscosity acts as nu = alpha h c0 / 8, Monaghan 2005).
    """
    nu = np.asarray(nu, dtype=float)
    if not np.all(nu >= 0.0):
        raise ValueError(f"nu must be >= 0, got {nu!r}")
    omega = _positive("omega", omega)
    k = wavenumber(omega, depth, g)
    kh2 = 2.0 * k * np.asarray(depth, dtype=float)
    with np.errstate(over="ignore"):
        return (2.0 * k * k * np.sqrt(nu / (2.0 * omega)) / (kh2 + np.sinh(kh2)))[()]


def biesel_piston(kh):
    """Piston wavemaker transfer function H/S = 2(cosh 2kh - 1)/(sinh 2kh + 2kh).

    H is the progressive wave height far from the paddle, S the full stroke (Biesel & Suquet 1951;
    Dean & Dalrymple 1991, sec. 6.2). Evaluated as the identical tanh(kh) / n with
    n = (1 + 2kh/sinh 2kh)/2, which keeps full precision as kh -> 0 (H/S -> kh) and does not
    overflow as kh -> infinity (H/S -> 2). Raises ValueError for kh <= 0.
    """
    kh = _positive("kh", kh)
    return (2.0 * np.tanh(kh) / (1.0 + _x_over_sinh(2.0 * kh)))[()]


def stroke_for_height(H, omega, depth, g: float = G):
    """Full piston stroke S = H / (H/S)(kh) [m] that generates waves of height H (Biesel transfer)."""
    kh = wavenumber(omega, depth, g) * np.asarray(depth, dtype=float)
    return (np.asarray(H, dtype=float) / biesel_piston(kh))[()]


@dataclass(frozen=True)
class LinearWave:
    """Progressive linear (Airy) wave of height H travelling in +x over depth h.

    eta = H/2 cos(theta), theta = k x - omega t + phase; potential
    phi = (H/2)(g/omega) cosh(k(z+h))/cosh(kh) sin(theta) (Dean & Dalrymple 1991, ch. 3-4).
    """

    height: float
    omega: float
    depth: float
    g: float = G
    phase: float = 0.0
    rho: float = 1000.0

    def __post_init__(self):
        if not self.height >= 0.0:
            raise ValueError(f"height must be >= 0, got {self.height!r}")
        _ = self.k

    @cached_property
    def k(self) -> float:
        """Wavenumber [rad/m] from the dispersion relation."""
        return float(wavenumber(self.omega, self.depth, self.g))

    @property
    def kh(self) -> float:
        """Relative depth k h."""
        return self.k * self.depth

    @property
    def wavelength(self) -> float:
        """L = 2 pi / k [m]."""
        return 2.0 * np.pi / self.k

    @property
    def period(self) -> float:
        """T = 2 pi / omega [s]."""
        return 2.0 * np.pi / self.omega

    @property
    def c(self) -> float:
        """Phase speed omega / k [m/s]."""
        return self.omega / self.k

    @property
    def cg(self) -> float:
        """Group speed c/2 (1 + 2kh / sinh 2kh) [m/s]."""
        return 0.5 * self.c * (1.0 + float(_x_over_sinh(2.0 * self.kh)))

    @property
    def steepness(self) -> float:
        """Wave steepness H / L."""
        return self.height / self.wavelength

    def _theta(self, x, t):
        return self.k * np.asarray(x, dtype=float) - self.omega * np.asarray(t, dtype=float) + self.phase

    def _profiles(self, z):
        """cosh(k(z+h))/sinh(kh), sinh(k(z+h))/sinh(kh), cosh(k(z+h))/cosh(kh), written with
        exponentials e^{kz}, e^{-k(z+2h)} so that deep water does not overflow."""
        k, h = self.k, self.depth
        z = np.asarray(z, dtype=float)
        a = np.exp(k * z)
        b = np.exp(-k * (z + 2.0 * h))
        q = np.exp(-2.0 * k * h)
        return (a + b) / (1.0 - q), (a - b) / (1.0 - q), (a + b) / (1.0 + q)

    def elevation(self, x, t):
        """Free-surface elevation eta = H/2 cos(k x - omega t + phase) [m]."""
        return (0.5 * self.height * np.cos(self._theta(x, t)))[()]

    def velocity(self, x, z, t):
        """Orbital velocity (u, w) [m/s] at (x, z), z upward from the still water level:
        u = (H/2) omega cosh(k(z+h))/sinh(kh) cos(theta), w = (H/2) omega sinh(k(z+h))/sinh(kh) sin(theta).
        """
        th = self._theta(x, t)
        ch_s, sh_s, _ = self._profiles(z)
        a = 0.5 * self.height * self.omega
        return (a * ch_s * np.cos(th))[()], (a * sh_s * np.sin(th))[()]

    def dynamic_pressure(self, x, z, t):
        """Dynamic pressure p_d = rho g (H/2) cosh(k(z+h))/cosh(kh) cos(theta) [Pa]
        (total pressure p = p_d - rho g z, linearised Bernoulli)."""
        th = self._theta(x, t)
        _, _, ch_c = self._profiles(z)
        return (self.rho * self.g * 0.5 * self.height * ch_c * np.cos(th))[()]
