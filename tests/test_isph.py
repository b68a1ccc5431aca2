"""ISPH (sphsim/solvers/isph.py): the pressure system, still water against rho g (H - y) and
against WCSPH, the dam-break front against Martin & Moyce, shifting on a disordered lattice,
and a pressure solve that fails stopping the run with a diagnosis."""

import math

import numpy as np
import pytest
import scipy.sparse.linalg as spla

from sphsim.config import load_case
from sphsim.neighbours import pair_list
from sphsim.particles import BOUNDARY, FLUID
from sphsim.post.dam_break import front_comparison
from sphsim.post.hydrostatic import hydrostatic_comparison
from sphsim.post.result import open_result
from sphsim.simulation import Simulation
from sphsim.solvers.ppe import (DIRICHLET, IGNORED, REFRESH_ITERATIONS, UNKNOWN_FLUID,
                                UNKNOWN_WALL, PressureSolver, system_matrix, wall_reach)
from sphsim.terms.free_surface import detect
from tests.conftest import CASES


def _case(tmp_path, name, *sets):
    return load_case(CASES / name, ["solver.scheme=isph", f"output.path={tmp_path / 'r.nc'}",
                                    *sets])


@pytest.fixture(scope="module")
def system(tmp_path_factory):
    """The pressure system of the still tank at dx = 0.05 m after the set-up."""
    tmp = tmp_path_factory.mktemp("sys")
    case = _case(tmp, "hydrostatic.yaml", "solver.dx=0.05")
    sim = Simulation(case, overwrite=True)
    s, parts = sim.solver, sim.state.particles
    s.prepare(sim.state)
    surf = detect(parts, s.cell, s.cell_start, s.grid, s.h, "quartic", case.solver.dx)["arc"]
    code = np.full(parts.n, IGNORED, np.int8)
    code[parts.kind == FLUID] = UNKNOWN_FLUID
    code[surf] = DIRICHLET
    reach = np.zeros(parts.n, np.int8)
    pr = pair_list(parts.x, parts.y, s.cell, s.cell_start, s.grid, s.h, "quartic")
    wall_reach(parts.kind, pr.start, pr.j, reach)
    code[(parts.kind == BOUNDARY) & (reach == 1)] = UNKNOWN_WALL
    return s, parts, code


def _assemble(s, parts, code, gx, gy, pd):
    b = np.zeros(parts.n)
    pr = pair_list(parts.x, parts.y, s.cell, s.cell_start, s.grid, s.h, "quartic")
    A = system_matrix(parts, code, pr, s.h, np.full(parts.n, gx), np.full(parts.n, gy), pd, b)
    return A, b


def _two_systems(s, parts, code):
    """The still tank's system, and the same with the fluid row below the surface made
    Dirichlet too (a free surface that moved down a row), for the hierarchy-reuse tests."""
    A, b = _assemble(s, parts, code, 0.0, -9810.0, np.zeros(parts.n))
    fluid = code == UNKNOWN_FLUID
    code2 = code.copy()
    code2[fluid & (parts.y > parts.y[fluid].max() - 1.5 * 0.05)] = DIRICHLET
    A2, b2 = _assemble(s, parts, code2, 0.0, -9810.0, np.zeros(parts.n))
    return A, b, A2, b2


def _pressure_solver(*sets):
    """A PressureSolver with the still tank's solver.isph options and these overrides."""
    return PressureSolver(load_case(CASES / "hydrostatic.yaml", list(sets)).solver.isph)


def test_system_symmetric_positive_definite(system):
    s, parts, code = system
    A, _ = _assemble(s, parts, code, 0.0, 0.0, np.zeros(parts.n))
    assert abs(A - A.T).max() == 0.0
    # the assembly claims sorted columns (has_sorted_indices): each row strictly increasing
    rows = np.repeat(np.arange(A.shape[0]), np.diff(A.indptr))
    step = np.diff(A.indices)
    assert np.all(step[rows[1:] == rows[:-1]] > 0)
    assert spla.eigsh(A, k=1, which="SA", tol=1e-6)[0][0] > 0
    ident = np.flatnonzero(code[np.argsort(parts.id)] < 0)
    assert np.all(A.diagonal()[ident] == 1.0)
    assert np.all(A[ident].getnnz(axis=1) == 1)


def test_assembly_into_pooled_arrays_is_the_same_matrix_and_spares_a_live_one(system):
    """With an ArrayPool the matrix is the plain assembly's to the bit, in 32-bit indices; a
    matrix still held keeps its values while the next ones are assembled, and the arrays of
    one let go are filled again instead of fresh ones."""
    from sphsim.buffers import ArrayPool
    s, parts, code = system
    pr = pair_list(parts.x, parts.y, s.cell, s.cell_start, s.grid, s.h, "quartic")
    g = (np.full(parts.n, 100.0), np.full(parts.n, -9810.0))
    plain = system_matrix(parts, code, pr, s.h, *g, np.zeros(parts.n), np.zeros(parts.n))
    assert plain.indices.dtype == plain.indptr.dtype == np.int32
    pool = ArrayPool()
    first = system_matrix(parts, code, pr, s.h, *g, np.zeros(parts.n), np.zeros(parts.n), pool)
    kept = first.copy()
    code2 = code.copy()
    code2[np.flatnonzero(code == UNKNOWN_FLUID)[::3]] = DIRICHLET
    second = system_matrix(parts, code2, pr, s.h, *g, np.zeros(parts.n), np.zeros(parts.n),
                           pool)
    assert not np.shares_memory(first.data, second.data)
    assert abs(first - kept).max() == 0.0 and abs(first - plain).max() == 0.0
    assert second.nnz < first.nnz
    where = first.data.ctypes.data  # the address: a name for the array would hold it
    del first
    third = system_matrix(parts, code, pr, s.h, *g, np.zeros(parts.n), np.zeros(parts.n), pool)
    assert third.data.ctypes.data == where
    assert abs(third - plain).max() == 0.0
    assert np.array_equal(third.indices, plain.indices)


