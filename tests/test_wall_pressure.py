"""Wall pressure by extrapolation (terms/wall_adami2012.py) on the still-water tank: for a
hydrostatic fluid field the extrapolation is exact at every wall particle that has a fluid
neighbour, corner blocks included, and the dry rows above the surface stop at the mirror of
their neighbours' mean pressure."""

import numpy as np
import pytest

from sphsim.config import load_case
from sphsim.kernels import KERNEL_IDS, kernel_w
from sphsim.particles import BOUNDARY, FLUID
from sphsim.scene import build_scene
from sphsim.solvers.wcsph import rebin
from sphsim.terms.wall_adami2012 import make_wall_pressure
from tests.conftest import CASES


@pytest.mark.parametrize("kernel", ["quartic", "wendland"])
@pytest.mark.parametrize("mirror", [0.0, 1.0])
def test_extrapolated_wall_pressure_is_hydrostatic(kernel, mirror):
    case = load_case(CASES / "hydrostatic.yaml", ["solver.dx=0.025", f"solver.kernel={kernel}"])
    scene = build_scene(case)
    parts = scene.particles
    cell, cs, _ = rebin(parts, scene.grid)
    rho0, g, depth, h = 1000.0, 9.81, 0.5, case.h
    fluid = parts.kind == FLUID
    walls = parts.kind == BOUNDARY
    parts.rho[:] = rho0
    parts.p[:] = np.where(fluid, rho0 * g * (depth - parts.y), 0.0)
    p_fluid = parts.p[fluid].copy()
    make_wall_pressure(kernel)(parts.x, parts.y, parts.rho, parts.p, parts.kind, parts.bax,
                               parts.bay, cell, cs, scene.grid.nx, h, 0.0, -g, rho0,
                               rho0 * case.c0**2 / 7.0, 7.0, mirror)
    xf, yf = parts.x[fluid], parts.y[fluid]
    xw, yw, pw = parts.x[walls], parts.y[walls], parts.p[walls]
    K = KERNEL_IDS[kernel]
    wet = np.zeros(xw.size, bool)
    mean = np.zeros(xw.size)
    for k in range(xw.size):
        r = np.hypot(xf - xw[k], yf - yw[k])
        near = r < 2 * h
        if near.any():
            wet[k] = True
            w = np.abs([kernel_w(ri, h, K) for ri in r[near]])
            mean[k] = np.sum(w * p_fluid[near]) / np.sum(w)
    expect = np.maximum(rho0 * g * (depth - yw[wet]), -mirror * mean[wet])
    # the tank's lower corner blocks hold wall particles whose only fluid neighbour is at
    # sqrt(5) dx = 1.72 h, where the quartic kernel is negative
    assert np.sum((xw[wet] < 0) & (yw[wet] < 0)) >= 3
    np.testing.assert_allclose(pw[wet], expect, rtol=1e-9, atol=1e-6)
    assert np.all(pw[~wet] == 0.0)
    dry = yw[wet] > depth
    assert dry.sum() >= 6 and np.all((pw[wet][dry] < 0) == (mirror > 0))
