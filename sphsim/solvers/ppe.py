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

import time
import warnings

import numba as nb
import numpy as np
import scipy.sparse as sp

from ..buffers import ArrayPool
from ..particles import BOUNDARY, FLUID
from .multigrid import csr_arrays, product

UNKNOWN_FLUID, UNKNOWN_WALL, DIRICHLET, IGNORED = 0, 1, -1, -2


@nb.njit(cache=True, inline="always")
def laplacian_coef(m_j, rho_i, rho_j, F, r2, eta2):
    """Off-diagonal A_ij (<= 0) of the Shao & Lo (2003) Laplacian; F = W'(r) / r."""
    rs = rho_i + rho_j
    return m_j * 8.0 * F * r2 / (rs * rs * (r2 + eta2))


@nb.njit(cache=True)
def _laplacian_row(i, x, y, m, rho, start, jj, pf, eta2, cols, vals, fill):
    diag = 0.0
    k = fill
    for q in range(start[i], start[i + 1]):
        j = jj[q]
        dx = x[i] - x[j]
        dy = y[i] - y[j]
        a = laplacian_coef(m[j], rho[i], rho[j], pf[q], dx * dx + dy * dy, eta2)
        diag -= a
        cols[k] = j
        vals[k] = a
        k += 1
    return diag, k


@nb.njit(cache=True, parallel=True)
def _assemble_laplacian(x, y, m, rho, unknown, start, jj, pf, h):
    """CSR of A over all particles with unknown[i] (index map: their rank); entries to
    known particles are returned apart (rows, cols into all particles, values) so the
    caller moves them to the right-hand side."""
    n = m.size
    eta2 = 0.01 * h * h
    count = np.zeros(n + 1, np.int64)
    for i in nb.prange(n):
        if unknown[i] >= 0:
            count[i + 1] = start[i + 1] - start[i] + 1  # + diagonal
    row0 = np.cumsum(count)
    cols_all = np.empty(row0[-1], np.int64)
    vals_all = np.empty(row0[-1])
    for i in nb.prange(n):
        if unknown[i] >= 0:
            diag, k = _laplacian_row(i, x, y, m, rho, start, jj, pf, eta2, cols_all, vals_all,
                                     row0[i])
            cols_all[k] = i
            vals_all[k] = diag
    return row0, cols_all, vals_all


def laplacian_matrix(parts, pairs, h, unknown_mask):
    """(A, B, idx): A the SPD matrix over the unknown particles (indices idx into the particle
    arrays), B the coupling to every particle, so A p_u = b - B p for given known values p;
    `pairs` from neighbours.pair_list."""
    n = parts.n
    idx = np.flatnonzero(unknown_mask)
    rank = np.full(n, -1, np.int64)
    rank[idx] = np.arange(idx.size)
    start, cols, vals = _assemble_laplacian(parts.x, parts.y, parts.m, parts.rho, rank,
                                            pairs.start, pairs.j, pairs.f, h)
    rows = np.repeat(np.arange(n), np.diff(start))
    r_unknown = rank[rows]
    c_unknown = rank[cols]
    inner = c_unknown >= 0
    A = sp.csr_matrix((vals[inner], (r_unknown[inner], c_unknown[inner])),
                      shape=(idx.size, idx.size))
    B = sp.csr_matrix((vals[~inner], (r_unknown[~inner], cols[~inner])), shape=(idx.size, n))
    return A, B, idx


@nb.njit(cache=True)
def _system_row(i, x, y, m, rho, code, order, start, jj, pf, eta2, gx, gy, pd, cols, vals,
                fill):
    diag = 0.0
    rhs = 0.0
    k = fill
    for q in range(start[i], start[i + 1]):
        j = jj[q]
        if code[j] == IGNORED:
            continue
        dx = x[i] - x[j]
        dy = y[i] - y[j]
        r2 = dx * dx + dy * dy
        a = laplacian_coef(m[j], rho[i], rho[j], pf[q], r2, eta2)
        diag -= a
        rhs -= a * (gx[i] * dx + gy[i] * dy)
        if code[j] == DIRICHLET:
            rhs -= a * pd[j]
        elif code[j] >= 0:
            cols[k] = order[j]
            vals[k] = a
            k += 1
    return diag, rhs, k