@pytest.mark.parametrize("grad", [(0.0, -9810.0), (3000.0, 1000.0)])
def test_linear_pressure_solves_its_consistent_system(system, grad):
    """With the consistency term, any linear field is the exact solution of a zero source:
    near the free surface and the walls too, where the plain Laplacian is not zero on it."""
    s, parts, code = system
    p = 5000.0 + grad[0] * parts.x + grad[1] * parts.y
    A, b = _assemble(s, parts, code, *grad, np.where(code == DIRICHLET, p, 0.0))
    order = np.argsort(parts.id)
    p_id = p[order]
    unknown = code[order] >= 0
    r = (A @ np.where(unknown, p_id, 0.0) - b)[unknown]
    assert np.abs(r).max() < 1e-9 * np.abs(b).max()
    # without it, the same field leaves a residual of the size of the source near the surface
    A0, b0 = _assemble(s, parts, code, 0.0, 0.0, np.where(code == DIRICHLET, p, 0.0))
    r0 = (A0 @ np.where(unknown, p_id, 0.0) - b0)[unknown]
    assert np.abs(r0).max() > 1e-3 * np.abs(b).max()


@pytest.mark.parametrize("amg", ["smoothed_aggregation", "ruge_stuben", "none"])
def test_pressure_solver_converges_and_reuses_its_hierarchy(system, amg):
    s, parts, code = system
    A, b = _assemble(s, parts, code, 0.0, -9810.0, np.zeros(parts.n))
    opts = load_case(CASES / "hydrostatic.yaml", [f"solver.isph.amg={amg}"]).solver.isph
    ps = PressureSolver(opts)
    x1 = ps.solve(A, b, np.zeros(parts.n))
    assert np.linalg.norm(A @ x1 - b) <= 1.01 * opts.rtol * np.linalg.norm(b)
    x2 = ps.solve(A * 1.001, b, x1)  # a slightly changed system: the hierarchy is kept
    np.testing.assert_allclose(x2, x1 / 1.001, rtol=1e-4, atol=1e-3)
    assert ps.stats["rebuilds"] == 1 and ps.stats["solves"] == 2
    if amg != "none":
        assert ps.stats["iterations"] < 20



@pytest.mark.parametrize("amg", ["smoothed_aggregation", "ruge_stuben"])
def test_vcycle_preconditioner_is_symmetric(system, amg):
    """CG needs a symmetric preconditioner: u . M v = v . M u for the V-cycle with a forward
    sweep before and a backward one after (a forward sweep on both sides gives an error of
    the order of the products themselves)."""
    s, parts, code = system
    A, _ = _assemble(s, parts, code, 0.0, -9810.0, np.zeros(parts.n))
    opts = load_case(CASES / "hydrostatic.yaml", [f"solver.isph.amg={amg}"]).solver.isph
    ps = PressureSolver(opts)
    ps._build(A)
    rng = np.random.default_rng(3)
    u, v = rng.standard_normal((2, A.shape[0]))
    a, b = u @ (ps.M @ v), v @ (ps.M @ u)
    assert abs(a - b) <= 1e-10 * (abs(a) + abs(b))
    ps._refresh(A * 1.01)  # the Galerkin refresh keeps it symmetric
    a, b = u @ (ps.M @ v), v @ (ps.M @ u)
    assert abs(a - b) <= 1e-10 * (abs(a) + abs(b))


@pytest.mark.parametrize("amg", ["smoothed_aggregation", "ruge_stuben"])
def test_refreshed_hierarchy_follows_a_changed_surface(system, amg):
    """A new set of free-surface (Dirichlet) particles changes the system's rows. The hierarchy
    kept from the old system needs more iterations on it; with solver.isph.refresh the next
    solve recomputes its coarse matrices from the new system and needs fewer, reaching the
    tolerance. Solves as fast as the first one (still water) trigger no refresh."""
    s, parts, code = system
    A, b, A2, b2 = _two_systems(s, parts, code)
    its = {}
    for refresh in (False, True):
        ps = _pressure_solver(f"solver.isph.amg={amg}", f"solver.isph.refresh={refresh}",
                              "solver.isph.rebuild_factor=100", "solver.isph.fine_update=false")
        ps.solve(A, b, np.zeros(parts.n))
        fresh = ps.stats["iterations"]
        ps.solve(A, b, np.zeros(parts.n))
        ps.solve(A2, b2, np.zeros(parts.n))  # the kept hierarchy as it is: slower
        stale = ps.stats["iterations"]
        assert stale > fresh and ps.stats["refreshes"] == 0
        x2 = ps.solve(A2, b2, np.zeros(parts.n))
        assert ps.stats["rebuilds"] == 1 and ps.stats["refreshes"] == int(refresh)
        assert np.linalg.norm(A2 @ x2 - b2) <= 1.01 * ps.rtol * np.linalg.norm(b2)
        its[refresh] = ps.stats["iterations"]
    assert its[True] < its[False] and its[False] == stale, its


