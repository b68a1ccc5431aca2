"""Still water (cases/hydrostatic.yaml, coarse twin): wall loads match rho g H, mass exact,
no particle through a wall, spurious velocities small."""

import numpy as np
import pytest

from sphsim.particles import FLUID
from sphsim.post.hydrostatic import hydrostatic_comparison
from sphsim.post.result import open_result
from sphsim.simulation import Simulation


@pytest.fixture(scope="module")
def still(tmp_path_factory):
    from sphsim.config import load_case
    from tests.conftest import CASES
    out = tmp_path_factory.mktemp("hs") / "hs.nc"
    case = load_case(CASES / "hydrostatic.yaml", [f"output.path={out}", "solver.dx=0.025",
                                                  "solver.end_time=1.5"])
    sim = Simulation(case)
    res = sim.run()
    assert res.status == "finished"
    r = open_result(out)
    yield case, sim, r
    r.close()


def test_bottom_pressure_within_2_percent(still):
    case, sim, r = still
    h = hydrostatic_comparison(r)
    # mean bottom pressure from the force the fluid exerts on the bottom wall
    assert abs(h["wall_bottom_pressure_ratio"] - 1.0) < 0.02, h
    # side walls: integral of the pressure, rho g H^2 / 2
    assert abs(h["wall_left_force_ratio"] - 1.0) < 0.02, h
    assert abs(h["wall_right_force_ratio"] - 1.0) < 0.02, h
    # particle pressure carries the lattice moment error (0.9775 at h = 1.3 dx) and the
    # free-surface kernel truncation: a few per cent high, bounded here at 6%
    assert 0.98 < h["particle_bottom_pressure_ratio"] < 1.06, h
    assert h["max_velocity_over_sqrt_gH"] < 0.05, h


def test_no_particle_through_walls_and_mass_exact(still):
    case, sim, r = still
    s = r.snapshots
    fluid = s["kind"].values == FLUID
    x, y = s["x"].values, s["y"].values
    assert np.all(x[fluid] > 0) and np.all(x[fluid] < case.domain.length)
    assert np.all(y[fluid] > 0)
    mass = r.series["total_mass"].values
    assert np.all(mass == mass[0])
    assert mass[0] == pytest.approx(1000.0 * 1.0 * 0.5, rel=1e-12)
    assert np.all(r.series["particles_lost"].values == 0)