ROW_BITS = 7  # rows of more than 2**ROW_BITS entries (19-37 seen) take the slow path


@nb.njit(cache=True, inline="always")
def _sort_row(cols, vals, s, e, key, tmp):
    """Sort the row cols[s:e], vals[s:e] by column. In the local buffers key and tmp, with
    each key carrying its entry's place in the row (column * 2**ROW_BITS + place), the
    insertion sort moves one small array instead of two of the matrix: 5.7 against 7.1 ms for
    the dam break's assembly at dx = 0.01 m, 20.3 against 26.7 ms for the wave tank's, the
    same matrix (docs/validation/isph_profile.md, session 16)."""
    m = e - s
    if m > key.size:
        for a in range(s + 1, e):
            c = cols[a]
            v = vals[a]
            b = a - 1
            while b >= s and cols[b] > c:
                cols[b + 1] = cols[b]
                vals[b + 1] = vals[b]
                b -= 1
            cols[b + 1] = c
            vals[b + 1] = v
        return
    for a in range(m):
        key[a] = (np.int64(cols[s + a]) << ROW_BITS) | a
        tmp[a] = vals[s + a]
    for a in range(1, m):
        c = key[a]
        b = a - 1
        while b >= 0 and key[b] > c:
            key[b + 1] = key[b]
            b -= 1
        key[b + 1] = c
    for a in range(m):
        c = key[a]
        cols[s + a] = c >> ROW_BITS
        vals[s + a] = tmp[c & ((1 << ROW_BITS) - 1)]


@nb.njit(cache=True, parallel=True)
def _row_starts(code, order, start, jj):
    """Row pointer of the pressure system (rows by `order`): one entry for the diagonal and one
    for each neighbour with an unknown of its own."""
    n = code.size
    count = np.zeros(n + 1, np.int64)
    for i in nb.prange(n):
        k = 1
        if code[i] >= 0:
            for q in range(start[i], start[i + 1]):
                if code[jj[q]] >= 0:
                    k += 1
        count[order[i] + 1] = k
    return np.cumsum(count)


@nb.njit(cache=True, parallel=True)
def _fill_system(x, y, m, rho, code, order, start, jj, pf, h, gx, gy, pd, rhs, indptr, cols,
                 vals):
    n = x.size
    eta2 = 0.01 * h * h
    for i in nb.prange(n):
        key = np.empty(1 << ROW_BITS, np.int64)
        tmp = np.empty(1 << ROW_BITS)
        r = order[i]
        s = indptr[r]
        if code[i] >= 0:
            diag, b, k = _system_row(i, x, y, m, rho, code, order, start, jj, pf, eta2, gx, gy,
                                     pd, cols, vals, s)
            rhs[r] += b
        else:
            diag, k = 1.0, s
        cols[k] = r
        vals[k] = diag
        _sort_row(cols, vals, s, k + 1, key, tmp)


