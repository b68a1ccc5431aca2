"""Viscous terms. Each returns the factor that multiplies grad_i W_ij (artificial) or v_ij (laminar).

- viscosity_monaghan1992: artificial viscosity Pi_ij = -alpha c0 mu_ij / rho_bar_ij for
  approaching pairs, mu_ij = h v_ij.r_ij / (r^2 + 0.01 h^2) (Monaghan 1992, beta = 0). Against
  a wall it is a no-slip viscosity of nominally alpha h c0 / 8 (Monaghan 2005), hence the
  callers' alpha_w = alpha * physics.viscosity.wall_factor in fluid-wall pairs.
- viscosity_morris1997: laminar viscosity in the Lo & Shao (2002) form of Morris et al. (1997),
  sum_j m_j 4 nu r_ij.grad_i W_ij / ((rho_i + rho_j)(r^2 + 0.01 h^2)) v_ij.
"""

import numba as nb


@nb.njit(cache=True, inline="always")
def viscosity_monaghan1992(vr, r2, eta2, h, alpha, c0, rho_i, rho_j, m_j):
    if vr >= 0.0:
        return 0.0
    mu = h * vr / (r2 + eta2)
    pi_ij = -alpha * c0 * mu / (0.5 * (rho_i + rho_j))
    return -m_j * pi_ij


@nb.njit(cache=True, inline="always")
def viscosity_morris1997(r2F, r2, eta2, nu, rho_i, rho_j, m_j):
    return m_j * 4.0 * nu * r2F / ((rho_i + rho_j) * (r2 + eta2))
