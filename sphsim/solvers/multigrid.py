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
product with the dense inverse of the hierarchy's ppe.CoarseSolve. The whole cycle is one
compiled call on the hierarchy packed into joint arrays (`VCycle`), which solvers.cg's compiled
loop calls in turn. docs/validation/amg.md (sessions 17, 19, 37) has the timings.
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
                q += np.uint64(1)
            first[i] = q
            while q < e and Aj[q] < hi:
                q += np.uint64(1)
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


def csr_arrays(M):
    """The CSR arrays, the indices as unsigned views: numba wraps negative indices of a
    signed type at run time, which made its matrix-vector loop twice as slow as scipy's
    (0.94 against 0.44 ms on the dam break's system at dx = 0.01 m; unsigned, 0.41)."""
    if M.format == "bsr":  # smoothed aggregation's, with 1 x 1 blocks (supports)
        M = M.tocsr()
    u = {4: np.uint32, 8: np.uint64}
    return (M.indptr.view(u[M.indptr.itemsize]), M.indices.view(u[M.indices.itemsize]),
            M.data)


def product(A, x):
    """A x for a CSR matrix with the compiled product above (the same sums as scipy's), on all
    threads from PARALLEL_ROWS rows up."""
    out = np.empty(A.shape[0])
    matvec(A.shape[0] >= PARALLEL_ROWS, *csr_arrays(A),
           np.ascontiguousarray(x, dtype=np.float64), out)
    return out


_residual_s, _matvec_s, _add_matvec_s = _SERIAL
_residual_p, _matvec_p, _add_matvec_p = _PARALLEL


@nb.njit(cache=True)
def matvec(par, Mp, Mj, Mx, v, out):
    """out = M v, on all threads when `par`."""
    if par:
        _matvec_p(Mp, Mj, Mx, v, out)
    else:
        _matvec_s(Mp, Mj, Mx, v, out)


@nb.njit(cache=True)
def _down(Ap, Aj, Ax, first, last, bounds, par, x, b, r, Rp, Rj, Rx, bc):
    """A level on the way down: one forward sweep from x = 0, the residual r = b - A x and its
    restriction bc = R r. `bounds` empty: plain Gauss-Seidel; else hybrid over those blocks
    (x = 0: nothing across the blocks)."""
    x[:] = 0.0
    if bounds.size == 0:
        _gs_forward(Ap, Aj, Ax, x, b)
    else:
        _hgs_forward(Ap, Aj, Ax, first, last, x, b, bounds)
    if par:
        _residual_p(Ap, Aj, Ax, x, b, r)
        _matvec_p(Rp, Rj, Rx, r, bc)
    else:
        _residual_s(Ap, Aj, Ax, x, b, r)
        _matvec_s(Rp, Rj, Rx, r, bc)


@nb.njit(cache=True)
def _up(Ap, Aj, Ax, first, last, bounds, par, x, b, r, Pp, Pj, Px, xc):
    """A level on the way up: the coarse correction x += P xc, then one backward sweep (hybrid:
    the couplings across blocks, at x from before the sweep, moved to the right-hand side r)."""
    if par:
        _add_matvec_p(Pp, Pj, Px, xc, x)
    else:
        _add_matvec_s(Pp, Pj, Px, xc, x)
    if bounds.size == 0:
        _gs_backward(Ap, Aj, Ax, x, b)
    else:
        cross_residual(Ap, Aj, Ax, first, last, x, b, r)
        _hgs_backward(Ap, Aj, Ax, first, last, x, r, bounds)


@nb.njit(cache=True)
def _level(n, cAp, cf, cl, aoff, bnd, boff, xv, bv, rv, voff, lvl):
    """Level lvl's slices of the packed arrays: its matrix's row pointers (level >= 1), block
    ranges, block bounds and its x, b and r."""
    nl, v = n[lvl], voff[lvl]
    return (cAp[aoff[lvl]:aoff[lvl] + nl + 1], cf[v:v + nl], cl[v:v + nl],
            bnd[boff[lvl]:boff[lvl + 1]], xv[v:v + nl], bv[v:v + nl], rv[v:v + nl])