def assemble_system(x, y, m, rho, code, order, start, jj, pf, h, gx, gy, pd, rhs, pool=None):
    """Assembly of the ISPH pressure system over all particles, rows and columns numbered by
    `order` (the particle id, so the numbering does not change when the arrays are re-sorted
    and an AMG hierarchy stays valid from one step to the next).

    code[i]: UNKNOWN_FLUID and UNKNOWN_WALL rows carry the Laplacian; DIRICHLET rows (free
    surface) and IGNORED rows (walls out of reach of the fluid, lost particles) are identity
    rows, and no other row refers to them: a Dirichlet neighbour j adds to the diagonal and
    moves its known value pd[j] times the coefficient to the right-hand side, an ignored one is
    skipped (a natural Neumann edge). The matrix is symmetric for equal masses and positive
    definite once a Dirichlet particle is reachable.

    First-order consistency: each row i also gets sum_j a_ij x_ij . G_i on its right-hand side
    (a_ij = -A_ij >= 0), with G_i = (gx, gy)[i] a pressure gradient, which turns the row into
    sum_j a_ij [(p_i - p_j) - x_ij . G_i], zero for a linear field of gradient G_i whatever
    the neighbourhood (the corrected Laplacian of Schwaiger 2008 and Fatehi & Manzari 2011,
    with its gradient part taken from a known field so the matrix stays symmetric). In the
    interior sum_j a_ij x_ij vanishes and the term does nothing; at the free surface and the
    walls, where the plain Laplacian of a linear field is not zero, it removes the error that
    would otherwise lift still water at the surface. Fluid rows take G_i from the pressure of
    the last step; wall rows take G = rho (g - a_w) (a_w the wall's acceleration), which makes
    them a discrete Neumann condition p_w - p_j = rho (g - a_w) . x_wj: the wall pressure
    continues the fluid's with the hydrostatic and inertial gradient, as Adami et al. (2012)
    extrapolate it in WCSPH.

    The arrays come from `pool` (a buffers.ArrayPool) when given: a solver that assembles
    every step then refills the arrays of a matrix it no longer holds instead of taking fresh
    pages."""
    indptr = _row_starts(code, order, start, jj)
    # 32-bit indices where they fit, as scipy and pyamg keep them: scipy would otherwise scan
    # and copy 64-bit ones into a second array at every step (at 1e6 particles, 37 million
    # entries)
    idx = np.int32 if max(indptr[-1], x.size) <= np.iinfo(np.int32).max else np.int64
    nnz = int(indptr[-1])
    if pool is None:
        indptr = indptr.astype(idx, copy=False)
        cols, vals = np.empty(nnz, idx), np.empty(nnz)
    else:
        ip = pool.take("indptr", indptr.size, idx)
        ip[:] = indptr
        indptr = ip
        cols, vals = pool.take("indices", nnz, idx), pool.take("data", nnz, np.float64)
    _fill_system(x, y, m, rho, code, order, start, jj, pf, h, gx, gy, pd, rhs, indptr, cols,
                 vals)
    return indptr, cols, vals


def system_matrix(parts, code, pairs, h, gx, gy, pd, rhs, pool=None):
    """The ISPH pressure matrix (scipy CSR, rows by particle id) over the pairs of
    neighbours.pair_list; see `assemble_system`."""
    n = parts.n
    indptr, cols, vals = assemble_system(parts.x, parts.y, parts.m, parts.rho, code, parts.id,
                                         pairs.start, pairs.j, pairs.f, h, gx, gy, pd, rhs,
                                         pool)
    A = sp.csr_matrix((vals, cols, indptr), shape=(n, n))
    A.has_sorted_indices = True
    return A


@nb.njit(cache=True, parallel=True)
def wall_reach(kind, start, jj, out):
    """out[i] = 1 for boundary particles with a fluid particle within 2h (the pairs (start, jj)
    of neighbours.pair_list): the walls that take part in the pressure solve."""
    for i in nb.prange(kind.size):
        out[i] = 0
        if kind[i] != BOUNDARY:
            continue
        for q in range(start[i], start[i + 1]):
            if kind[jj[q]] == FLUID:
                out[i] = 1
                break


SMOOTHING = {"presmoother": ("gauss_seidel", {"sweep": "forward"}),
             "postsmoother": ("gauss_seidel", {"sweep": "backward"})}
"""The V-cycle's smoothers: a symmetric pair (see PressureSolver)."""


REFRESH_ITERATIONS = 5
"""A Galerkin refresh's cost in CG iterations, about: 18.6 ms against 3.2 ms an iteration on
the dam break at dx = 0.01 m (23,618 unknowns), 45 against 10.3 ms on the wave tank at
dx = 0.01 m (45,229 unknowns, twice the non-zeros a row), with multigrid.VCycle (session 17)."""


