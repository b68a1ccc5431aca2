"""Pressure part of the momentum equation, seed eq. (7):
dv_i/dt = -sum_j m_j (p_i/rho_i^2 + p_j/rho_j^2) grad_i W_ij (+ gravity, added once per particle)."""

import numba as nb


@nb.njit(cache=True, inline="always")
def pressure_pair(m_j, pr_i, p_j, rho_j):
    """Scalar factor s such that the pair adds s * grad_i W_ij to the acceleration of i."""
    return -m_j * (pr_i + p_j / (rho_j * rho_j))