@nb.njit(cache=True)
def _cycle(n, par, A0p, A0j, A0x, f0, l0, cAp, cAj, cAx, cf, cl, aoff, Rp, Rj, Rx, roff,
           Pp, Pj, Px, poff, bnd, boff, inv, xv, bv, rv, voff, b, x):
    """x = the V-cycle applied to b from a zero guess, on the packed hierarchy of `VCycle`
    (level 0's matrix apart, the coarser levels' matrices, every level's R and P and work
    vectors concatenated, each level's slice from its offsets)."""
    L = n.size - 1
    for lvl in range(L):
        Ap, f, la, bd, xl, bl, rl = _level(n, cAp, cf, cl, aoff, bnd, boff, xv, bv, rv, voff, lvl)
        _, _, _, _, _, bc, _ = _level(n, cAp, cf, cl, aoff, bnd, boff, xv, bv, rv, voff, lvl + 1)
        R = Rp[roff[lvl]:roff[lvl] + n[lvl + 1] + 1]
        if lvl == 0:
            _down(A0p, A0j, A0x, f0, l0, bd, par[0], x, b, rl, R, Rj, Rx, bc)
        else:
            _down(Ap, cAj, cAx, f, la, bd, par[lvl], xl, bl, rl, R, Rj, Rx, bc)
    _, _, _, _, xc, bc, _ = _level(n, cAp, cf, cl, aoff, bnd, boff, xv, bv, rv, voff, L)
    xc[:] = np.dot(inv, bc)
    for lvl in range(L - 1, -1, -1):
        Ap, f, la, bd, xl, bl, rl = _level(n, cAp, cf, cl, aoff, bnd, boff, xv, bv, rv, voff, lvl)
        _, _, _, _, xc, _, _ = _level(n, cAp, cf, cl, aoff, bnd, boff, xv, bv, rv, voff, lvl + 1)
        P = Pp[poff[lvl]:poff[lvl] + n[lvl] + 1]
        if lvl == 0:
            _up(A0p, A0j, A0x, f0, l0, bd, par[0], x, b, rl, P, Pj, Px, xc)
        else:
            _up(Ap, cAj, cAx, f, la, bd, par[lvl], xl, bl, rl, P, Pj, Px, xc)


def _pack(mats):
    """The CSR matrices of the list in joint arrays: their row pointers (uint64, each shifted
    to its matrix's place in the joint column and value arrays) one after another, each
    n_k + 1 long, with the start of each; their columns as uint32 and values as float64,
    joined."""
    ptrs, cols, vals, starts = [], [], [], []
    nz = row = 0
    for M in mats:
        p, j, v = csr_arrays(M)
        starts.append(row)
        ptrs.append(p.astype(np.uint64) + np.uint64(nz))
        cols.append(j.astype(np.uint32, copy=False))
        vals.append(np.asarray(v, dtype=np.float64))
        nz += v.size
        row += p.size
    empty = [np.zeros(0, np.uint64)]
    return (np.concatenate(ptrs or empty), np.concatenate(cols or [np.zeros(0, np.uint32)]),
            np.concatenate(vals or [np.zeros(0)]), np.asarray(starts + [row], np.int64))


