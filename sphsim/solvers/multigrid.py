"""One V-cycle of a pyamg hierarchy, with the level loops in numba.

pyamg's cycle (`MultilevelSolver.__solve`) runs each level from Python: the smoother through
its Python wrapper, the residual b - A x, the restriction and the prolongation as scipy
products, each with its temporary arrays, on one thread. Here the same operations, in the same
order and with the same sums (so the same vector to the last bit, test_isph), run as compiled
loops on arrays kept from one cycle to the next, the residual, restriction and prolongation
of the larger levels on all threads. With `blocks` = 1 the Gauss-Seidel sweeps stay
sequential, as they must to be Gauss-Seidel, and the cycle is pyamg's to the bit; with more,
each large level's rows are cut into that many contiguous blocks swept at once, Gauss-Seidel
inside a block and Jacobi between blocks ("hybrid" Gauss-Seidel, as hypre's BoomerAMG runs on
several threads: Baker, Falgout, Kolev & Yang 2011, "Multigrid smoothers for ultraparallel
computing", SIAM J. Sci. Comput. 33). The particles are ordered by cell, so a block is a
compact region and few of its couplings cross to another. The coarsest level's solve is the
hierarchy's own (ppe.CoarseSolve, a dense Cholesky factor). docs/validation/amg.md (sessions 17, 19) has the
timings.
"""
from __future__ import annotations

import numba as nb
import numpy as np

PARALLEL_ROWS = 4000
"""Levels with at least this many rows run their products on all threads."""


def _make_sweep(forward: bool):
    """One Gauss-Seidel sweep, as pyamg's gauss_seidel(sweep='forward' or 'backward'); the
    direction is fixed at compile time (a run-time step cost the cycle 2%)."""

    @nb.njit(cache=True)
    def sweep(Ap, Aj, Ax, x, b):
        n = x.size
        for t in range(n):
            i = t if forward else n - 1 - t
            rsum = 0.0
            diag = 0.0
            for k in range(Ap[i], Ap[i + 1]):
                j = Aj[k]
                if j == i:
                    diag = Ax[k]
                else:
                    rsum += Ax[k] * x[j]
            if diag != 0.0:
                x[i] = (b[i] - rsum) / diag

    return sweep


_gs_forward = _make_sweep(True)
_gs_backward = _make_sweep(False)


def _make_block_sweep(forward: bool):
    """One hybrid Gauss-Seidel sweep over the row blocks [bounds[k], bounds[k + 1]), the blocks
    on all threads. Row i's couplings within its block are its entries first[i] to last[i]
    (the columns sorted, `block_ranges`); those across blocks, times x from before the sweep,
    are on the right-hand side already (`rhs` = b - c, `cross_residual`), so the result does
    not depend on the threads' timing. Forward, it is x <- x + (D + L_b)^-1 (b - A x) with L_b
    the strictly lower part of A within the blocks; backward, (D + U_b) = (D + L_b)^T for a
    symmetric A: the backward sweep is the forward one's adjoint, so the V-cycle with a
    forward sweep before and a backward one after stays symmetric, as CG needs. It converges
    where (D + L_b) + (D + L_b)^T - A = D - (the couplings across blocks) is positive
    definite, which weak diagonal dominance (the SPH Laplacian's rows) gives. The row update
    is written out here as in `_make_sweep`: shared as an inlined helper function, both
    sweeps ran 1.8 times slower (0.78 against 0.44 ms a forward sweep on the dam break's
    system, session 19)."""

    @nb.njit(cache=True, parallel=True)
    def sweep(Ap, Aj, Ax, first, last, x, rhs, bounds):
        for k in nb.prange(bounds.size - 1):
            lo = bounds[k]
            hi = bounds[k + 1]
            for t in range(hi - lo):
                i = lo + t if forward else hi - 1 - t
                rsum = 0.0
                diag = 0.0
                for q in range(first[i], last[i]):
                    j = Aj[q]
                    if j == i:
                        diag = Ax[q]
                    else:
                        rsum += Ax[q] * x[j]
                if diag != 0.0:
                    x[i] = (rhs[i] - rsum) / diag

    return sweep