class CoarseSolve:
    """The coarsest level's solve (at most 100 unknowns) by its dense inverse, formed once per
    hierarchy (`factor`, in the set-up) from a Cholesky factor: the level's matrix is
    symmetric positive definite as a Galerkin product R A P of the SPD system; pyamg's
    pseudo-inverse where the factorisation fails or a pivot is below 1e-14 of the largest (a
    coarsest matrix singular to round-off). pyamg's default, the pseudo-inverse by SVD, took
    0.7-0.9 ms for 64 unknowns against 0.06 ms, once a refresh: every step of the dam break
    (amg.md, session 19); applied as a product, as pyamg applies its pseudo-inverse."""

    def __init__(self):
        self.A = None
        self.inv = None
        self.cholesky = False

    def factor(self, A):
        import scipy.linalg as sl
        dense = A.toarray()
        try:
            c = sl.cho_factor(dense, check_finite=False)
            d = np.abs(np.diag(c[0]))
            if not np.all(np.isfinite(c[0])) or d.min() <= 1e-7 * d.max():
                raise np.linalg.LinAlgError("singular to round-off")
            self.inv = sl.cho_solve(c, np.eye(dense.shape[0]), check_finite=False)
            self.cholesky = True
        except (np.linalg.LinAlgError, ValueError):
            self.inv = sl.pinv(dense)
            self.cholesky = False
        self.inv = np.ascontiguousarray(self.inv)  # one layout for numpy's product and numba's
        self.A = A

    def inverse(self, A):
        """The dense inverse (or pseudo-inverse) of the coarsest matrix A, factored when new."""
        if A is not self.A:
            self.factor(A)
        return self.inv

    def __call__(self, A, b):
        return self.inverse(A) @ b


def _coarse_solver(ml):
    """Give the hierarchy `ml` a CoarseSolve, factored now."""
    from pyamg.multilevel import coarse_grid_solver
    cs = CoarseSolve()
    cs.factor(ml.levels[-1].A)
    ml.coarse_solver = coarse_grid_solver(cs)
    ml.coarse_solver.sphsim = cs  # the compiled V-cycle (multigrid.VCycle) takes its inverse
    return ml


def _hierarchy(mats, old_levels, coarse_solver=None):
    """A pyamg MultilevelSolver on the level matrices `mats` with the interpolation P and
    restriction R of `old_levels`, the symmetric smoothers, and `coarse_solver` (a new
    CoarseSolve, factored now, when None): what a refresh and a fine-level update share."""
    from pyamg.multilevel import MultilevelSolver
    from pyamg.relaxation.smoothing import change_smoothers
    levels = []
    for k, Ak in enumerate(mats):
        lv = MultilevelSolver.Level()
        lv.A = Ak
        if k < len(mats) - 1:
            lv.P, lv.R = old_levels[k].P, old_levels[k].R
        levels.append(lv)
    ml = MultilevelSolver(levels)
    if coarse_solver is None:
        _coarse_solver(ml)
    else:
        ml.coarse_solver = coarse_solver
    change_smoothers(ml, SMOOTHING["presmoother"], SMOOTHING["postsmoother"])
    return ml


@nb.njit(cache=True, parallel=True)
def _sparsify_count(Ap, Aj, Ax, theta, scale, keep):
    n = Ap.size - 1
    for i in nb.prange(n):
        d = 0.0
        for k in range(Ap[i], Ap[i + 1]):
            if Aj[k] == i:
                d = Ax[k]
        scale[i] = np.sqrt(theta * abs(d))
    for i in nb.prange(n):
        c = 0
        si = scale[i]
        for k in range(Ap[i], Ap[i + 1]):
            j = Aj[k]
            c += (j == i) | (abs(Ax[k]) >= si * scale[j])
        keep[i + 1] = c


@nb.njit(cache=True, parallel=True)
def _sparsify_fill(Ap, Aj, Ax, scale, Sp, Sj, Sx):
    """Branch-free (the test drops about half the entries, unpredictably): every entry is
    written and the slot advances only for a kept one."""
    for i in nb.prange(Ap.size - 1):
        q = Sp[i]
        end = Sp[i + 1]
        lumped = 0.0
        dpos = q
        si = scale[i]
        for k in range(Ap[i], Ap[i + 1]):
            j = Aj[k]
            a = Ax[k]
            diag = j == i
            kept = diag | (abs(a) >= si * scale[j])
            if diag:
                dpos = q
            if q < end:  # a dropped last entry must not write into the next row
                Sj[q] = j
                Sx[q] = a
            q += kept
            lumped += 0.0 if kept else a
        Sx[dpos] += lumped


