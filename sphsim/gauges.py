"""Wave gauges and point probes, measured during the run from the particles around them.

Gauge (free-surface elevation at a given x): the fluid fraction
    phi(z) = sum_j V_j W(|(x_g, z) - x_j|, h)
is about 1 inside the fluid and falls to about 1/2 at the free surface (half the kernel
support is filled there). The gauge climbs its vertical line from the bottom in steps of
dx/4 and takes the level where phi crosses 1/2, interpolated linearly between the two points
around it; the first crossing from below wins, so spray above the surface is ignored. This is
the kernel-summed threshold that DualSPHysics' gauges use (mass summed against half the
reference mass), normalised by the particle volume.

Probe (velocity and pressure at a given point): Shepard interpolation over fluid neighbours,
f = sum_j V_j f_j W_j / sum_j V_j W_j, NaN where the point is dry (sum below 0.1).
"""

from __future__ import annotations

from functools import lru_cache

import numba as nb
import numpy as np

from .kernels import kernel_id, kernel_w
from .particles import FLUID


@nb.njit(cache=True, inline="always")
def point_cell(px, pz, xmin, ymin, size, nx, ny):
    """Cell of a point on the neighbour grid, -1 outside its usable part."""
    fx = (px - xmin) / size
    fy = (pz - ymin) / size
    if fx < 1.0 or fy < 1.0 or fx >= nx - 1 or fy >= ny - 1:
        return -1
    return int(fy) * nx + int(fx)


@nb.njit(cache=True, inline="always")
def _fraction(K, px, pz, x, y, m, rho, kind, cell_start, xmin, ymin, size, nx, ny, h):
    c = point_cell(px, pz, xmin, ymin, size, nx, ny)
    if c < 0:
        return 0.0
    h2 = 4.0 * h * h
    s = 0.0
    for dyc in range(-1, 2):
        row = c + dyc * nx
        for j in range(cell_start[row - 1], cell_start[row + 2]):
            if kind[j] != FLUID:
                continue
            dx = px - x[j]
            dy = pz - y[j]
            r2 = dx * dx + dy * dy
            if r2 < h2:
                s += m[j] / rho[j] * kernel_w(r2 ** 0.5, h, K)
    return s


@lru_cache(maxsize=None)
def make_gauges(kernel: str):
    K = kernel_id(kernel)

    @nb.njit(cache=True, parallel=True)
    def gauge_levels(gx, z0, z1, dz, x, y, m, rho, kind, cell_start, xmin, ymin, size, nx, ny, h):
        """Free-surface level at each gauge x (NaN when the line is dry)."""
        out = np.full(gx.size, np.nan)
        for g in nb.prange(gx.size):
            z = z0
            prev = _fraction(K, gx[g], z, x, y, m, rho, kind, cell_start, xmin, ymin, size, nx,
                             ny, h)
            wet = prev >= 0.5
            while z < z1:
                zn = z + dz
                cur = _fraction(K, gx[g], zn, x, y, m, rho, kind, cell_start, xmin, ymin, size,
                                nx, ny, h)
                if cur >= 0.5:
                    wet = True
                elif wet:
                    out[g] = z + dz * (prev - 0.5) / (prev - cur)
                    break
                prev = cur
                z = zn
        return out

    @nb.njit(cache=True)
    def probe_values(px, pz, x, y, u, v, p, m, rho, kind, cell_start, xmin, ymin, size, nx, ny,
                     h):
        """(u, v, p) at each probe by Shepard interpolation."""
        n = px.size
        out = np.full((3, n), np.nan)
        h2 = 4.0 * h * h
        for k in range(n):
            c = point_cell(px[k], pz[k], xmin, ymin, size, nx, ny)
            if c < 0:
                continue
            sw = 0.0
            su = 0.0
            sv = 0.0
            sp = 0.0
            for dyc in range(-1, 2):
                row = c + dyc * nx
                for j in range(cell_start[row - 1], cell_start[row + 2]):
                    if kind[j] != FLUID:
                        continue
                    dx = px[k] - x[j]
                    dy = pz[k] - y[j]
                    r2 = dx * dx + dy * dy
                    if r2 < h2:
                        wv = m[j] / rho[j] * kernel_w(r2 ** 0.5, h, K)
                        sw += wv
                        su += wv * u[j]
                        sv += wv * v[j]
                        sp += wv * p[j]
            if sw > 0.1:
                out[0, k] = su / sw
                out[1, k] = sv / sw
                out[2, k] = sp / sw
        return out

    return gauge_levels, probe_values