@pytest.mark.parametrize("amg", ["smoothed_aggregation", "ruge_stuben"])
def test_fine_update_smooths_the_new_system_with_the_coarse_levels_kept(system, amg):
    """With solver.isph.fine_update a solve that neither rebuilds nor refreshes puts its own
    matrix in the hierarchy's finest level and keeps the coarse levels (the same objects): the
    changed surface's system then takes fewer iterations than with the stale hierarchy used
    as it is, the cycle stays symmetric, and each such solve is counted."""
    s, parts, code = system
    A, b, A2, b2 = _two_systems(s, parts, code)
    its = {}
    for fine in (False, True):
        ps = _pressure_solver(f"solver.isph.amg={amg}", "solver.isph.refresh=false",
                              "solver.isph.rebuild_factor=100", f"solver.isph.fine_update={fine}",
                              "solver.isph.sparsify=0")
        ps.solve(A, b, np.zeros(parts.n))
        coarse = [L.A for L in ps.ml.levels[1:]]
        x2 = ps.solve(A2, b2, np.zeros(parts.n))
        assert np.linalg.norm(A2 @ x2 - b2) <= 1.01 * ps.rtol * np.linalg.norm(b2)
        assert ps.stats["rebuilds"] == 1 and ps.stats["refreshes"] == 0
        assert ps.stats["fine_updates"] == int(fine)
        its[fine] = ps.stats["iterations"]
    lv = ps.M.cycle.ml.levels
    assert lv[0].A is A2 and all(L.A is c for L, c in zip(lv[1:], coarse))
    rng = np.random.default_rng(4)
    u, v = rng.standard_normal((2, A.shape[0]))
    a1, a2 = u @ (ps.M @ v), v @ (ps.M @ u)
    assert abs(a1 - a2) <= 1e-10 * (abs(a1) + abs(a2))
    assert its[True] < its[False], its


@pytest.mark.parametrize("theta", [0.02, 0.05])
def test_sparsified_matrix_lumps_small_couplings_and_cg_still_solves_the_system(system, theta):
    """ppe.sparsify moves each off-diagonal coupling below theta sqrt(a_ii a_jj) onto its row's
    diagonal: the stored entries are exactly the diagonal and the couplings at or above the
    bound (against a dense reference), the values are A's but for the diagonal, which takes
    the dropped ones, so every row sum is kept and the matrix stays symmetric and weakly
    diagonally dominant. CG preconditioned by the V-cycle of the hierarchy built on it solves
    the system itself to the tolerance, in at most a few more iterations than with the
    hierarchy of the whole system."""
    from sphsim.buffers import ArrayPool
    from sphsim.solvers.ppe import sparsify
    s, parts, code = system
    A, b = _assemble(s, parts, code, 0.0, -9810.0, np.zeros(parts.n))
    D = A.toarray()
    d = np.diag(D)
    sc = np.sqrt(theta * np.abs(d))
    off = ~np.eye(D.shape[0], dtype=bool)
    stored = np.zeros_like(off)
    stored[np.repeat(np.arange(A.shape[0]), np.diff(A.indptr)), A.indices] = True
    kept = stored & (~off | (np.abs(D) >= sc[:, None] * sc[None, :]))
    dropped = stored & ~kept
    assert dropped.any() and (kept & off).any()
    for pool in (None, ArrayPool()):
        S = sparsify(A, theta, pool)
        got = np.zeros_like(stored)
        got[np.repeat(np.arange(S.shape[0]), np.diff(S.indptr)), S.indices] = True
        np.testing.assert_array_equal(got, kept)
        Sd = S.toarray()
        np.testing.assert_array_equal(Sd[off], np.where(kept, D, 0.0)[off])
        np.testing.assert_allclose(np.diag(Sd), d + np.where(dropped, D, 0.0).sum(axis=1),
                                   rtol=1e-13)
        np.testing.assert_allclose(Sd.sum(axis=1), D.sum(axis=1), rtol=0,
                                   atol=1e-12 * np.abs(d).max())
        assert abs(S - S.T).max() == 0.0
        assert np.all(np.diag(Sd) >= np.abs(np.where(off, Sd, 0.0)).sum(axis=1) * (1 - 1e-12))
    its = {}
    for th in (0.0, theta):
        ps = _pressure_solver("solver.isph.amg=ruge_stuben", f"solver.isph.sparsify={th}")
        x = ps.solve(A, b, np.zeros(parts.n))
        assert np.linalg.norm(A @ x - b) <= 1.01 * ps.rtol * np.linalg.norm(b)
        its[th] = ps.stats["iterations"]
        assert (ps.ml.levels[0].A.nnz < A.nnz) == (th > 0)
    assert its[theta] <= its[0.0] + 4, its


@pytest.mark.parametrize("amg", ["smoothed_aggregation", "ruge_stuben"])
def test_vcycle_is_pyamgs_preconditioner_without_its_residuals(system, amg):
    """ppe.vcycle applies the same operator as pyamg's aspreconditioner (which also forms
    residuals for a stopping test), to round-off."""
    s, parts, code = system
    A, _ = _assemble(s, parts, code, 0.0, -9810.0, np.zeros(parts.n))
    opts = load_case(CASES / "hydrostatic.yaml", [f"solver.isph.amg={amg}"]).solver.isph
    ps = PressureSolver(opts)
    ps._build(A)
    r = np.random.default_rng(5).standard_normal(A.shape[0])
    ref = ps.ml.aspreconditioner(cycle="V") @ r
    assert len(ps.ml.levels) > 1
    np.testing.assert_allclose(ps.M @ r, ref, rtol=0, atol=1e-12 * np.abs(ref).max())


