"""Tait equation of state (Monaghan 1994; Batchelor 1967): p = B ((rho/rho0)^gamma - 1),
B = rho0 c0^2 / gamma, and its inverse."""

import numba as nb
import numpy as np


@nb.njit(cache=True)
def tait_pressure_into(rho, p, kind, rho0, B, gamma, fluid):
    for i in range(rho.size):
        if kind[i] == fluid:
            p[i] = B * ((rho[i] / rho0) ** gamma - 1.0)


def tait_density(p, rho0, B, gamma):
    """Density for pressure p (numpy, any shape)."""
    return rho0 * np.power(1.0 + np.asarray(p, dtype=np.float64) / B, 1.0 / gamma)


@nb.njit(cache=True, inline="always")
def tait_density_scalar(p, rho0, B, gamma):
    return rho0 * (1.0 + p / B) ** (1.0 / gamma)
