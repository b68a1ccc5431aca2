"""Kernel gradient renormalisation (Bonet & Lok 1999): gradients and divergences of linear
fields exact to round-off in the bulk, next to walls and at the free surface."""

import numpy as np
import pytest

from sphsim.config import case_from_text
from sphsim.neighbours import bin_particles, pair_list
from sphsim.particles import FLUID
from sphsim.scene import build_scene
from sphsim.terms.renormalisation import divergence, gradient, renormalisation

CASE = """
domain: {length: 1.0, height: 0.8}
fluid: [{x: [0, 1.0], y: [0, 0.5]}]
solver: {dx: 0.02, end_time: 0.1, kernel: KERNEL}
"""


@pytest.mark.parametrize("kernel", ["quartic", "wendland"])
@pytest.mark.parametrize("jitter", [0.0, 0.2])
def test_linear_gradient_exact(kernel, jitter):
    case = case_from_text(CASE.replace("KERNEL", kernel))
    sc = build_scene(case)
    p = sc.particles
    rng = np.random.default_rng(1)
    fluid = p.kind == FLUID
    p.x[fluid] += jitter * 0.02 * rng.uniform(-1, 1, fluid.sum())
    p.y[fluid] += jitter * 0.02 * rng.uniform(-1, 1, fluid.sum())
    g = sc.grid
    perm, cs, cell, out = bin_particles(p.x, p.y, np.ones(p.n, bool), g.xmin, g.ymin, g.size,
                                        g.nx, g.ny)
    p.reorder(perm)
    L = np.empty((p.n, 2, 2))
    pr = pair_list(p.x, p.y, cell, cs, g, case.h, kernel)
    renormalisation(p.x, p.y, p.m / p.rho, p.kind, pr.start, pr.j, pr.f, L)
    f = 3.0 + 2.0 * p.x - 5.0 * p.y
    gx = np.empty(p.n); gy = np.empty(p.n)
    gradient(p.x, p.y, p.m / p.rho, p.kind, f, L, pr.start, pr.j, pr.f, gx, gy)
    fl = p.kind == FLUID
    # every fluid particle: bulk, next to the walls (which take part as neighbours) and the
    # free surface row
    np.testing.assert_allclose(gx[fl], 2.0, atol=1e-9)
    np.testing.assert_allclose(gy[fl], -5.0, atol=1e-9)
    surface = fl & (p.y > 0.5 - 0.02)
    assert surface.sum() >= 45
    # the velocity divergence of the projection, on a linear field with shear: div = 3 - 7
    fu = 1.0 + 3.0 * p.x + 2.0 * p.y
    fv = -4.0 + 1.0 * p.x - 7.0 * p.y
    div = np.empty(p.n)
    divergence(p.x, p.y, p.m / p.rho, p.kind, fu, fv, L, pr.start, pr.j, pr.f, div)
    np.testing.assert_allclose(div[fl], -4.0, atol=1e-9)
    assert np.all(div[~fl] == 0.0)
