"""Cell-linked list: particles binned on a grid of cell size 2h by a counting sort.

The arrays are reordered by cell so that neighbours are close in memory; a gather loop over
particle i then visits, for each of the three cell rows around i, one contiguous range of j
(the three cells of a row are consecutive in the cell numbering). The grid has a ring of one
empty cell around the domain, so that loop needs no bounds test: a particle that reaches that
ring, or leaves the grid, is put in the overflow bucket `ncell` that no loop visits.
"""

from __future__ import annotations

from dataclasses import dataclass

import numba as nb
import numpy as np


@dataclass(frozen=True)
class Grid:
    xmin: float
    ymin: float
    size: float
    nx: int
    ny: int

    @classmethod
    def around(cls, xmin, xmax, ymin, ymax, size):
        """A grid covering [xmin, xmax] x [ymin, ymax] plus the empty ring."""
        nx = int(np.ceil((xmax - xmin) / size)) + 2
        ny = int(np.ceil((ymax - ymin) / size)) + 2
        return cls(xmin - size, ymin - size, float(size), nx, ny)

    @property
    def ncell(self) -> int:
        return self.nx * self.ny


@nb.njit(cache=True)
def bin_particles(x, y, active, xmin, ymin, size, nx, ny):
    """Counting sort by cell. Returns (perm, cell_start, cell, outside) in sorted order.

    perm: new order; cell_start[c]..cell_start[c+1] are the particles of cell c; cell: the
    cell of each particle in the new order (ncell for the overflow bucket); outside: per
    particle (new order) 1 if it is active but outside the usable grid.
    """
    n = x.size
    ncell = nx * ny
    c_of = np.empty(n, np.int64)
    out = np.zeros(n, np.int8)
    counts = np.zeros(ncell + 2, np.int64)
    inv = 1.0 / size
    for i in range(n):
        c = ncell
        if active[i]:
            fx = (x[i] - xmin) * inv
            fy = (y[i] - ymin) * inv
            if fx >= 1.0 and fy >= 1.0 and fx < nx - 1 and fy < ny - 1:
                c = int(fy) * nx + int(fx)
            else:
                out[i] = 1
        c_of[i] = c
        counts[c + 1] += 1
    for c in range(ncell + 1):
        counts[c + 1] += counts[c]
    cell_start = counts[: ncell + 2].copy()
    fill = counts.copy()
    perm = np.empty(n, np.int64)
    for i in range(n):
        c = c_of[i]
        perm[fill[c]] = i
        fill[c] += 1
    cell = np.empty(n, np.int64)
    outside = np.empty(n, np.int8)
    for k in range(n):
        cell[k] = c_of[perm[k]]
        outside[k] = out[perm[k]]
    return perm, cell_start, cell, outside


@nb.njit(cache=True, parallel=True)
def neighbour_lists(x, y, cell, cell_start, nx, ncell, radius):
    """CSR neighbour lists (offsets, indices) within `radius`, i itself included.

    Works on arrays already sorted by `bin_particles`; used by tests against a brute-force
    search and by solvers that assemble matrices.
    """
    n = x.size
    r2 = radius * radius
    counts = np.zeros(n + 1, np.int64)
    for i in nb.prange(n):
        c = cell[i]
        if c >= ncell:
            continue
        k = 0
        for dy in range(-1, 2):
            row = c + dy * nx
            for j in range(cell_start[row - 1], cell_start[row + 2]):
                ddx = x[i] - x[j]
                ddy = y[i] - y[j]
                if ddx * ddx + ddy * ddy < r2:
                    k += 1
        counts[i + 1] = k
    offsets = np.cumsum(counts)
    indices = np.empty(offsets[-1], np.int64)
    for i in nb.prange(n):
        c = cell[i]
        if c >= ncell:
            continue
        k = offsets[i]
        for dy in range(-1, 2):
            row = c + dy * nx
            for j in range(cell_start[row - 1], cell_start[row + 2]):
                ddx = x[i] - x[j]
                ddy = y[i] - y[j]
                if ddx * ddx + ddy * ddy < r2:
                    indices[k] = j
                    k += 1
    return offsets, indices
