"""Wall pressure of boundary particles extrapolated from the fluid (Adami, Hu & Adams 2012, eq. 27):

p_w = [sum_f p_f W_wf + (g - a_w) . sum_f rho_f r_wf W_wf] / sum_f W_wf,   r_wf = x_w - x_f,

and rho_w from the inverse equation of state. The weights are |W|: the seed's quartic kernel
(Liu & Liu 2003) dips below zero for 1.70 h < r < 2 h, and a wall particle in the tank's corner
block whose only fluid neighbour sits in that ring (at sqrt(5) dx with h = 1.3 dx) had
sum W < 0 and was given p = 0; the corner fluid particle, pushed less from that side, slid into
the corner at 1.07% of sqrt(g d) in still water (dx = 0.025 m; 0.08% with |W|).

The pressure is floored at minus the weighted mean pressure of the fluid neighbours, p_w >=
-mirror * max(sum_f p_f W_wf / sum_f W_wf, 0) (physics.wall_pressure_floor: 'mirror', mirror =
1, the default; 'zero', mirror = 0, is Adami et al.'s clip at zero, so that a wall never pulls
fluid). The dry wall rows above a free surface extrapolate to negative pressures; clipped at
zero they acted on the surface particle beside the wall (p_i about rho0 |g| dx / 2) as air at
p = 0 would, pushing it off the wall and down: 1.6% of sqrt(g d) in still water at dx =
0.025 m, 0.75% with the mirror floor, under which the pair term p_i + p_j of a dry wall particle
and the surface particles around it is zero on average, as the missing air's is. A fixed floor
(-rho0 |g| dx / 2) did as well in still water but pulled splashes at p = 0 onto dry walls (the
coarsest dam break, dx = 0.26 m, put a particle through the far wall at t = 1.45 s); the mirror
of a splash's pressure is zero, and that run stays clean.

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
                      rho0, B, gamma, mirror):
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
                    wij = abs(kernel_w(r2 ** 0.5, h, K))
                    sw += wij
                    sp += p[j] * wij
                    srx += rho[j] * dx * wij
                    sry += rho[j] * dy * wij
            if sw > 0.0:
                pw = (sp + (gx - bax[i]) * srx + (gy - bay[i]) * sry) / sw
                floor = -mirror * max(sp / sw, 0.0)
                if pw < floor:
                    pw = floor
            else:
                pw = 0.0
            p[i] = pw
            rho[i] = tait_density_scalar(pw, rho0, B, gamma)

    return wall_pressure