def sparsify(A, theta, pool=None):
    """The matrix the AMG hierarchy is built on and smooths with: A with each off-diagonal
    coupling below theta sqrt(a_ii a_jj) in size (a symmetric test, so the result stays
    symmetric) moved onto its row's diagonal, which keeps the row sums and so the weak
    diagonal dominance and the image of the constant vector (Bienz, Falgout, Gropp, Olson &
    Schroder 2016, "Reducing parallel communication in algebraic multigrid through
    sparsification", SIAM J. Sci. Comput. 38(5), with the dropped entries lumped onto the
    diagonal). CG still runs on A; the preconditioner is the V-cycle of this matrix. The SPH
    Laplacian's couplings fall off smoothly to the kernel's edge: at theta 0.02 the dam
    break's rows keep 10 of their 18.5 entries (docs/validation/amg.md, session 37). The
    arrays come from `pool` (a buffers.ArrayPool) when given."""
    n = A.shape[0]
    Ap, Aj, Ax = csr_arrays(A)
    scale = np.empty(n)
    keep = np.zeros(n + 1, np.int64)
    _sparsify_count(Ap, Aj, Ax, theta, scale, keep)
    nnz = int(keep.sum())
    if pool is None:
        Sp, Sj, Sx = (np.empty(n + 1, A.indptr.dtype), np.empty(nnz, A.indices.dtype),
                      np.empty(nnz))
    else:
        Sp, Sj, Sx = (pool.take("sparse_indptr", n + 1, A.indptr.dtype),
                      pool.take("sparse_indices", nnz, A.indices.dtype),
                      pool.take("sparse_data", nnz, np.float64))
    np.cumsum(keep, out=Sp)
    u = {4: np.uint32, 8: np.uint64}
    _sparsify_fill(Ap, Aj, Ax, scale, Sp.view(u[Sp.itemsize]), Sj.view(u[Sj.itemsize]), Sx)
    S = sp.csr_matrix((Sx, Sj, Sp), shape=A.shape, copy=False)
    S.has_sorted_indices = A.has_sorted_indices
    return S


class SolveFailed(RuntimeError):
    """The pressure solve did not converge, even with a fresh hierarchy and the fallback."""