@pytest.mark.parametrize("amg", ["smoothed_aggregation", "ruge_stuben"])
def test_compiled_vcycle_is_pyamgs_to_the_bit(system, amg):
    """multigrid.VCycle gives pyamg's own V-cycle (`MultilevelSolver.__solve` from a zero
    guess) to the last bit, on a built hierarchy and on a refreshed one."""
    from sphsim.solvers.multigrid import VCycle
    s, parts, code = system
    A, _ = _assemble(s, parts, code, 0.0, -9810.0, np.zeros(parts.n))
    ps = _pressure_solver(f"solver.isph.amg={amg}")
    ps._build(A)
    rng = np.random.default_rng(6)
    for refresh in (False, True):
        if refresh:
            ps._refresh(A * 1.01)
            ml = ps.refreshed
        else:
            ml = ps.ml
        assert VCycle.supports(ml) and len(ml.levels) > 1
        M = VCycle(ml)
        for _ in range(3):
            r = rng.standard_normal(A.shape[0])
            ref = np.zeros_like(r)
            ml._MultilevelSolver__solve(0, ref, r, "V")
            np.testing.assert_array_equal(M(r), ref)


def test_coarse_solve_is_cholesky_or_the_pseudo_inverse_when_singular():
    """The coarsest level's dense solve: an SPD matrix is solved exactly (Cholesky); a singular
    one (the 1-D Neumann Laplacian, constant null space) gets the pseudo-inverse's
    minimum-norm solution, as pyamg's default gives."""
    import scipy.sparse as sp

    from sphsim.solvers.ppe import CoarseSolve
    n = 40
    lap = sp.diags([-np.ones(n - 1), 2 * np.ones(n), -np.ones(n - 1)], [-1, 0, 1]).tocsr()
    b = np.sin(np.arange(n))
    cs = CoarseSolve()
    x = cs(lap, b)
    assert cs.cholesky
    np.testing.assert_allclose(lap @ x, b, rtol=0, atol=1e-10)
    neu = lap.tolil()
    neu[0, 0] = neu[n - 1, n - 1] = 1.0
    neu = neu.tocsr()
    b0 = b - b.mean()
    x = cs(neu, b0)
    assert not cs.cholesky
    np.testing.assert_allclose(x, np.linalg.pinv(neu.toarray()) @ b0, rtol=0, atol=1e-9)
    assert abs(x.mean()) < 1e-9


