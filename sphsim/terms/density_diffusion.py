"""delta-SPH density diffusion (Molteni & Colagrossi 2009), with the hydrostatic correction of
Fourtakis et al. (2019) as in DualSPHysics' DDT:

D_i = delta h c0 sum_j psi_ij . grad_i W_ij V_j,
psi_ij = 2 [(rho_j - rho_i) - rho^H_ij] r_ji / (r^2 + 0.01 h^2),
rho^H_ij = rho0 [(1 + rho0 g.(x_j - x_i) / B)^(1/gamma) - 1]   (0 without the correction),
used here to first order, rho0^2 g.(x_j - x_i) / (gamma B): within the support the argument is
below 1e-2, the neglected term is below 1e-5 of it, and the linear form is exactly
antisymmetric in i, j, so the term conserves the density sum.

Without the correction the term diffuses the hydrostatic density profile itself, so the rows
next to the bottom lose density steadily in still water. Applied between fluid particles only.
"""

import numba as nb


@nb.njit(cache=True, inline="always")
def density_diffusion_molteni2009(rho_i, rho_j, drho_hydro, r2F, r2, eta2, delta, h, c0, vol_j):
    # r_ji . grad_i W_ij = -r^2 F with grad_i W_ij = x_ij F
    return delta * h * c0 * 2.0 * (rho_j - rho_i - drho_hydro) * (-r2F) / (r2 + eta2) * vol_j


@nb.njit(cache=True, inline="always")
def hydrostatic_density_difference(dx, dy, gx, gy, coef):
    """rho^H_ij for x_i - x_j = (dx, dy), coef = rho0^2 / (gamma B) (Fourtakis et al. 2019)."""
    return -coef * (gx * dx + gy * dy)
