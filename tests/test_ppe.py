"""PPE matrix: Laplacian of a quadratic field on a lattice, symmetry, positive definiteness,
Dirichlet values moved to the right-hand side, AMG-preconditioned CG solve."""

import numpy as np
import pyamg
import pytest
import scipy.sparse.linalg as spla

from sphsim.neighbours import Grid, bin_particles, pair_list
from sphsim.particles import Particles
from sphsim.solvers.ppe import laplacian_matrix

DX = 0.01
H = 1.3 * DX


@pytest.fixture(scope="module")
def lattice():
    xs = DX * (0.5 + np.arange(50))
    X, Y = np.meshgrid(xs, xs)
    x, y = X.ravel(), Y.ravel()
    p = Particles.create(x, y, np.zeros(x.size), np.zeros(x.size), np.full(x.size, 1000 * DX**2),
                         np.full(x.size, 1000.0), ["water"])
    g = Grid.around(-0.05, 0.55, -0.05, 0.55, 2 * H)
    perm, cs, cell, _ = bin_particles(p.x, p.y, np.ones(p.n, bool), g.xmin, g.ymin, g.size,
                                      g.nx, g.ny)
    p.reorder(perm)
    inner = (p.x > 0.04) & (p.x < 0.46) & (p.y > 0.04) & (p.y < 0.46)
    A, B, idx = laplacian_matrix(p, pair_list(p.x, p.y, cell, cs, g, H, "quartic"), H, inner)
    return p, A, B, idx


def test_laplacian_of_quadratic(lattice):
    p, A, B, idx = lattice
    f = 3 * p.x**2 + p.y**2 + p.x * p.y  # Laplacian 8
    lap = -(A @ f[idx] + B @ f) * 1000.0  # A approximates -div(grad / rho), rho = 1000
    # uniform, and 3.3% low: the lattice moment of the quartic at h = 1.3 dx (2.3%) and the
    # 0.01 h^2 regularisation (about 1%)
    assert np.std(lap) < 1e-6 * 8
    assert lap.mean() == pytest.approx(8 * 0.96710, rel=1e-3)


def test_symmetric_positive_definite(lattice):
    _, A, _, _ = lattice
    assert abs(A - A.T).max() == 0.0
    assert spla.eigsh(A, k=1, which="SA")[0][0] > 0


def test_constant_field_has_zero_laplacian_with_its_dirichlet_part(lattice):
    p, A, B, idx = lattice
    r = A @ np.ones(idx.size) + B @ np.ones(p.n)
    assert np.abs(r).max() < 1e-12 * abs(A.diagonal()).max()
    assert B.nnz > 0 and np.all(B.data <= 0)


def test_amg_cg_solve(lattice):
    p, A, B, idx = lattice
    exact = np.sin(3 * p.x) * np.cosh(2 * p.y)
    known = exact.copy()
    known[idx] = 0.0
    rhs = A @ exact[idx]
    ml = pyamg.smoothed_aggregation_solver(A.tocsr())
    its = []
    sol, info = spla.cg(A, rhs, M=ml.aspreconditioner(cycle="V"), rtol=1e-12,
                        callback=lambda xk: its.append(1))
    assert info == 0 and len(its) < 25
    np.testing.assert_allclose(sol, exact[idx], atol=1e-8)