_hgs_forward = _make_block_sweep(True)
_hgs_backward = _make_block_sweep(False)


@nb.njit(cache=True, parallel=True)
def _ranges(Ap, Aj, bounds, first, last):
    for k in nb.prange(bounds.size - 1):
        lo = bounds[k]
        hi = bounds[k + 1]
        for i in range(lo, hi):
            q = Ap[i]
            e = Ap[i + 1]
            while q < e and Aj[q] < lo:
                q += 1
            first[i] = q
            while q < e and Aj[q] < hi:
                q += 1
            last[i] = q


def block_ranges(Ap, Aj, bounds):
    """(first, last): row i's entries with a column in its own block are first[i] to last[i],
    for CSR arrays with each row's columns sorted."""
    n = Ap.size - 1
    first = np.empty(n, np.uint64)
    last = np.empty(n, np.uint64)
    _ranges(Ap, Aj, bounds, first, last)
    return first, last


@nb.njit(cache=True, parallel=True)
def cross_residual(Ap, Aj, Ax, first, last, x, b, out):
    """out = b - (the couplings across blocks) x: each row's entries outside first[i] to
    last[i], summed in the row's order."""
    for i in nb.prange(out.size):
        s = 0.0
        for q in range(Ap[i], first[i]):
            s += Ax[q] * x[Aj[q]]
        for q in range(last[i], Ap[i + 1]):
            s += Ax[q] * x[Aj[q]]
        out[i] = b[i] - s


@nb.njit(cache=True, inline="always")
def _row_dot(Mp, Mj, Mx, v, i):
    """Row i of M times v, summed in the row's order from 0 (as scipy's csr_matvec)."""
    s = 0.0
    for k in range(Mp[i], Mp[i + 1]):
        s += Mx[k] * v[Mj[k]]
    return s


def _make_products(parallel: bool):
    rows = nb.prange if parallel else range

    @nb.njit(cache=True, parallel=parallel)
    def residual(Ap, Aj, Ax, x, b, r):
        """r = b - A x."""
        for i in rows(r.size):
            r[i] = b[i] - _row_dot(Ap, Aj, Ax, x, i)

    @nb.njit(cache=True, parallel=parallel)
    def matvec(Mp, Mj, Mx, v, out):
        """out = M v."""
        for i in rows(out.size):
            out[i] = _row_dot(Mp, Mj, Mx, v, i)

    @nb.njit(cache=True, parallel=parallel)
    def add_matvec(Mp, Mj, Mx, v, out):
        """out += M v."""
        for i in rows(out.size):
            out[i] += _row_dot(Mp, Mj, Mx, v, i)

    return residual, matvec, add_matvec


_SERIAL = _make_products(False)
_PARALLEL = _make_products(True)


def products(rows: int):
    """(residual, matvec, add_matvec) for a matrix of this many rows: on all threads from
    PARALLEL_ROWS up."""
    return _PARALLEL if rows >= PARALLEL_ROWS else _SERIAL


def csr_arrays(M):
    """The CSR arrays, the indices as unsigned views: numba wraps negative indices of a
    signed type at run time, which made its matrix-vector loop twice as slow as scipy's
    (0.94 against 0.44 ms on the dam break's system at dx = 0.01 m; unsigned, 0.41)."""
    if M.format == "bsr":  # smoothed aggregation's, with 1 x 1 blocks (supports)
        M = M.tocsr()
    u = {4: np.uint32, 8: np.uint64}
    return (M.indptr.view(u[M.indptr.itemsize]), M.indices.view(u[M.indices.itemsize]),
            M.data)