class PressureSolver:
    """CG on the pressure system, preconditioned by a pyamg hierarchy that is kept from step to
    step (the system changes slowly and its numbering is fixed), with the new system put in
    its finest level before each solve that neither builds nor refreshes (`fine_update`,
    `_update_fine`: no Galerkin product), its coarse matrices
    recomputed from a new system (`refresh`, see `_refresh`), once a solve has taken more
    iterations than the one right after the last rebuild (still water never does), whenever
    the extra CG iterations of the stale hierarchy reach a refresh's cost (`_refresh_due`), and
    rebuilt (a hierarchy not refreshed yet gets a refresh first), with
    `rebuild: iterations` (default), when the count grows past `rebuild_factor` times the
    count after the last rebuild (and by more than 4); with `rebuild: cost`, once the time
    spent on iterations beyond that count adds up to the last rebuild's set-up time (the
    break-even rule of renting against buying). Either way at least every
    `rebuild_every` solves. Warm start from the previous pressure. When CG fails with a fresh
    hierarchy, Jacobi-preconditioned CG is tried with four times the iterations (AMG
    hierarchies are fragile when the free surface fragments); when that fails too,
    `SolveFailed` says what happened. When the set-up itself raises, Jacobi stands in for
    that solve (a warning, counted in `fallbacks`) and the next solve builds again.

    Smoothing: one forward Gauss-Seidel sweep before the coarse correction and one backward
    sweep after it. With R = P^T (both pyamg solvers, symmetric A) and the backward sweep the
    adjoint of the forward one, the V-cycle is a symmetric operator, as CG needs (Briggs,
    Henson & McCormick 2000, ch. 10; Saad 2003, sec. 13.2), at half the sweeps of pyamg's
    default symmetric sweeps before and after (for smoothed aggregation the default is block
    Gauss-Seidel, which costs 2.6 times more per V-cycle on the wave tank's system:
    docs/validation/amg.md). The refresh builds its own levels rather than call pyamg's
    `change_solve_matrix`, which replaces the fine matrix alone and resets the smoother to a
    forward sweep on both sides (pyamg 5.4), which is not symmetric."""

    def __init__(self, opts):
        _single_thread_blas()
        self.kind = opts.amg
        self.blocks = opts.smoother_blocks
        self.rtol = opts.rtol
        self.sparsify = opts.sparsify
        self.pool = ArrayPool()
        self.maxiter = opts.max_iterations
        self.policy = opts.rebuild
        self.factor = opts.rebuild_factor
        self.every = opts.rebuild_every
        self.refresh = opts.refresh
        self.slowed = False
        self.ref_base = 0
        self.ref_age = 0
        self.ref_excess = 0
        self.ref_rate = None
        self.ref_due = False
        self.ml = None
        self.refreshed = None
        self.fine_update = opts.fine_update
        self.current = None
        self.M = None
        self.setup_failed = False
        self.setup_error = None
        self.base = None
        self.age = 0
        self.last_setup = 0.0
        self.excess = 0.0
        self.stats = {"iterations": 0, "residual": 0.0, "setup_time": 0.0, "solve_time": 0.0,
                      "rebuilds": 0, "refreshes": 0, "fallbacks": 0, "total_iterations": 0,
                      "solves": 0, "fine_updates": 0}

    def _build(self, A):
        import pyamg
        t0 = time.perf_counter()
        ml = None
        try:
            if self.kind == "smoothed_aggregation":
                ml = _coarse_solver(pyamg.smoothed_aggregation_solver(
                    A, symmetry="symmetric", max_coarse=100, **SMOOTHING))
                M = vcycle(ml, self.blocks)
            elif self.kind == "ruge_stuben":
                ml = _coarse_solver(pyamg.ruge_stuben_solver(A, max_coarse=100, **SMOOTHING))
                M = vcycle(ml, self.blocks)
            else:
                M = _jacobi(A)
        except (ValueError, ArithmeticError, np.linalg.LinAlgError, IndexError) as e:
            # the set-up itself failed (a coarse level singular or empty on a fragmented
            # surface): Jacobi for this solve, a new hierarchy tried at the next
            ml, M = None, _jacobi(A)
            self.stats["fallbacks"] += 1
            self.setup_error = f"{type(e).__name__}: {e}"
            warnings.warn(f"AMG set-up failed ({self.setup_error}); Jacobi-preconditioned CG "
                          "for this solve", RuntimeWarning, stacklevel=2)
        self.last_setup = time.perf_counter() - t0
        self.stats["setup_time"] += self.last_setup
        self.stats["rebuilds"] += 1
        self.ml, self.M, self.base, self.age, self.excess = ml, M, None, 0, 0.0
        self.current = ml
        self.setup_failed = ml is None and self.kind != "none"

    def _refresh(self, A):
        """Galerkin refresh: the kept hierarchy's interpolation P and restriction R = P^T with
        the coarse matrices recomputed from the new system, A_(l+1) = R_l A_l P_l, and a new
        coarsest-level inverse. The particles' coupling changes a little each step, and the
        surface particles' rows switch between identity and Laplacian; a hierarchy used as it
        is goes stale within one or two steps (dam break, dx = 0.02 m: 8 CG iterations fresh,
        15 a step later, 30 six steps later), while the refreshed one keeps 9-13 for 15 steps
        at a quarter to a half of a rebuild's cost (6 against 23 ms there, 21 against 37 ms at
        dx = 0.01 m; docs/validation/amg.md). The V-cycle stays symmetric (R = P^T, symmetric
        A_l, the same smoothers)."""
        from .galerkin import galerkin_product
        t0 = time.perf_counter()
        mats = [A]
        for old in self.ml.levels[:-1]:
            Ak = mats[-1]
            if old.R.format == old.P.format == Ak.format == "csr":
                mats.append(galerkin_product(old.R, Ak, old.P))
            else:
                mats.append((old.R @ Ak @ old.P).tocsr())
        ml = _hierarchy(mats, self.ml.levels)
        self.refreshed = self.current = ml
        self.M = vcycle(ml, self.blocks)
        t = time.perf_counter() - t0
        self.stats["setup_time"] += t
        self.stats["refreshes"] += 1

    def _update_fine(self, A):
        """The current hierarchy with its finest matrix replaced by the system being solved,
        the coarse levels (matrices, interpolation, the coarsest inverse) kept as they are:
        the V-cycle's smoothing and residual on the finest level then act on the new system
        at the cost of the cycle's arrays alone (no Galerkin product). A hierarchy used as it
        is smooths with the last refreshed system's matrix; the stale coarse levels cost less.
        On the dam break at dx = 0.01 m (30 steps from t = 0.5 s) this alone, in place of every
        Galerkin refresh, gave 12.3 CG iterations a step against 11.4 with a refresh before
        every solve (amg.md, session 19). The cycle stays symmetric (R = P^T, symmetric
        levels, the same smoothers)."""
        t0 = time.perf_counter()
        base = self.current
        ml = _hierarchy([A] + [L.A for L in base.levels[1:]], base.levels, base.coarse_solver)
        self.current = ml
        self.M = vcycle(ml, self.blocks, reuse=getattr(self.M, "cycle", None))
        self.stats["setup_time"] += time.perf_counter() - t0
        self.stats["fine_updates"] += 1

    def _refresh_due(self):
        """Whether to refresh before this solve. A kept hierarchy j solves past its last refresh
        makes CG take more iterations than a refreshed one; a refresh costs about
        REFRESH_ITERATIONS of them. Refresh once the excess since the last refresh adds up to
        that (rent or buy, within twice the best cost: the developed wave tank at dx = 0.01 m
        refreshes every five steps), and before every solve once one stale solve's excess per
        solve of age (`ref_rate`) has reached it (the dam break at dx = 0.01 m: 6 to 15
        iterations more one step stale), as every solve was refreshed before session 17
        (docs/validation/amg.md). Counted in iterations, not seconds, so that a run repeats
        to the bit."""
        if self.ref_due or self.ref_rate is None:
            return True
        return max(self.ref_rate, self.ref_excess) >= REFRESH_ITERATIONS

    def _cg(self, A, b, x0, M, maxiter):
        from .cg import cg
        t0 = time.perf_counter()
        x, info, its = cg(A, b, x0, M, self.rtol, maxiter)
        self.last_solve = time.perf_counter() - t0
        self.stats["solve_time"] += self.last_solve
        return x, info, its

    def solve(self, A, b, x0):
        """x with A x = b to the relative tolerance; raises SolveFailed."""
        st = self.stats
        refreshed = False
        S = A
        if self.sparsify > 0 and self.kind != "none":
            t0 = time.perf_counter()
            S = sparsify(A, self.sparsify, self.pool)
            st["setup_time"] += time.perf_counter() - t0
        if self.M is None or self.age >= self.every or self.setup_failed or \
                self.ml is not None and self.ml.levels[0].A.shape != S.shape:
            self._build(S)
        elif self.refresh and self.ml is not None and self.slowed and self._refresh_due():
            self._refresh(S)
            refreshed = True
        elif self.fine_update and self.current is not None and self.current.levels[0].A is not S:
            self._update_fine(S)
        x, info, its = self._cg(A, b, x0, self.M, self.maxiter)
        fresh = self.age == 0
        if info != 0 and not fresh:
            self._build(S)
            x, info, its = self._cg(A, b, x0, self.M, self.maxiter)
            fresh = True
        if info != 0 and self.kind != "none":
            st["fallbacks"] += 1
            x, info, its2 = self._cg(A, b, x0, _jacobi(A), 4 * self.maxiter)
            its += its2
            self.M = None
        t0 = time.perf_counter()
        bn = float(np.linalg.norm(b))
        res = float(np.linalg.norm(b - product(A, x))) / bn if bn > 0 else 0.0
        st["solve_time"] += time.perf_counter() - t0  # the check is the solve's cost too
        st["iterations"], st["residual"] = its, res
        st["total_iterations"] += its
        st["solves"] += 1
        if info != 0 or not np.isfinite(res):
            raise SolveFailed(f"pressure solve did not converge: relative residual {res:.3g} "
                              f"after {its} CG iterations (tolerance {self.rtol:g}, "
                              f"preconditioner {self.kind}, then Jacobi)")
        if self.M is not None:
            if fresh or refreshed or self.base is None:
                self.ref_base, self.ref_age, self.ref_excess, self.ref_due = its, 0, 0, False
            else:
                excess = max(its - self.ref_base, 0)
                self.ref_age += 1
                self.ref_excess += excess
                self.ref_rate = excess / self.ref_age
            if fresh or self.base is None:
                self.base = max(its, 1)
            else:
                if self.policy == "cost":
                    self.excess += max(its - self.base, 0) * self.last_solve / max(its, 1)
                    over = self.excess > self.last_setup
                else:
                    over = its > max(self.factor * self.base, self.base + 4)
                # a hierarchy that has not been refreshed yet gets a refresh before a rebuild
                if over and (refreshed or not self.refresh or self.ml is None):
                    self.M = None
                elif over:
                    self.ref_due = True
            self.slowed = self.slowed or its > self.base
            self.age += 1
        return x


