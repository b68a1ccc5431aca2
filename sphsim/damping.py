"""Damping layers (sponges) at the ends of a wave tank.

Fluid velocities in [x0, x0 + L] are relaxed toward zero after every step with the quadratic
profile DualSPHysics uses (Altomare et al. 2017):
    v <- v max(0, 1 - dt r_max ((x - x0) / L)^2),
so the strength grows smoothly from zero at the start of the layer. The previous time level
of the Verlet scheme is relaxed with the same factor, or the leapfrog would bring the removed
velocity back one step later.
"""

from __future__ import annotations

from functools import lru_cache

import numba as nb
import numpy as np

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


@lru_cache(maxsize=64)
def layer_reflection(omega: float, length: float, r_max: float, depth: float,
                     g: float = 9.81, power: float = 2.0, samples: int = 2001) -> float:
    """|R|, the share of a linear wave's amplitude that a damping layer ending at a wall sends
    back, by the mild-slope equation (Berkhoff 1972) through the layer:
        (C phi')' + k^2 C phi = 0,  C = (omega / k)^2 n,  n = (1 + 2 k d / sinh 2 k d) / 2,
    with the damped dispersion relation omega (omega + i r) = g k tanh(k d) (the relaxation
    -r u of apply_damping in the momentum equation, e^(-i omega t)), r = r_max (s)^power over
    the layer's fraction s, and phi' = 0 at the wall. An estimate for slowly varying k, not
    for the SPH's particles: it tells which frequencies a layer returns. A layer of length
    L(omega) with r_max = 10 1/s at omega = 7 rad/s, deep water: about 1.5% at omega, 14% at
    0.75 omega, 54% at 0.5 omega (docs/validation/sway.md, session 29); the wave tank's layer
    1.7%, the order of the K_r 0.006-0.010 measured there. In deep water the damped equation
    dissipates and |R| <= 1; in finite depth its n is complex and need not, and for strong
    damping in a layer short against the wave |R| can come out above 1 (114% at 4.55 rad/s for
    a 0.745 m layer in 0.6 m of water): there the estimate says only that most comes back."""
    from scipy.integrate import solve_ivp
    from .theory import wavenumber

    k0 = float(wavenumber(omega, depth, g))
    xs = np.linspace(0.0, length, samples)
    r = r_max * (xs / length) ** power
    ks = np.empty(samples, complex)
    k = complex(k0)
    for i in range(samples):  # Newton on g k tanh(k d) = omega (omega + i r), continued in x
        rhs = omega * (omega + 1j * r[i])
        for _ in range(60):
            t = np.tanh(k * depth)
            f = g * k * t - rhs
            k -= f / (g * (t + k * depth * (1.0 - t * t)))
            if abs(f) < 1e-13 * abs(rhs):
                break
        ks[i] = k

    def coeff(kk):
        q = 2.0 * kk * depth
        n = 0.5 * (1.0 + (q / np.sinh(q) if abs(q) < 700 else 0.0))
        return (omega / kk) ** 2 * n

    cs = np.array([coeff(kk) for kk in ks])

    def rhs(x, y):
        kk = np.interp(x, xs, ks.real) + 1j * np.interp(x, xs, ks.imag)
        c = np.interp(x, xs, cs.real) + 1j * np.interp(x, xs, cs.imag)
        phi, psi = y[0] + 1j * y[1], y[2] + 1j * y[3]  # psi = C phi'
        d_phi, d_psi = psi / c, -kk * kk * c * phi
        return [d_phi.real, d_phi.imag, d_psi.real, d_psi.imag]

    sol = solve_ivp(rhs, (length, 0.0), [1.0, 0.0, 0.0, 0.0], rtol=1e-9, atol=1e-12,
                    max_step=length / 200.0)
    phi = sol.y[0, -1] + 1j * sol.y[1, -1]
    dphi = (sol.y[2, -1] + 1j * sol.y[3, -1]) / coeff(complex(k0))
    incoming = 0.5 * (phi + dphi / (1j * k0))
    reflected = 0.5 * (phi - dphi / (1j * k0))
    return float(abs(reflected / incoming))
