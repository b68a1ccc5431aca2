"""Wall pressure by extrapolation (terms/wall_adami2012.py) on the still-water tank: for a
hydrostatic fluid field the extrapolation is exact at every wall particle that has a fluid
neighbour, corner blocks and dry rows above the surface included (down to the floor)."""

import numpy as np
import pytest

from sphsim.config import load_case
from sphsim.particles import BOUNDARY, FLUID
from sphsim.scene import build_scene
from sphsim.solvers.wcsph import rebin
from sphsim.terms.wall_adami2012 import make_wall_pressure
from tests.conftest import CASES


@pytest.mark.parametrize("kernel", ["quartic", "wendland"])
def test_extrapolated_wall_pressure_is_hydrostatic(kernel):
    case = load_case(CASES / "hydrostatic.yaml", ["solver.dx=0.025", f"solver.kernel={kernel}"])
    scene = build_scene(case)
    parts = scene.particles
    cell, cs, _ = rebin(parts, scene.grid)
    rho0, g, depth, h = 1000.0, 9.81, 0.5, case.h
    fluid = parts.kind == FLUID
    walls = parts.kind == BOUNDARY
    parts.rho[:] = rho0
    parts.p[:] = np.where(fluid, rho0 * g * (depth - parts.y), 0.0)
    floor = -0.5 * rho0 * g * case.solver.dx
    make_wall_pressure(kernel)(parts.x, parts.y, parts.rho, parts.p, parts.kind, parts.bax,
                               parts.bay, cell, cs, scene.grid.nx, h, 0.0, -g, rho0,
                               rho0 * case.c0**2 / 7.0, 7.0, floor)
    xf, yf = parts.x[fluid], parts.y[fluid]
    wet = np.array([np.min(np.hypot(xf - xw, yf - yw)) < 2 * h
                    for xw, yw in zip(parts.x[walls], parts.y[walls])])
    expect = np.maximum(rho0 * g * (depth - parts.y[walls][wet]), floor)
    got = parts.p[walls][wet]
    # the tank's lower corner blocks hold wall particles whose only fluid neighbour is at
    # sqrt(5) dx = 1.72 h, where the quartic kernel is negative
    corner = (parts.x[walls][wet] < 0) & (parts.y[walls][wet] < 0)
    assert corner.sum() >= 3
    np.testing.assert_allclose(got, expect, rtol=1e-9, atol=1e-6)
    assert np.all(parts.p[walls][~wet] == 0.0)