class VCycle:
    """x = M b for the V-cycle of `ml` from a zero guess: pyamg's `__solve(0, x, b, 'V')` with
    x = 0 for a hierarchy whose smoothers are one forward Gauss-Seidel sweep before the coarse
    correction and one backward sweep after (ppe.SMOOTHING, which every hierarchy of
    ppe.PressureSolver has), and whose coarsest solve is a ppe.CoarseSolve (its dense inverse
    applied as a product, here in the compiled cycle). With `blocks` > 1 the levels of at
    least `block_rows` rows are smoothed by hybrid Gauss-Seidel over that many row blocks (the
    module's docstring; default PARALLEL_ROWS); the smaller levels as pyamg does. The whole
    cycle is one compiled call (`_cycle`) on the hierarchy packed into joint arrays: the
    finest matrix as it is, the coarser levels' matrices, all R and P, the block bounds and
    the work vectors, each level a slice (called level by level from Python, the cycle's 20-odd
    calls cost 0.35 of its 1.2 ms on the dam break's system at dx = 0.01 m: amg.md, session
    37). `reuse`: an earlier VCycle of a hierarchy with the same coarse levels (the same
    matrix objects, as a fine-level update makes) whose packed coarse part this one shares.
    A blocked level's matrix has its columns sorted in place (scipy's sort_indices) where they
    were not. `arrays` is the packed hierarchy, the arguments of `_cycle` but b and x, as
    solvers.cg hands it to its compiled loop."""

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
        self.par = np.array([n >= PARALLEL_ROWS for n in self.n[:-1]], dtype=np.bool_)
        a0 = csr_arrays(lv[0].A)
        if self.bounds[0] is None:
            r0 = (np.zeros(0, np.uint64), np.zeros(0, np.uint64))
        elif (reuse is not None and reuse.ml.levels[0].A is lv[0].A
              and reuse.bounds[0] is not None and np.array_equal(reuse.bounds[0], self.bounds[0])):
            r0 = reuse.fine_ranges
        else:
            r0 = block_ranges(a0[0], a0[1], self.bounds[0])
        self.fine_ranges = r0
        self.coarse = self._coarse_part(reuse)
        self.arrays = (np.asarray(self.n, np.int64), self.par, *a0, *r0, *self.coarse)

    def _same_coarse(self, other) -> bool:
        a, b = other.ml.levels, self.ml.levels
        if len(a) != len(b) or other.n[1:] != self.n[1:]:
            return False
        if any(x.A is not y.A for x, y in zip(a[1:], b[1:])):
            return False
        if any(x.R is not y.R or x.P is not y.P for x, y in zip(a[:-1], b[:-1])):
            return False
        return all((p is None) == (q is None) and (p is None or np.array_equal(p, q))
                   for p, q in zip(other.bounds, self.bounds))

    def _coarse_part(self, reuse):
        if reuse is not None and self._same_coarse(reuse):
            return reuse.coarse
        lv = self.ml.levels
        cAp, cAj, cAx, aoff = _pack([L.A for L in lv[1:-1]])
        aoff = np.concatenate([[0], aoff])  # level k >= 1 at aoff[k]
        voff = np.concatenate([[0], np.cumsum(self.n)]).astype(np.int64)
        total = int(voff[-1])
        cf = np.zeros(total, np.uint64)
        cl = np.zeros(total, np.uint64)
        for k in range(1, len(lv) - 1):
            bd = self.bounds[k]
            if bd is not None:
                f, last = block_ranges(cAp[aoff[k]:aoff[k] + self.n[k] + 1], cAj, bd)
                cf[voff[k]:voff[k] + self.n[k]] = f
                cl[voff[k]:voff[k] + self.n[k]] = last
        Rp, Rj, Rx, roff = _pack([L.R for L in lv[:-1]])
        Pp, Pj, Px, poff = _pack([L.P for L in lv[:-1]])
        bl = [np.zeros(0, np.int64) if bd is None else bd for bd in self.bounds[:-1]]
        bnd = np.concatenate(bl) if bl else np.zeros(0, np.int64)
        cum = np.cumsum([b.size for b in bl])
        # one entry past the last level's, so that `_level` can slice the coarsest level too
        boff = np.concatenate([[0], cum, cum[-1:]]).astype(np.int64)
        inv = np.ascontiguousarray(self.ml.coarse_solver.sphsim.inverse(lv[-1].A))
        return (cAp, cAj, cAx, cf, cl, aoff.astype(np.int64), Rp, Rj, Rx, roff,
                Pp, Pj, Px, poff, bnd, boff, inv, np.empty(total), np.empty(total),
                np.empty(total), voff)

    @staticmethod
    def supports(ml) -> bool:
        """Whether the hierarchy's levels are ones this cycle takes: CSR (or BSR with 1 x 1
        blocks, as smoothed aggregation makes for a scalar problem), float64, with a
        ppe.CoarseSolve on the coarsest level."""
        try:
            for L in ml.levels[:-1]:
                for M in (L.A, L.R, L.P):
                    if M.dtype != np.float64 or not (
                            M.format == "csr" or M.format == "bsr" and M.blocksize == (1, 1)):
                        return False
            return (len(ml.levels) > 1 and ml.levels[-1].A.dtype == np.float64
                    and getattr(ml.coarse_solver, "sphsim", None) is not None)
        except AttributeError:
            return False

    def __call__(self, b):
        b = np.ascontiguousarray(np.ravel(b), dtype=np.float64)
        x = np.empty_like(b)
        _cycle(*self.arrays, b, x)
        return x
