"""Preconditioned conjugate gradients for the pressure system: scipy's algorithm
(scipy.sparse.linalg.cg, Hestenes & Stiefel 1952 with a preconditioner). With the compiled
V-cycle (multigrid.VCycle) as the preconditioner the whole loop is one compiled call, its
products with the matrix on all threads (multigrid's CSR product, the same sums as scipy's)
and its inner products BLAS's as numpy's, so the same iterates to the last bit
(tests/test_isph.py); with any other preconditioner it is scipy's own."""
from __future__ import annotations

import numba as nb
import numpy as np

from . import multigrid
from .multigrid import _cycle, csr_arrays, matvec


@nb.njit(cache=True)
def _pcg(Ap, Aj, Ax, par, b, x, atol, maxiter, arrays):
    """CG iterations on A x = b from x (changed in place) with the V-cycle of the packed
    hierarchy `arrays` as preconditioner, until |b - A x| < atol: (0, iterations), or
    (maxiter, maxiter) when it did not get there. The steps and their order are scipy's."""
    n = b.size
    q = np.empty(n)
    r = np.empty(n)
    z = np.empty(n)
    p = np.empty(n)
    nonzero = False
    for i in range(n):
        if x[i] != 0.0:
            nonzero = True
            break
    if nonzero:
        matvec(par, Ap, Aj, Ax, x, q)
        for i in range(n):
            r[i] = b[i] - q[i]
    else:
        r[:] = b
    rho_prev = 1.0
    for it in range(maxiter):
        if np.sqrt(np.dot(r, r)) < atol:
            return 0, it
        _cycle(*arrays, r, z)
        rho = np.dot(r, z)
        if it > 0:
            beta = rho / rho_prev
            for i in range(n):
                p[i] = p[i] * beta + z[i]
        else:
            p[:] = z
        matvec(par, Ap, Aj, Ax, p, q)
        alpha = rho / np.dot(p, q)
        for i in range(n):
            x[i] += alpha * p[i]
        for i in range(n):
            r[i] -= alpha * q[i]
        rho_prev = rho
    return maxiter, maxiter


def cg(A, b, x0, M, rtol: float, maxiter: int):
    """(x, info, iterations) of CG on A x = b from x0, preconditioned by M (an operator with
    `matvec`), to |b - A x| < rtol |b|: what scipy.sparse.linalg.cg(A, b, x0, rtol=rtol,
    atol=0, maxiter=maxiter, M=M) returns, with the iterations its callback would count.
    info is 0 when converged, else the iterations made."""
    b = np.ascontiguousarray(b, dtype=np.float64)
    x = np.array(x0, dtype=np.float64)
    bnrm2 = np.linalg.norm(b)
    if bnrm2 == 0:
        return b.copy(), 0, 0
    cycle = getattr(M, "cycle", None)
    if cycle is not None and hasattr(cycle, "arrays") and maxiter > 0:
        Ap, Aj, Ax = csr_arrays(A)
        info, its = _pcg(Ap, Aj, Ax, A.shape[0] >= multigrid.PARALLEL_ROWS, b, x, rtol * bnrm2,
                         maxiter, cycle.arrays)
        return x, int(info), int(its)
    import scipy.sparse.linalg as spla
    its = [0]

    def count(_):
        its[0] += 1

    x, info = spla.cg(A, b, x0=x, rtol=rtol, atol=0.0, maxiter=maxiter, M=M, callback=count)
    return x, info, its[0]
