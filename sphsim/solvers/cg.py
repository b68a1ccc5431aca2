"""Preconditioned conjugate gradients for the pressure system: scipy's algorithm
(scipy.sparse.linalg.cg, Hestenes & Stiefel 1952 with a preconditioner) with its products
with the matrix on all threads (multigrid's compiled CSR product, the same sums as scipy's),
so the same iterates to the last bit (tests/test_isph.py)."""
from __future__ import annotations

import numpy as np

from .multigrid import csr_arrays, products


def cg(A, b, x0, M, rtol: float, maxiter: int):
    """(x, info, iterations) of CG on A x = b from x0, preconditioned by M (an operator with
    `matvec`), to |b - A x| < rtol |b|: what scipy.sparse.linalg.cg(A, b, x0, rtol=rtol,
    atol=0, maxiter=maxiter, M=M) returns, with the iterations its callback would count.
    info is 0 when converged, else the iterations made."""
    Ap, Aj, Ax = csr_arrays(A)
    matvec = products(A.shape[0])[1]
    b = np.asarray(b, dtype=np.float64)
    x = np.array(x0, dtype=np.float64)
    bnrm2 = np.linalg.norm(b)
    if bnrm2 == 0:
        return b.copy(), 0, 0
    atol = rtol * bnrm2
    q = np.empty_like(b)
    if x.any():
        matvec(Ap, Aj, Ax, x, q)
        r = b - q
    else:
        r = b.copy()
    rho_prev, p = None, None
    for it in range(maxiter):
        if np.linalg.norm(r) < atol:
            return x, 0, it
        z = M.matvec(r)
        rho = np.dot(r, z)
        if it > 0:
            p *= rho / rho_prev
            p += z
        else:
            p = z.copy()
        matvec(Ap, Aj, Ax, p, q)
        alpha = rho / np.dot(p, q)
        x += alpha * p
        r -= alpha * q
        rho_prev = rho
    return x, maxiter, maxiter
