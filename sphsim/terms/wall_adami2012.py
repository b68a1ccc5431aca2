"""Wall pressure of boundary particles extrapolated from the fluid (Adami, Hu & Adams 2012, eq. 27):

p_w = [sum_f p_f W_wf + (g - a_w) . sum_f rho_f r_wf W_wf] / sum_f W_wf,   r_wf = x_w - x_f,

clipped at zero so a wall never pulls fluid, and rho_w from the inverse equation of state.
The three layers of wall particles (seed §2.2) then enter continuity and momentum like fluid
particles. Chosen over the seed's dynamic dummy particles because it holds the fluid at the
wall without the h-wide gap that dynamic boundaries open, gives the hydrostatic wall pressure
directly, and carries a moving wall's acceleration (piston, floating section).
"""

from functools import lru_cache

import numba as nb

from ..kernels import kernel_id, kernel_w
from ..particles import BOUNDARY, FLUID
from .eos import tait_density_scalar


@lru_cache(maxsize=None)
def make_wall_pressure(kernel: str):
    K = kernel_id(kernel)

    @nb.njit(cache=True, parallel=True)
    def wall_pressure(x, y, rho, p, kind, bax, bay, cell, cell_start, nx, h, gx, gy,
                      rho0, B, gamma):
        n = x.size
        h2 = 4.0 * h * h
        for i in nb.prange(n):
            if kind[i] != BOUNDARY:
                continue
            c = cell[i]
            sw = 0.0
            sp = 0.0
            srx = 0.0
            sry = 0.0
            for dyc in range(-1, 2):
                row = c + dyc * nx
                for j in range(cell_start[row - 1], cell_start[row + 2]):
                    if kind[j] != FLUID:
                        continue
                    dx = x[i] - x[j]
                    dy = y[i] - y[j]
                    r2 = dx * dx + dy * dy
                    if r2 >= h2:
                        continue
                    wij = kernel_w(r2 ** 0.5, h, K)
                    sw += wij
                    sp += p[j] * wij
                    srx += rho[j] * dx * wij
                    sry += rho[j] * dy * wij
            if sw > 0.0:
                pw = (sp + (gx - bax[i]) * srx + (gy - bay[i]) * sry) / sw
                if pw < 0.0:
                    pw = 0.0
            else:
                pw = 0.0
            p[i] = pw
            rho[i] = tait_density_scalar(pw, rho0, B, gamma)

    return wall_pressure
