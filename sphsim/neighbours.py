"""Cell-linked list: particles binned on a grid of cell size 2h by a counting sort.

The arrays are reordered by cell so that neighbours are close in memory; a gather loop over
particle i then visits, for each of the three cell rows around i, one contiguous range of j
(the three cells of a row are consecutive in the cell numbering). The grid has a ring of one
empty cell around the domain, so that loop needs no bounds test: a particle that reaches that
ring, or leaves the grid, is put in the overflow bucket `ncell` that no loop visits.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import NamedTuple

import numba as nb
import numpy as np

from .kernels import kernel_dwdr, kernel_id, kernel_w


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


class Pairs(NamedTuple):
    """Neighbour pairs within the kernel support 2h, CSR by particle: the neighbours of i are
    j[start[i]:start[i + 1]] (i itself and LOST particles left out), in the cell order of the
    gather loop, with the kernel values of each pair w = W(r_ij) and f = W'(r_ij) / r_ij (0
    for coincident particles, whose direction is undefined), so that grad_i W_ij = f x_ij."""

    start: np.ndarray
    j: np.ndarray
    w: np.ndarray
    f: np.ndarray


@nb.njit(cache=True, parallel=True)
def _count_pairs(x, y, cell, cell_start, nx, ncell, r2max, count):
    for i in nb.prange(x.size):
        k = 0
        ci = cell[i]
        if ci < ncell:
            for dyc in range(-1, 2):
                row = ci + dyc * nx
                for j in range(cell_start[row - 1], cell_start[row + 2]):
                    dx = x[i] - x[j]
                    dy = y[i] - y[j]
                    if dx * dx + dy * dy < r2max and j != i:
                        k += 1
        count[i + 1] = k


@nb.njit(cache=True)
def _most_candidates(cell_start, nx, ny):
    """The largest number of particles in any 3 x 3 block of cells (the gather's candidates)."""
    most = 0
    for cy in range(1, ny - 1):
        for cx in range(1, nx - 1):
            c = cy * nx + cx
            k = 0
            for dyc in range(-1, 2):
                row = c + dyc * nx
                k += cell_start[row + 2] - cell_start[row - 1]
            most = max(most, k)
    return most


@lru_cache(maxsize=None)
def _make_fill(K: int):
    @nb.njit(cache=True, parallel=True)
    def fill(x, y, cell, cell_start, nx, ncell, h, cap, chunks, start, jj, w, f):
        # Candidates go to a local buffer without a branch (the index is written, the count
        # moves only for a pair within 2h), then the kernel runs over the pairs alone: the
        # unpredictable branch of one test per candidate cost more than the tests
        # (docs/validation/isph_profile.md, session 17). Same pairs, order and values.
        h2 = 4.0 * h * h
        n = x.size
        for t in nb.prange(chunks):
            bj = np.empty(cap, np.int32)
            br = np.empty(cap)
            for i in range(t * n // chunks, (t + 1) * n // chunks):
                ci = cell[i]
                if ci >= ncell:
                    continue
                k = 0
                xi = x[i]
                yi = y[i]
                for dyc in range(-1, 2):
                    row = ci + dyc * nx
                    for j in range(cell_start[row - 1], cell_start[row + 2]):
                        dx = xi - x[j]
                        dy = yi - y[j]
                        r2 = dx * dx + dy * dy
                        bj[k] = j
                        br[k] = r2
                        k += (r2 < h2) & (j != i)
                s = start[i]
                for m in range(k):
                    r = br[m] ** 0.5
                    jj[s + m] = bj[m]
                    w[s + m] = kernel_w(r, h, K)
                    f[s + m] = kernel_dwdr(r, h, K) / r if r > 0.0 else 0.0

    return fill


class PairBuffer:
    """Storage that `pair_list` builds into and reuses from one call to the next, so that a
    solver building lists every step does not take fresh pages from the system each time
    (first-touch page faults in the parallel fill cost about 1.4 ms of the dam break's 7.6 ms
    list at dx = 0.01 m). A list built into a buffer is valid until the next build into it."""

    def __init__(self):
        self.count = self.start = self.j = self.w = self.f = None

    def take(self, n: int):
        if self.count is None or self.count.size != n + 1:
            self.count = np.empty(n + 1, np.int64)
            self.start = np.empty(n + 1, np.int64)
        return self.count, self.start

    def arrays(self, m: int):
        if self.j is None or self.j.size < m:
            cap = m + m // 8 + 64
            self.j, self.w, self.f = np.empty(cap, np.int32), np.empty(cap), np.empty(cap)
        return self.j[:m], self.w[:m], self.f[:m]


def pair_list(x, y, cell, cell_start, grid: Grid, h: float, kernel: str,
              buf: PairBuffer | None = None) -> Pairs:
    """The pairs within 2h of particles sorted by `bin_particles` (those in the overflow
    bucket have none and are nobody's neighbour). One gather over the cells here, so that the
    several sums of an ISPH step (free surface, shifting, prediction, pressure matrix,
    gradient) run over about 19 pairs a particle instead of the 61 candidates of the 3 x 3
    cells and take W and W' from the list rather than evaluate them each time: 1.3 against
    6.7 ms for the renormalised gradient of the dam break at dx = 0.01 m (23,618 particles,
    2 threads), for 8 ms to build the list (docs/validation/isph_profile.md, session 16).
    Memory: 20 bytes a pair. With `buf` the arrays are views of its storage (see PairBuffer).
    """
    n = x.size
    buf = PairBuffer() if buf is None else buf
    count, start = buf.take(n)
    count[0] = 0
    _count_pairs(x, y, cell, cell_start, grid.nx, grid.ncell, 4.0 * h * h, count)
    np.cumsum(count, out=start)
    m = int(start[-1])
    jj, w, f = buf.arrays(m)
    cap = _most_candidates(cell_start, grid.nx, grid.ny) + 1
    _make_fill(kernel_id(kernel))(x, y, cell, cell_start, grid.nx, grid.ncell, h, cap,
                                  8 * nb.get_num_threads(), start, jj, w, f)
    return Pairs(start, jj, w, f)