def _single_thread_blas():
    """Limit BLAS to one thread for the rest of the process. Its only calls here are the dense
    solves on the coarsest AMG level (at most 100 unknowns); OpenBLAS's idle threads spin after
    each and take the cores from numba's loops (threadpoolctl limits the libraries loaded at the
    call, so scipy's and pyamg's are imported first): the ISPH dam break (dx = 0.02, Ruge-Stuben)
    ran 49 ms a step with OpenBLAS's two threads, 32 ms with one (docs/validation/amg.md)."""
    import pyamg  # noqa: F401  (loads scipy's own OpenBLAS, which numpy's import does not)
    import scipy.linalg  # noqa: F401
    from threadpoolctl import threadpool_limits
    threadpool_limits(limits=1, user_api="blas")


def vcycle(ml, blocks: int = 1, reuse=None):
    """One V-cycle of the pyamg hierarchy `ml` from a zero guess, as a LinearOperator for CG
    (with `blocks` > 1, the large levels smoothed by hybrid Gauss-Seidel, multigrid.VCycle;
    `reuse`, an earlier VCycle whose coarse levels this one shares, saves their set-up).
    pyamg's own `aspreconditioner` runs `solve(b, maxiter=1)`, which also forms the residual
    b - A x before and after the cycle for its stopping test: two fine-level products per CG
    iteration that the preconditioner does not use. This applies the cycle alone, pyamg's
    `MultilevelSolver.__solve` with its level loops compiled (multigrid.VCycle, the same
    operator to the last bit); for a hierarchy that one does not take, pyamg's `__solve`, and
    with a pyamg that lacks it, `aspreconditioner`."""
    import scipy.sparse.linalg as spla

    from .multigrid import VCycle
    A = ml.levels[0].A
    if VCycle.supports(ml):
        cycle = VCycle(ml, blocks, reuse=reuse)
        op = spla.LinearOperator(A.shape, matvec=cycle, dtype=A.dtype)
        op.cycle = cycle
        return op
    cycle = getattr(ml, "_MultilevelSolver__solve", None)
    if cycle is None or len(ml.levels) == 1:
        return ml.aspreconditioner(cycle="V")

    def apply(b):
        b = np.ravel(b)
        x = np.zeros_like(b)
        cycle(0, x, b, "V")
        return x

    return spla.LinearOperator(A.shape, matvec=apply, dtype=A.dtype)


def _jacobi(A):
    import scipy.sparse.linalg as spla
    d = A.diagonal()
    inv = np.where(d != 0, 1.0 / np.where(d != 0, d, 1.0), 1.0)
    return spla.LinearOperator(A.shape, matvec=lambda r: inv * r, dtype=float)
