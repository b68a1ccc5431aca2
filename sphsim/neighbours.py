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
    """count[i + 1]: the particles j != i within sqrt(r2max) of i. The test runs on every
    candidate, i included (at distance 0, so always in range, and taken off after): a loop
    without the branch on j runs 22 -> 17 ms on 139,000 particles on one thread."""
    for i in nb.prange(x.size):
        k = 0
        ci = cell[i]
        if ci < ncell:
            xi = x[i]
            yi = y[i]
            for dyc in range(-1, 2):
                row = ci + dyc * nx
                for j in range(cell_start[row - 1], cell_start[row + 2]):
                    dx = xi - x[j]
                    dy = yi - y[j]
                    k += dx * dx + dy * dy < r2max
            k -= 1
        count[i + 1] = k


@nb.njit(cache=True, parallel=True)
def _fill_candidates(x, y, cell, cell_start, nx, ncell, r2max, start, jj, r2):
    """The j and the squared distance of each pair within sqrt(r2max), in the gather order, written straight into i's slots start[i]:start[i + 1] of the output:
    every candidate is written at the next free slot and the slot taken only when the pair is
    in range (no unpredictable branch: session 17), the write guarded by the slot count, which
    the test of _count_pairs fixes. 31 -> 22 ms on 139,000 particles on one thread, against
    the local buffer of each chunk copied out after (docs/validation/isph_profile.md, session
    35)."""
    for i in nb.prange(x.size):
        ci = cell[i]
        if ci >= ncell:
            continue
        k = start[i]
        e = start[i + 1]
        xi = x[i]
        yi = y[i]
        for dyc in range(-1, 2):
            row = ci + dyc * nx
            for j in range(cell_start[row - 1], cell_start[row + 2]):
                dx = xi - x[j]
                dy = yi - y[j]
                d2 = dx * dx + dy * dy
                if k < e:
                    jj[k] = j
                    r2[k] = d2
                k += (d2 < r2max) & (j != i)


@lru_cache(maxsize=None)
def _make_kernel_values(K: int):
    @nb.njit(cache=True, parallel=True)
    def kernel_values(h, w, f, r2max):
        """w = W(r), f = W'(r) / r from w = r^2 on entry, in one pass of its own: evaluated in
        the gather loop, the kernel cost 12 of its 26 ms at 95,000 particles on one thread,
        against 3 ms here (docs/validation/isph_profile.md, session 26). Pairs at r^2 >= r2max
        (candidates beyond 2h) get w = f = 0 by pair_list's own test, which the kernel's
        r / h >= 2 could miss by a rounding."""
        for k in nb.prange(w.size):
            r2 = w[k]
            if r2 < r2max:
                r = r2 ** 0.5
                w[k] = kernel_w(r, h, K)
                f[k] = kernel_dwdr(r, h, K) / r if r > 0.0 else 0.0
            else:
                w[k] = 0.0
                f[k] = 0.0

    return kernel_values


@nb.njit(cache=True, parallel=True)
def _count_within(x, y, cstart, cj, r2max, count):
    for i in nb.prange(x.size):
        k = 0
        xi = x[i]
        yi = y[i]
        for m in range(cstart[i], cstart[i + 1]):
            j = cj[m]
            dx = xi - x[j]
            dy = yi - y[j]
            k += dx * dx + dy * dy < r2max
        count[i + 1] = k


@nb.njit(cache=True, parallel=True)
def _fill_within(x, y, cstart, cj, r2max, start, jj, r2):
    for i in nb.prange(x.size):
        s = start[i]
        xi = x[i]
        yi = y[i]
        e = start[i + 1]
        for m in range(cstart[i], cstart[i + 1]):
            j = cj[m]
            dx = xi - x[j]
            dy = yi - y[j]
            d2 = dx * dx + dy * dy
            if s < e:  # as in _fill_candidates
                jj[s] = j
                r2[s] = d2
            s += d2 < r2max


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
        """j, w and f of m pairs."""
        if self.j is None or self.j.size < m:
            cap = m + m // 8 + 64
            self.j, self.w, self.f = np.empty(cap, np.int32), np.empty(cap), np.empty(cap)
        return self.j[:m], self.w[:m], self.f[:m]


def _candidates_into(x, y, cell, cell_start, grid: Grid, radius: float, buf):
    """Fill buf with the j and r^2 of the pairs within `radius` (CSR by particle); returns
    (start, j, r2, f), f the storage for W'/r."""
    n = x.size
    count, start = buf.take(n)
    count[0] = 0
    _count_pairs(x, y, cell, cell_start, grid.nx, grid.ncell, radius * radius, count)
    np.cumsum(count, out=start)
    jj, r2, f = buf.arrays(int(start[-1]))
    _fill_candidates(x, y, cell, cell_start, grid.nx, grid.ncell, radius * radius, start, jj,
                     r2)
    return start, jj, r2, f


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
    buf = PairBuffer() if buf is None else buf
    start, jj, w, f = _candidates_into(x, y, cell, cell_start, grid, 2.0 * h, buf)
    _make_kernel_values(kernel_id(kernel))(h, w, f, 4.0 * h * h)
    return Pairs(start, jj, w, f)


