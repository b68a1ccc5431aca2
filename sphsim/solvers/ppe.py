"""Pressure Poisson equation: matrix assembly in numba and a CG solve preconditioned by pyamg.

Laplacian (Shao & Lo 2003, after Cummins & Rudman 1999 and Morris et al. 1997):
    div(grad p / rho)_i = sum_j m_j 8 / (rho_i + rho_j)^2 (p_i - p_j) x_ij . grad_i W_ij / (r^2 + eta^2),
with eta^2 = 0.01 h^2. With x_ij . grad_i W_ij = r^2 F_ij (F < 0), the operator A p = -div(...)
has off-diagonal A_ij = m_j 8 F_ij r^2 / ((rho_i + rho_j)^2 (r^2 + eta^2)) <= 0 and the
diagonal minus their sum: symmetric when all masses are equal, positive definite once a
Dirichlet set (free-surface particles, p = 0) is removed. Dirichlet neighbours are moved to
the right-hand side (their value times A_ij), not written as identity rows.
"""

from __future__ import annotations

from functools import lru_cache

import numba as nb
import numpy as np
import scipy.sparse as sp

from ..kernels import get_kernel


@lru_cache(maxsize=None)
def make_laplacian(kernel: str):
    dwdr = get_kernel(kernel)[1]

    @nb.njit(cache=True)
    def _row(i, x, y, m, rho, unknown, cell, cell_start, nx, h, cols, vals, fill):
        h2 = 4.0 * h * h
        eta2 = 0.01 * h * h
        diag = 0.0
        k = fill
        ci = cell[i]
        for dyc in range(-1, 2):
            row = ci + dyc * nx
            for j in range(cell_start[row - 1], cell_start[row + 2]):
                if j == i:
                    continue
                dx = x[i] - x[j]
                dy = y[i] - y[j]
                r2 = dx * dx + dy * dy
                if r2 >= h2:
                    continue
                r = r2 ** 0.5
                F = dwdr(r, h) / r
                rs = rho[i] + rho[j]
                a = m[j] * 8.0 * F * r2 / (rs * rs * (r2 + eta2))
                diag -= a
                if cols is not None:
                    cols[k] = j
                    vals[k] = a
                k += 1
        return diag, k

    @nb.njit(cache=True, parallel=True)
    def assemble(x, y, m, rho, unknown, cell, cell_start, nx, h):
        """CSR of A over all particles with unknown[i] (index map: their rank); entries to
        known particles are returned apart (rows, cols into all particles, values) so the
        caller moves them to the right-hand side."""
        n = x.size
        count = np.zeros(n + 1, np.int64)
        for i in nb.prange(n):
            if unknown[i] >= 0:
                _, k = _row(i, x, y, m, rho, unknown, cell, cell_start, nx, h, None, None, 0)
                count[i + 1] = k + 1  # + diagonal
        start = np.cumsum(count)
        cols_all = np.empty(start[-1], np.int64)
        vals_all = np.empty(start[-1])
        for i in nb.prange(n):
            if unknown[i] >= 0:
                diag, k = _row(i, x, y, m, rho, unknown, cell, cell_start, nx, h, cols_all,
                               vals_all, start[i])
                cols_all[k] = i
                vals_all[k] = diag
        return start, cols_all, vals_all

    return assemble


def laplacian_matrix(parts, cell, cell_start, grid, h, kernel, unknown_mask):
    """(A, B, idx): A the SPD matrix over the unknown particles (indices idx into the particle
    arrays), B the coupling to every particle, so A p_u = b - B p for given known values p."""
    n = parts.n
    idx = np.flatnonzero(unknown_mask)
    rank = np.full(n, -1, np.int64)
    rank[idx] = np.arange(idx.size)
    start, cols, vals = make_laplacian(kernel)(parts.x, parts.y, parts.m, parts.rho, rank, cell,
                                               cell_start, grid.nx, h)
    rows = np.repeat(np.arange(n), np.diff(start))
    r_unknown = rank[rows]
    c_unknown = rank[cols]
    inner = c_unknown >= 0
    A = sp.csr_matrix((vals[inner], (r_unknown[inner], c_unknown[inner])),
                      shape=(idx.size, idx.size))
    B = sp.csr_matrix((vals[~inner], (r_unknown[~inner], cols[~inner])), shape=(idx.size, n))
    return A, B, idx
