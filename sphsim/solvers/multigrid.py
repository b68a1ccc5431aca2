"""One V-cycle of a pyamg hierarchy, with the level loops in numba.

pyamg's cycle (`MultilevelSolver.__solve`) runs each level from Python: the smoother through
its Python wrapper, the residual b - A x, the restriction and the prolongation as scipy
products, each with its temporary arrays, on one thread. Here the same operations, in the same
order and with the same sums (so the same vector to the last bit, test_isph), run as compiled
loops on arrays kept from one cycle to the next, the residual, restriction and prolongation
of the larger levels on all threads; the Gauss-Seidel sweeps stay sequential, as they must to
be Gauss-Seidel. The coarsest level's solve is pyamg's own (its pseudo-inverse, BLAS).
docs/validation/amg.md (session 17) has the timings.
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
    ppe.PressureSolver has)."""

    def __init__(self, ml):
        self.ml = ml
        lv = ml.levels
        self.n = [L.A.shape[0] for L in lv]
        self.A = [csr_arrays(L.A) for L in lv[:-1]]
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
            _gs_forward(*self.A[lvl], x, bl)
            residual, matvec, _ = self.ops[lvl]
            residual(*self.A[lvl], x, bl, r)
            matvec(*self.R[lvl], r, bs[lvl + 1])
        xs[last][:] = self.ml.coarse_solver(self.ml.levels[-1].A, bs[last])
        for lvl in range(last - 1, -1, -1):
            self.ops[lvl][2](*self.P[lvl], xs[lvl + 1], xs[lvl])
            _gs_backward(*self.A[lvl], xs[lvl], bs[lvl])
        return x0