def test_hybrid_sweep_is_gauss_seidel_inside_blocks_jacobi_across(system):
    """The hybrid sweep over one block is the plain sweep to the bit; over three blocks each
    block is a Gauss-Seidel sweep with the other blocks' values from before the sweep on the
    right-hand side (checked against a plain sweep of each block's own rows, and the cross
    residual against scipy's product with the couplings across blocks)."""
    import scipy.sparse as sp

    from sphsim.solvers import multigrid as mg
    s, parts, code = system
    A, _ = _assemble(s, parts, code, 0.0, -9810.0, np.zeros(parts.n))
    assert A.has_sorted_indices
    n = A.shape[0]
    arr = mg.csr_arrays(A)
    rng = np.random.default_rng(8)
    b, x_start = rng.standard_normal((2, n))
    one = np.array([0, n], dtype=np.int64)
    rg = mg.block_ranges(arr[0], arr[1], one)
    np.testing.assert_array_equal(rg[0], A.indptr[:-1])
    np.testing.assert_array_equal(rg[1], A.indptr[1:])
    for plain, hybrid in ((mg._gs_forward, mg._hgs_forward), (mg._gs_backward, mg._hgs_backward)):
        x1, x2 = x_start.copy(), x_start.copy()
        plain(*arr, x1, b)
        hybrid(*arr, *rg, x2, b, one)
        np.testing.assert_array_equal(x2, x1)
    three = np.array([0, n // 3, 2 * n // 3, n], dtype=np.int64)
    rg = mg.block_ranges(arr[0], arr[1], three)
    owner = np.repeat(np.arange(3), np.diff(three))
    C = A.tocoo()
    cross = owner[C.row] != owner[C.col]
    assert cross.any()
    Ao = sp.csr_matrix((C.data * cross, (C.row, C.col)), shape=A.shape)
    rhs = np.empty(n)
    mg.cross_residual(*arr, *rg, x_start, b, rhs)
    np.testing.assert_allclose(rhs, b - Ao @ x_start, rtol=1e-13, atol=1e-13 * np.abs(b).max())
    for plain, hybrid in ((mg._gs_forward, mg._hgs_forward), (mg._gs_backward, mg._hgs_backward)):
        x = x_start.copy()
        hybrid(*arr, *rg, x, rhs, three)
        for lo, hi in zip(three[:-1], three[1:]):
            blk = A[lo:hi, lo:hi].tocsr()
            xb = x_start[lo:hi].copy()
            plain(*mg.csr_arrays(blk), xb, rhs[lo:hi])
            np.testing.assert_allclose(x[lo:hi], xb, rtol=1e-13, atol=1e-13 * np.abs(xb).max())


@pytest.mark.parametrize("amg", ["smoothed_aggregation", "ruge_stuben"])
@pytest.mark.parametrize("blocks", [2, 5])
def test_hybrid_smoother_vcycle_is_symmetric_and_preconditions(system, amg, blocks, monkeypatch):
    """With the sweeps cut into row blocks (Jacobi between them) the V-cycle is still a
    symmetric operator, repeats to the bit, and CG with it reaches the tolerance in at most a
    few more iterations than with plain Gauss-Seidel (on this small system every level is
    blocked: PARALLEL_ROWS lowered to 1)."""
    from sphsim.solvers import multigrid as mg
    monkeypatch.setattr(mg, "PARALLEL_ROWS", 1)
    s, parts, code = system
    A, b = _assemble(s, parts, code, 0.0, -9810.0, np.zeros(parts.n))
    its = {}
    for nb_ in (1, blocks):
        ps = _pressure_solver(f"solver.isph.amg={amg}", f"solver.isph.smoother_blocks={nb_}")
        x = ps.solve(A, b, np.zeros(parts.n))
        assert np.linalg.norm(A @ x - b) <= 1.01 * ps.rtol * np.linalg.norm(b)
        its[nb_] = ps.stats["iterations"]
    M = ps.M
    rng = np.random.default_rng(9)
    u, v = rng.standard_normal((2, A.shape[0]))
    a1, a2 = u @ (M @ v), v @ (M @ u)
    assert abs(a1 - a2) <= 1e-10 * (abs(a1) + abs(a2))
    np.testing.assert_array_equal(M @ v, M @ v)
    # and it differs from plain Gauss-Seidel's cycle (the blocks are in effect)
    plain = mg.VCycle(ps.ml)
    assert not np.array_equal(plain(v), M @ v)
    assert its[blocks] <= its[1] + 4, its


@pytest.mark.parametrize("amg", ["smoothed_aggregation", "ruge_stuben"])
def test_galerkin_products_are_scipys_to_the_bit(system, amg):
    """galerkin.matmul gives scipy's A @ B (same columns in the same order, same values to the
    bit), on the coarse products of a hierarchy and on a product with exact cancellations,
    whose zeros scipy drops."""
    import scipy.sparse as sp

    from sphsim.solvers.galerkin import galerkin_product, matmul
    s, parts, code = system
    A, _ = _assemble(s, parts, code, 0.0, -9810.0, np.zeros(parts.n))
    ps = _pressure_solver(f"solver.isph.amg={amg}")
    ps._build(A)
    Ak = A
    for L in ps.ml.levels[:-1]:
        R, P = sp.csr_matrix(L.R), sp.csr_matrix(L.P)
        for got, ref in ((matmul(Ak, P), Ak @ P),
                         (galerkin_product(R, Ak, P), (R @ Ak @ P).tocsr())):
            for a, b in ((got.indptr, ref.indptr), (got.indices, ref.indices),
                         (got.data, ref.data)):
                np.testing.assert_array_equal(a, b)
        Ak = (R @ Ak @ P).tocsr()
    M = sp.csr_matrix(np.array([[1.0, 1.0, 0.0], [0.0, 2.0, 3.0]]))
    N = sp.csr_matrix(np.array([[1.0, 0.0], [-1.0, 4.0], [0.0, 1.0]]))
    got, ref = matmul(M, N), M @ N
    assert got.nnz == ref.nnz == 3  # (0, 0) cancels exactly
    np.testing.assert_array_equal(got.toarray(), ref.toarray())
    np.testing.assert_array_equal(got.indices, ref.indices)


@pytest.mark.parametrize("parallel_rows", [None, 1])
def test_cg_is_scipys_to_the_bit(system, parallel_rows, monkeypatch):
    """solvers.cg.cg gives scipy.sparse.linalg.cg's iterate and iteration count to the bit,
    with the V-cycle (its compiled loop) and with Jacobi (scipy's), from zero and from a warm
    start, and says when it ran out of iterations; also with every level's products on all
    threads and every level's sweeps in two blocks (PARALLEL_ROWS lowered to 1), the compiled
    cycle's other branches."""
    import scipy.sparse.linalg as spla

    from sphsim.solvers import multigrid as mg
    from sphsim.solvers.cg import cg
    if parallel_rows is not None:
        monkeypatch.setattr(mg, "PARALLEL_ROWS", parallel_rows)
    s, parts, code = system
    A, b = _assemble(s, parts, code, 0.0, -9810.0, np.zeros(parts.n))
    ps = _pressure_solver("solver.isph.amg=ruge_stuben")
    ps._build(A)
    cyc = ps.M.cycle
    assert cyc.par.all() == (parallel_rows == 1)
    assert all(bd is not None for bd in cyc.bounds[:-1]) == (parallel_rows == 1)
    d = A.diagonal()
    jacobi = spla.LinearOperator(A.shape, matvec=lambda r: r / d, dtype=float)
    warm = np.random.default_rng(7).standard_normal(parts.n) * np.abs(b).max() / 1e3
    for M in (ps.M, jacobi):
        for x0 in (np.zeros(parts.n), warm):
            for maxiter in (500, 2):
                its = [0]
                ref, info = spla.cg(A, b, x0=x0.copy(), rtol=1e-6, atol=0.0, maxiter=maxiter,
                                    M=M, callback=lambda _: its.__setitem__(0, its[0] + 1))
                x, got_info, got_its = cg(A, b, x0, M, 1e-6, maxiter)
                np.testing.assert_array_equal(x, ref)
                assert (got_info, got_its) == (info, its[0])
                assert (info == 0) == (maxiter == 500)


def test_stale_hierarchy_is_refreshed_before_it_is_rebuilt(system):
    """A solve slow enough for the rebuild rule, made with a hierarchy not refreshed since its
    build, is followed by a refresh, not a rebuild; without the refresh it is rebuilt (the
    kept hierarchy used as it is, fine_update off, the case these rules are made for)."""
    s, parts, code = system
    A, b, A2, b2 = _two_systems(s, parts, code)
    for refresh in (True, False):
        ps = _pressure_solver("solver.isph.amg=ruge_stuben", f"solver.isph.refresh={refresh}",
                              "solver.isph.rebuild_factor=1.0", "solver.isph.fine_update=false")
        ps.solve(A, b, np.zeros(parts.n))
        fresh = ps.stats["iterations"]
        ps.solve(A2, b2, np.zeros(parts.n))
        assert ps.stats["iterations"] > fresh + 4  # past the rebuild rule
        ps.solve(A2, b2, np.zeros(parts.n))
        assert (ps.stats["rebuilds"], ps.stats["refreshes"]) == ((1, 1) if refresh else (2, 0))


def test_refresh_is_not_repeated_while_it_has_nothing_to_gain(system):
    """Once refreshed on the new system, solves of that system cost no more iterations than
    the one after the refresh: with a staleness measured as cheap, the refresh is not repeated
    before each of them (it was, with the rule of session 15); a hierarchy whose staleness
    costs more CG time in one solve than a refresh takes, or has cost that much since the last
    one, is refreshed (PressureSolver._refresh_due), all counted in CG iterations."""
    s, parts, code = system
    A, b, A2, b2 = _two_systems(s, parts, code)
    ps = _pressure_solver("solver.isph.amg=ruge_stuben", "solver.isph.rebuild_factor=100",
                          "solver.isph.fine_update=false")
    ps.solve(A, b, np.zeros(parts.n))
    ps.solve(A2, b2, np.zeros(parts.n))  # stale: slowed
    ps.solve(A2, b2, np.zeros(parts.n))  # refreshed
    assert ps.stats["refreshes"] == 1
    ps.ref_rate = 0  # as if a stale solve had cost nothing
    for _ in range(4):
        ps.solve(A2, b2, np.zeros(parts.n))
    assert ps.stats["refreshes"] == 1 and ps.stats["rebuilds"] == 1
    assert ps.ref_excess == 0
    K = REFRESH_ITERATIONS
    ps.ref_rate, ps.ref_excess = 1, K - 1
    assert not ps._refresh_due()
    ps.ref_excess = K  # the stale solves have cost a refresh
    assert ps._refresh_due()
    ps.ref_rate, ps.ref_excess = K, 0  # one stale solve costs a refresh
    assert ps._refresh_due()


@pytest.fixture(scope="module")
def still(tmp_path_factory):
    out = {}
    for scheme in ("isph", "wcsph"):
        tmp = tmp_path_factory.mktemp(scheme)
        case = load_case(CASES / "hydrostatic.yaml", [f"solver.scheme={scheme}",
                                                       f"output.path={tmp / 'r.nc'}",
                                                       "solver.dx=0.025", "solver.end_time=1.5"])
        res = Simulation(case, overwrite=True).run()
        assert res.status == "finished"
        out[scheme] = (case, open_result(tmp / "r.nc"))
    yield out
    for _, r in out.values():
        r.close()


def test_isph_still_water_is_hydrostatic_within_1_percent(still):
    case, r = still["isph"]
    h = hydrostatic_comparison(r)
    assert abs(h["particle_bottom_pressure_ratio"] - 1.0) < 0.01, h
    # the wall loads are pair sums over the wall particles, which converge with dx: bottom
    # 0.988 at dx = 0.025 m, 0.994 at 0.0125 m, 0.995 at 0.01 m (docs/validation/isph.md)
    assert abs(h["wall_bottom_pressure_ratio"] - 1.0) < 0.015, h
    assert abs(h["wall_left_force_ratio"] - 1.0) < 0.015, h
    assert h["max_velocity_over_sqrt_gH"] < 0.005, h
    # no settling transient: the pressure is in balance from the first step
    s = r.snapshots
    fluid = s["kind"].values[1] == FLUID
    y = s["y"].values[1][fluid].astype(float)
    p = s["p"].values[1][fluid].astype(float)
    deep = y < 0.25
    ratio = p[deep] / (1000.0 * 9.81 * (0.5 - y[deep]))
    assert abs(ratio.mean() - 1.0) < 0.01
    top0 = s["y"].values[0][fluid].max()
    assert abs(s["y"].values[-1][fluid].max() - top0) < 0.1 * case.solver.dx
    mass = r.series["total_mass"].values
    assert np.all(mass == mass[0]) and np.all(r.series["particles_lost"].values == 0)


def test_isph_and_wcsph_agree_on_the_still_tank(still):
    hi = hydrostatic_comparison(still["isph"][1])
    hw = hydrostatic_comparison(still["wcsph"][1])
    for k in ("wall_bottom_pressure_ratio", "wall_left_force_ratio"):
        assert hi[k] == pytest.approx(hw[k], abs=0.015), (k, hi[k], hw[k])
    # and ISPH takes far fewer steps for the same simulated time
    si = still["isph"][1].series["step"].values[-1]
    sw = still["wcsph"][1].series["step"].values[-1]
    assert si * 10 < sw


def test_isph_dam_break_front_against_martin_moyce(tmp_path):
    case = _case(tmp_path, "dam_break.yaml", "solver.dx=0.04", "solver.end_time=0.6",
                 "output.snapshot_interval=0.1", "output.series_interval=0.005")
    res = Simulation(case, overwrite=True).run()
    assert res.status == "finished", res.diagnosis
    r = open_result(tmp_path / "r.nc")
    fc = front_comparison(r)
    its = r.series["ppe_iterations"].values[1:]
    r.close()
    assert its.mean() < 20
    # dx = 0.04 m is 25 particles across the column: the front runs ahead of the
    # experiment as it does in WCSPH (Martin & Moyce's gate opening delays theirs);
    # with the gate-time shift the error is bounded at 15%
    assert fc["max_abs_relative_error_gate_shifted"] < 0.15, fc
    assert fc["max_abs_relative_error"] < 0.3, fc


def test_shifting_orders_a_disordered_lattice_without_moving_the_surface(tmp_path):
    def run(shift):
        case = _case(tmp_path, "hydrostatic.yaml", "solver.dx=0.025", "solver.end_time=1.0",
                     f"solver.isph.shifting.enabled={str(shift).lower()}",
                     "output.snapshot_interval=0.5")
        sim = Simulation(case, overwrite=True)
        p = sim.state.particles
        fluid = p.kind == FLUID
        rng = np.random.default_rng(1)
        inner = fluid & (p.y < 0.5 - 2 * 0.025) & (p.x > 0.05) & (p.x < 0.95)
        p.x[inner] += rng.uniform(-0.15, 0.15, inner.sum()) * 0.025
        p.y[inner] += rng.uniform(-0.15, 0.15, inner.sum()) * 0.025
        top0 = p.y[fluid].max()
        res = sim.run()
        assert res.status == "finished", res.diagnosis
        from scipy.spatial import cKDTree
        xy = np.c_[p.x[p.kind == FLUID], p.y[p.kind == FLUID]]
        d = cKDTree(xy).query(xy, k=2)[0][:, 1] / 0.025
        return d, p.y[p.kind == FLUID].max() - top0

    d_on, dtop_on = run(True)
    d_off, dtop_off = run(False)
    # shifting spreads the particles back toward the lattice spacing: no close pairs
    assert d_on.min() > 0.75 and d_on.min() > d_off.min()
    assert np.std(d_on) < 0.6 * np.std(d_off)
    assert abs(dtop_on) < 0.1


def test_failed_pressure_solve_stops_the_run_with_a_diagnosis(tmp_path):
    case = _case(tmp_path, "hydrostatic.yaml", "solver.dx=0.05", "solver.end_time=0.2",
                 "solver.isph.max_iterations=1", "solver.isph.amg=none")
    res = Simulation(case, overwrite=True).run()
    assert res.status == "failed"
    assert "pressure solve did not converge" in res.diagnosis.what
    assert "solver.isph.amg = ruge_stuben" in res.diagnosis.cause  # the other preconditioner
    r = open_result(tmp_path / "r.nc")
    assert r.status.startswith("failed: pressure solve")
    r.close()


def test_isph_coarse_wave_tank_height_near_paddle_within_15_percent(tmp_path):
    """The coarse tank of tests/test_wave_tank.py (H/dx = 2) run by ISPH."""
    import math

    from sphsim.post.waves import harmonic_fit
    case = _case(tmp_path, "wave_tank.yaml", "solver.dx=0.025", "solver.end_time=5.0",
                 "domain.length=3.0", "fluid[0].x=[0,3.0]", "damping.length=1.2",
                 "wavemaker.ramp_periods=1", "probes.gauges=[1.05]",
                 "probes.points=[[1.05,0.3]]", "output.snapshot_interval=1.0")
    res = Simulation(case, overwrite=True).run()
    assert res.status == "finished", res.diagnosis
    r = open_result(tmp_path / "r.nc")
    s = r.series
    t = s["time"].values
    m = t >= 3.0
    _, a, b, _ = harmonic_fit(t[m], s["eta_0"].values[m], 2 * math.pi)
    r.close()
    assert abs(2 * math.hypot(a[0], b[0]) / 0.05 - 1) < 0.15
    assert res.steps < 400  # dt from the velocity: about 60 steps per wave period


def test_isph_resumes_from_a_checkpoint(tmp_path):
    """N steps, resume, N more against 2N straight: the same steps; times and state agree
    to the pressure solve's tolerance (the resumed run rebuilds its AMG hierarchy, so CG takes
    other iterates)."""
    def case(path, end):
        return load_case(CASES / "dam_break.yaml", [
            "solver.scheme=isph", f"output.path={path}", "solver.dx=0.05",
            f"solver.end_time={end}", "output.snapshot_interval=0.05"])

    a, b = tmp_path / "a.nc", tmp_path / "b.nc"
    ra = Simulation(case(a, 0.3)).run()
    rb1 = Simulation(case(b, 0.15)).run()
    assert ra.status == rb1.status == "finished" and 0 < rb1.steps < ra.steps
    rb = Simulation(case(b, 0.3), resume=True).run()
    assert rb.status == "finished"
    A, B = open_result(a), open_result(b)
    # dt follows the accelerations, which agree to the solve's tolerance
    np.testing.assert_allclose(B.snapshots["time"].values, A.snapshots["time"].values, rtol=1e-6)
    np.testing.assert_allclose(B.snapshots["x"].values[-1], A.snapshots["x"].values[-1],
                               atol=1e-3 * 0.05)
    assert A.series["step"].values[-1] == B.series["step"].values[-1]
    A.close()
    B.close()


def test_pressure_solver_keeps_blas_to_one_thread(system):
    """The AMG coarse solves call BLAS; its idle threads would spin on numba's cores."""
    from threadpoolctl import threadpool_info
    PressureSolver(load_case(CASES / "hydrostatic.yaml").solver.isph)
    blas = [i for i in threadpool_info() if i["user_api"] == "blas"]
    assert blas and all(i["num_threads"] == 1 for i in blas)


def test_surface_guard_keeps_a_deep_particle_interior(tmp_path):
    """solver.isph.surface_guard: a particle the arc method flags is kept out of the Dirichlet
    set when its last pressure says it lay deeper than the guard (here the top particle of
    still water given the pressure of 3.5 dx of depth, against a guard of 3 dx)."""
    counts = {}
    for guard in (0.0, 3.0):
        case = _case(tmp_path, "hydrostatic.yaml", "solver.dx=0.05",
                     f"solver.isph.surface_guard={guard}")
        sim = Simulation(case, overwrite=True)
        s, st = sim.solver, sim.state
        s.prepare(st)
        st.dt = s.stable_dt(st.particles, case.solver)
        s.step(st, st.dt)
        n0 = s.n_surface
        parts = st.particles
        fl = np.flatnonzero(parts.kind == FLUID)
        top = fl[np.argmax(parts.y[fl])]
        parts.p[top] = case.physics.rho0 * 9.81 * 3.5 * 0.05
        s.step(st, st.dt)
        counts[guard] = (n0, s.n_surface)
    assert counts[0.0][1] == counts[0.0][0]
    assert counts[3.0][1] == counts[3.0][0] - 1


def test_isph_cfl_key_sets_the_velocity_limit_of_isph_only(tmp_path):
    """solver.isph.cfl replaces solver.cfl in ISPH's velocity limit dt <= cfl h / max|v| (the
    first step of still water is velocity-limited: v taken as at least sqrt(g H)), and leaves
    WCSPH's acoustic step alone; cases/dam_break.yaml sets it to 0.4."""
    dts = {}
    for scheme, sets in (("isph", []), ("isph", ["solver.isph.cfl=0.4"]),
                         ("wcsph", []), ("wcsph", ["solver.isph.cfl=0.4"])):
        case = load_case(CASES / "hydrostatic.yaml", [f"solver.scheme={scheme}", "solver.dx=0.05",
                                                   f"output.path={tmp_path / 'r.nc'}", *sets])
        sim = Simulation(case, overwrite=True)
        sim.solver.prepare(sim.state)
        dts[scheme, bool(sets)] = sim.solver.stable_dt(sim.state.particles, case.solver)
    h, v = 1.3 * 0.05, math.sqrt(9.81 * 0.5)
    assert dts["isph", False] == pytest.approx(0.2 * h / v, rel=1e-9)
    assert dts["isph", True] == pytest.approx(0.4 * h / v, rel=1e-9)
    assert dts["wcsph", True] == dts["wcsph", False]
    assert load_case(CASES / "dam_break.yaml", ["solver.scheme=isph"]).solver.velocity_cfl == 0.4


def test_isph_cfl_force_and_steps_per_period_set_the_step_of_a_forced_motion(tmp_path):
    """solver.isph.cfl_force replaces solver.cfl_force in ISPH's acceleration limit
    dt <= cfl_force sqrt(h / max(|a|, g)) and leaves WCSPH's step alone; solver.steps_per_period
    caps dt at the motion's period over that number."""
    from sphsim.motion import Kinematics, period_dt, shortest_period
    dts = {}
    for scheme, sets in (("isph", ()), ("isph", ("solver.isph.cfl_force=0.5",)),
                         ("isph", ("solver.isph.cfl_force=0.5", "solver.steps_per_period=60")),
                         ("wcsph", ()), ("wcsph", ("solver.isph.cfl_force=0.1",))):
        case = load_case(CASES / "sway_rectangle.yaml", [f"solver.scheme={scheme}",
                                                         "solver.dx=0.04",
                                                         f"output.path={tmp_path / 'r.nc'}",
                                                         *sets])
        sim = Simulation(case, overwrite=True)
        sim.solver.prepare(sim.state)
        sim.solver.stepped = True  # past the first step's start-up velocity
        dts[scheme, sets] = sim.solver.stable_dt(sim.state.particles, case.solver)
    h, g = 1.3 * 0.04, 9.81
    period = 2 * math.pi / (1.0 / math.sqrt(0.4 / (2 * g)))  # omega' = 1
    assert dts["isph", ()] == pytest.approx(0.25 * math.sqrt(h / g), rel=1e-9)
    assert dts["isph", ("solver.isph.cfl_force=0.5",)] == pytest.approx(
        0.5 * math.sqrt(h / g), rel=1e-9)
    assert dts["isph", ("solver.isph.cfl_force=0.5", "solver.steps_per_period=60")] == (
        pytest.approx(period / 60, rel=1e-9))  # 0.5 sqrt(h / g) is period / 25 here
    assert dts["wcsph", ()] == dts["wcsph", ("solver.isph.cfl_force=0.1",)]
    two = Kinematics(axis=0, omega=2.0, amplitudes=[0.1, 0.02], phases=[0.0, 0.0])
    assert shortest_period([two, Kinematics()]) == pytest.approx(math.pi / 2)
    assert period_dt([two], None) == math.inf and period_dt([Kinematics()], 10) == math.inf


def test_amg_failure_falls_back_to_jacobi_cg(system, monkeypatch):
    """When CG with a fresh AMG hierarchy does not converge, Jacobi-preconditioned CG (four
    times the iterations) solves the system and the fallback is counted; when the AMG set-up
    itself fails, Jacobi stands in for that solve (with a warning) and the next solve builds a
    hierarchy again."""
    import pyamg

    import sphsim.solvers.ppe as ppe
    s, parts, code = system
    A, b = _assemble(s, parts, code, 0.0, -9810.0, np.zeros(parts.n))
    ref = spla.spsolve(A.tocsc(), b)
    scale = np.abs(ref).max()
    # a V-cycle that returns NaN (a singular coarsest level): CG with it cannot converge
    bad = spla.LinearOperator(A.shape, matvec=lambda r: np.full_like(r, np.nan), dtype=float)
    with monkeypatch.context() as mp:
        mp.setattr(ppe, "vcycle", lambda ml, blocks=1: bad)
        ps = _pressure_solver("solver.isph.amg=ruge_stuben")
        x = ps.solve(A, b, np.zeros(parts.n))
    assert ps.stats["fallbacks"] == 1 and ps.stats["rebuilds"] == 1
    assert np.abs(x - ref).max() < 1e-4 * scale
    assert ps.M is None  # the next solve builds a new hierarchy

    def broken(*a, **k):
        raise ValueError("coarse level empty")
    ps = _pressure_solver("solver.isph.amg=ruge_stuben")
    with monkeypatch.context() as mp:
        mp.setattr(pyamg, "ruge_stuben_solver", broken)
        with pytest.warns(RuntimeWarning, match="AMG set-up failed"):
            x = ps.solve(A, b, np.zeros(parts.n))
    assert ps.stats["fallbacks"] == 1 and ps.ml is None and ps.setup_failed
    assert np.abs(x - ref).max() < 1e-4 * scale
    x = ps.solve(A, b, x)  # pyamg works again: a hierarchy is built
    assert ps.ml is not None and not ps.setup_failed and ps.stats["rebuilds"] == 2
    assert ps.stats["fallbacks"] == 1
