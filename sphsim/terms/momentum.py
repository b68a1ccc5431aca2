"""Pressure part of the momentum equation, seed eq. (7):
dv_i/dt = -sum_j m_j (p_i/rho_i^2 + p_j/rho_j^2) grad_i W_ij (+ gravity, added once per particle),
and the still-water hydrostatic pressure that the hydrostatic split (WCSPH) and the dynamic
body force (terms/boundary_force.py) take out of it."""

import numba as nb


@nb.njit(cache=True, inline="always")
def pressure_pair(m_j, pr_i, pr_j):
    """Scalar factor s such that the pair adds s * grad_i W_ij to the acceleration of i;
    pr_i = p_i / rho_i^2 and pr_j as `pressure_over_rho2` gives them (a caller can take them
    from an array made once a step: the same numbers as computed in the pair)."""
    return -m_j * (pr_i + pr_j)


@nb.njit(cache=True, inline="always")
def pressure_over_rho2(p, rho):
    """p / rho^2 of one particle, the factor of its pressure in pressure_pair."""
    return p / (rho * rho)


@nb.njit(cache=True, inline="always")
def still_water_pressure(y, level, rg):
    """p_h = rho0 |g| (level - y)^+, the hydrostatic pressure under the still level (rg = rho0 |g|)."""
    return rg * max(level - y, 0.0)


@nb.njit(cache=True, inline="always")
def split_pressure(y, level, rg, onset):
    """Reference pressure of the hydrostatic split (solvers/wcsph.py) and its depth derivative,
    (p_r, dp_r/dd) at depth d = level - y: the gradient rises linearly from zero at the level
    to rho0 |g| at the onset depth d0 and stays there, p_r = rg d^2 / (2 d0) above d0 and
    rg (d - d0 / 2) below. Near the surface, where the split is wrong (the missing neighbours
    above a trough count as p = p_r instead of 0), p_r is second order in the depth; below d0
    the background left in the pair terms is rg d0 / 2 instead of rg d. d0 = 0: p_h itself."""
    d = level - y
    if d <= 0.0:
        return 0.0, 0.0
    if d >= onset:
        return rg * (d - 0.5 * onset), rg
    return rg * d * d / (2.0 * onset), rg * d / onset


@nb.njit(cache=True)
def pressure_less_reference(y, p, level, rg, onset, out):
    """out = p - p_r(y) for every particle: the pressures the split's pair terms carry."""
    for i in range(y.size):
        out[i] = p[i] - split_pressure(y[i], level, rg, onset)[0]
