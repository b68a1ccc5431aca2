"""Tait equation of state (Monaghan 1994; Batchelor 1967): p = B ((rho/rho0)^gamma - 1),
B = rho0 c0^2 / gamma, and its inverse."""

import numba as nb
import numpy as np


@nb.njit(cache=True, parallel=True)
def tait_pressure_into(rho, p, kind, rho0, B, gamma, fluid):
    """p of the particles of kind `fluid`, on all threads; gamma = 7 (water, every bundled case)
    by products instead of pow: 0.49 -> 0.014 ms for the dam break's 20,000 fluid particles on
    one thread (session 36), the same numbers to a few ulp."""
    if gamma == 7.0:
        for i in nb.prange(rho.size):
            if kind[i] == fluid:
                r = rho[i] / rho0
                r3 = r * r * r
                p[i] = B * (r3 * r3 * r - 1.0)
    else:
        for i in nb.prange(rho.size):
            if kind[i] == fluid:
                p[i] = B * ((rho[i] / rho0) ** gamma - 1.0)


def tait_density(p, rho0, B, gamma):
    """Density for pressure p (numpy, any shape)."""
    return rho0 * np.power(1.0 + np.asarray(p, dtype=np.float64) / B, 1.0 / gamma)


@nb.njit(cache=True, inline="always")
def tait_density_scalar(p, rho0, B, gamma):
    return rho0 * (1.0 + p / B) ** (1.0 / gamma)
