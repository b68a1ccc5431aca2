"""Continuity equation, seed eq. (6): d rho_i/dt = rho_i sum_j V_j v_ij . grad_i W_ij."""

import numba as nb


@nb.njit(cache=True, inline="always")
def continuity_pair(rho_i, vol_j, uij, vij, gwx, gwy):
    return rho_i * vol_j * (uij * gwx + vij * gwy)