class VCycle:
    """x = M b for the V-cycle of `ml` from a zero guess: pyamg's `__solve(0, x, b, 'V')` with
    x = 0 for a hierarchy whose smoothers are one forward Gauss-Seidel sweep before the coarse
    correction and one backward sweep after (ppe.SMOOTHING, which every hierarchy of
    ppe.PressureSolver has). With `blocks` > 1 the levels of at least `block_rows` rows are
    smoothed by hybrid Gauss-Seidel over that many row blocks (the module's docstring; default
    PARALLEL_ROWS); the smaller levels as pyamg does. `reuse`: an earlier VCycle whose levels
    with the same matrix objects keep its block ranges. A blocked level's matrix has its
    columns sorted in place (scipy's sort_indices) where they were not."""

    def __init__(self, ml, blocks: int = 1, block_rows: int | None = None, reuse=None):
        self.ml = ml
        block_rows = PARALLEL_ROWS if block_rows is None else block_rows
        lv = ml.levels
        self.n = [L.A.shape[0] for L in lv]
        self.bounds = [np.linspace(0, n, blocks + 1).astype(np.int64)
                       if blocks > 1 and n >= max(block_rows, blocks) else None
                       for n in self.n]
        for L, bd in zip(lv[:-1], self.bounds):
            if bd is not None and not L.A.has_sorted_indices:
                L.A.sort_indices()  # the block ranges need each row's columns in order
        self.A = [csr_arrays(L.A) for L in lv[:-1]]
        self.ranges = []
        for k, (a, bd) in enumerate(zip(self.A, self.bounds)):
            shared = (reuse is not None and k < len(reuse.ml.levels) - 1
                      and reuse.ml.levels[k].A is lv[k].A
                      and (reuse.bounds[k] is None) == (bd is None))
            if shared:
                self.ranges.append(reuse.ranges[k])
            else:
                self.ranges.append(block_ranges(a[0], a[1], bd) if bd is not None else None)
        self.R = [csr_arrays(L.R) for L in lv[:-1]]
        self.P = [csr_arrays(L.P) for L in lv[:-1]]
        self.ops = [products(n) for n in self.n]
        self.x = [None] + [np.empty(n) for n in self.n[1:]]
        self.b = [None] + [np.empty(n) for n in self.n[1:]]
        self.r = [np.empty(n) for n in self.n[:-1]]

    @staticmethod
    def supports(ml) -> bool:
        """Whether the hierarchy's levels are ones this cycle takes: CSR (or BSR with 1 x 1
        blocks, as smoothed aggregation makes for a scalar problem), float64."""
        try:
            for L in ml.levels[:-1]:
                for M in (L.A, L.R, L.P):
                    if M.dtype != np.float64 or not (
                            M.format == "csr" or M.format == "bsr" and M.blocksize == (1, 1)):
                        return False
            return len(ml.levels) > 1 and ml.levels[-1].A.dtype == np.float64
        except AttributeError:
            return False

    def __call__(self, b):
        b = np.ascontiguousarray(np.ravel(b), dtype=np.float64)
        last = len(self.n) - 1
        x0 = np.zeros_like(b)
        xs = [x0] + self.x[1:]
        bs = [b] + self.b[1:]
        for lvl in range(last):
            x, bl, r = xs[lvl], bs[lvl], self.r[lvl]
            if lvl:
                x[:] = 0.0
            residual, matvec, _ = self.ops[lvl]
            if self.bounds[lvl] is None:
                _gs_forward(*self.A[lvl], x, bl)
            else:  # x = 0: nothing across the blocks
                _hgs_forward(*self.A[lvl], *self.ranges[lvl], x, bl, self.bounds[lvl])
            residual(*self.A[lvl], x, bl, r)
            matvec(*self.R[lvl], r, bs[lvl + 1])
        xs[last][:] = self.ml.coarse_solver(self.ml.levels[-1].A, bs[last])
        for lvl in range(last - 1, -1, -1):
            self.ops[lvl][2](*self.P[lvl], xs[lvl + 1], xs[lvl])
            if self.bounds[lvl] is None:
                _gs_backward(*self.A[lvl], xs[lvl], bs[lvl])
            else:
                rhs = self.r[lvl]
                cross_residual(*self.A[lvl], *self.ranges[lvl], xs[lvl], bs[lvl], rhs)
                _hgs_backward(*self.A[lvl], *self.ranges[lvl], xs[lvl], rhs, self.bounds[lvl])
        return x0
