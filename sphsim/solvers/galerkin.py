"""Sparse matrix products for the Galerkin coarse matrices R A P of a kept AMG hierarchy.

The ISPH pressure solve keeps its AMG interpolation P (and R = P^T) from step to step and
recomputes the coarse matrices A_(l+1) = R_l A_l P_l from each new system
(`ppe.PressureSolver._refresh`). scipy forms each product on one thread; this is the same
algorithm (Gustavson 1978: row i of A B accumulates A_ik B_k*, here with scipy's linked list
of the columns met, so that the columns come out in scipy's order, reverse order of first
appearance, exact zeros dropped), with the rows of the larger products split over the
threads and the indices read as unsigned (numba wraps signed indices at run time). The same
matrices to the last bit as scipy's `A @ B` (tests/test_isph.py); docs/validation/amg.md
(session 17) has the timings.
"""
from __future__ import annotations

import numba as nb
import numpy as np
import scipy.sparse as sp

PARALLEL_WORK = 50_000
"""Products with at least this many multiply-adds (about nnz(A) times B's entries a row) run
on all threads."""


def _make(parallel: bool):
    loop = nb.prange if parallel else range

    @nb.njit(cache=True, parallel=parallel)
    def count_rows(Ap, Aj, Bp, Bj, ncol, chunks, count):
        n = count.size - 1
        for t in loop(chunks):
            mark = np.full(ncol, -1, np.int64)
            for i in range(t * n // chunks, (t + 1) * n // chunks):
                c = 0
                for a in range(Ap[i], Ap[i + 1]):
                    k = Aj[a]
                    for b in range(Bp[k], Bp[k + 1]):
                        col = Bj[b]
                        if mark[col] != i:
                            mark[col] = i
                            c += 1
                count[i + 1] = c

    @nb.njit(cache=True, parallel=parallel)
    def fill_rows(Ap, Aj, Ax, Bp, Bj, Bx, ncol, chunks, Cp, Cj, Cx, kept):
        n = kept.size
        for t in loop(chunks):
            nxt = np.full(ncol, -1, np.int64)
            sums = np.zeros(ncol)
            for i in range(t * n // chunks, (t + 1) * n // chunks):
                head = -2
                length = 0
                for a in range(Ap[i], Ap[i + 1]):
                    k = Aj[a]
                    v = Ax[a]
                    for b in range(Bp[k], Bp[k + 1]):
                        col = Bj[b]
                        sums[col] += v * Bx[b]
                        if nxt[col] == -1:
                            nxt[col] = head
                            head = col
                            length += 1
                m = Cp[i]
                for _ in range(length):
                    if sums[head] != 0.0:
                        Cj[m] = head
                        Cx[m] = sums[head]
                        m += 1
                    tmp = head
                    head = nxt[head]
                    nxt[tmp] = -1
                    sums[tmp] = 0.0
                kept[i] = m - Cp[i]

    @nb.njit(cache=True, parallel=parallel)
    def compact(Cp, Cj, Cx, kept, Dp, Dj, Dx):
        for i in loop(kept.size):
            s = Cp[i]
            d = Dp[i]
            for q in range(kept[i]):
                Dj[d + q] = Cj[s + q]
                Dx[d + q] = Cx[s + q]

    return count_rows, fill_rows, compact


_SERIAL = _make(False)
_PARALLEL = _make(True)


def _unsigned(a):
    return a.view({4: np.uint32, 8: np.uint64}[a.itemsize])


def matmul(A, B):
    """A @ B for CSR float64 A, B, as scipy computes it (same columns, order and sums)."""
    A, B = sp.csr_matrix(A), sp.csr_matrix(B)
    if A.shape[1] != B.shape[0]:
        raise ValueError(f"shapes do not chain: {A.shape} @ {B.shape}")
    n, ncol = A.shape[0], B.shape[1]
    parallel = A.nnz * B.nnz >= PARALLEL_WORK * max(B.shape[0], 1)
    count_rows, fill_rows, compact = _PARALLEL if parallel else _SERIAL
    chunks = max(1, min(n, 8 * nb.get_num_threads())) if parallel else 1
    Ap, Aj, Bp, Bj = (_unsigned(a) for a in (A.indptr, A.indices, B.indptr, B.indices))
    count = np.zeros(n + 1, np.int64)
    count_rows(Ap, Aj, Bp, Bj, ncol, chunks, count)
    Cp = np.cumsum(count)
    idx = np.int32 if Cp[-1] < np.iinfo(np.int32).max else np.int64
    Cj = np.empty(Cp[-1], idx)
    Cx = np.empty(Cp[-1])
    kept = np.empty(n, np.int64)
    fill_rows(Ap, Aj, A.data, Bp, Bj, B.data, ncol, chunks, Cp, Cj, Cx, kept)
    if kept.sum() != Cp[-1]:  # exact zeros dropped, as scipy drops them
        Dp = np.zeros(n + 1, np.int64)
        np.cumsum(kept, out=Dp[1:])
        Dj = np.empty(Dp[-1], idx)
        Dx = np.empty(Dp[-1])
        compact(Cp, Cj, Cx, kept, Dp, Dj, Dx)
        Cp, Cj, Cx = Dp, Dj, Dx
    return sp.csr_matrix((Cx, Cj, Cp.astype(idx)), shape=(n, ncol))


def galerkin_product(R, A, P):
    """R A P as scipy gives `R @ A @ P`, which Python evaluates as (R @ A) @ P."""
    return matmul(matmul(R, A), P)