class Candidates(NamedTuple):
    """Pairs within 2h + skin of particles binned by `bin_particles`, CSR by particle like
    Pairs, without kernel values: a superset of the pairs within 2h after each particle has
    moved by at most skin / 2, from which `pairs_within` takes them without a gather over the
    cells."""

    start: np.ndarray
    j: np.ndarray
    skin: float


def candidate_pairs(x, y, cell, cell_start, grid: Grid, h: float, skin: float, kernel: str,
                    buf: PairBuffer | None = None) -> tuple[Candidates, Pairs]:
    """The candidates of `pairs_within` for moves of at most skin / 2 from (x, y), from the
    3 x 3 cells around each particle (the cells of pair_list, so that the pairs taken from them
    are those pair_list would find, in its order), and over the same candidates the kernel
    values at (x, y), zero beyond 2h: a list that sums weighted by W or W'/r can take in place of pairs_within at (x, y),
    with the same sums to the bit (its pairs within 2h are pairs_within's, in its order, and
    the others add exact zeros). A test that any neighbour passes without a weight (a flag,
    a maximum) must check r^2 < 4h^2 itself. Saves ISPH the list at x^n beside the
    candidates: 20 of 280 ms a step at 139,000 particles on one thread
    (docs/validation/isph_profile.md, session 35)."""
    buf = PairBuffer() if buf is None else buf
    start, jj, w, f = _candidates_into(x, y, cell, cell_start, grid, 2.0 * h + skin, buf)
    _make_kernel_values(kernel_id(kernel))(h, w, f, 4.0 * h * h)
    return Candidates(start, jj, float(skin)), Pairs(start, jj, w, f)


def pairs_within(x, y, cand: Candidates, h: float, kernel: str,
                 buf: PairBuffer | None = None) -> Pairs:
    """The pairs within 2h at positions (x, y) among the candidates `cand`, with their kernel
    values: the list pair_list gives with the same cells (same pairs, order and values), as
    long as no particle has moved by more than cand.skin / 2 since the candidates were found.
    About half of pair_list's cost (12 against 27 ms at 95,000 particles on one thread), for
    the ISPH step's two lists around shifting (docs/validation/isph_profile.md, session 26)."""
    n = x.size
    buf = PairBuffer() if buf is None else buf
    count, start = buf.take(n)
    count[0] = 0
    r2max = 4.0 * h * h
    _count_within(x, y, cand.start, cand.j, r2max, count)
    np.cumsum(count, out=start)
    jj, w, f = buf.arrays(int(start[-1]))
    _fill_within(x, y, cand.start, cand.j, r2max, start, jj, w)
    _make_kernel_values(kernel_id(kernel))(h, w, f, 4.0 * h * h)
    return Pairs(start, jj, w, f)


@nb.njit(cache=True)
def row_strips(cell_start, nx, ny, nstrip):
    """Bounds of up to `nstrip` strips of consecutive cell rows with about equal numbers of
    particles, every strip at least one row: strip s is rows bounds[s]:bounds[s + 1] of the
    interior rows 1 .. ny - 2. A pair loop that visits each pair once from its lower cell
    (the rest of i's row to the right, the row above) writes only into its strip's rows and
    the first row of the next strip, so the even strips can run in parallel, then the odd
    ones. The bounds depend on the particles alone, not on the thread count, so the sums are
    the same on any number of threads."""
    base = cell_start[nx]
    total = cell_start[(ny - 1) * nx] - base
    bounds = np.empty(nstrip + 1, np.int64)
    bounds[0] = 1
    k = 1
    for r in range(1, ny - 2):
        if k < nstrip and (cell_start[(r + 1) * nx] - base) * nstrip >= k * total:
            bounds[k] = r + 1
            k += 1
    bounds[k] = ny - 1
    return bounds[: k + 1]


@nb.njit(cache=True)
def strip_groups(bounds, cell_start, nx, colour, ngroup):
    """The strips of one colour (strips colour, colour + 2, ... of `row_strips`, numbered k =
    0, 1, ...) cut into `ngroup` runs of consecutive k with about equal numbers of particles:
    run g is k = groups[g]:groups[g + 1]. One run per thread balances the pair loop where a
    static split of the strips would not: late in the dam break the water is 30 rows deep and
    the rows hold 220-1,220 particles each, so the first half of the strips held 2.4 times the
    particles of the second (session 36). Which thread takes a strip does not change the sums."""
    ns = bounds.size - 1
    nk = (ns - colour + 1) // 2
    cum = np.zeros(nk + 1, np.int64)
    for k in range(nk):
        s = 2 * k + colour
        cum[k + 1] = cum[k] + cell_start[bounds[s + 1] * nx] - cell_start[bounds[s] * nx]
    groups = np.empty(ngroup + 1, np.int64)
    groups[0] = 0
    k = 0
    for g in range(1, ngroup):
        while k < nk and cum[k] * ngroup < g * cum[nk]:
            k += 1
        groups[g] = k
    groups[ngroup] = nk
    return groups
