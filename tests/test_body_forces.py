"""Force on a body at rest in still water (issue 5, item 2): no horizontal part, the vertical
part the buoyancy rho g B T within 1%, with the sign convention of the time series (force of
the fluid on the body, global axes, y up)."""

import numpy as np
import pytest

from sphsim.config import case_from_text
from sphsim.post.result import open_result
from sphsim.simulation import Simulation

BOX = """
name: box_at_rest
domain: {length: 2.0, height: 0.9, walls: [left, right, bottom]}
fluid: [{name: water, x: [0.0, 2.0], y: [0.0, 0.6]}]
boundaries: [{name: body, x: [0.8, 1.2], y: [0.4, 0.8]}]
solver: {scheme: isph, dx: 0.02, end_time: 0.8}
probes: {boundary_forces: true}
output: {path: OUT, snapshot_interval: 0.4, series_interval: 0.01}
"""


def test_body_at_rest_feels_its_buoyancy(tmp_path):
    """ISPH: its still water is steady (WCSPH gives 0.9991 of the buoyancy over 1.5 s at this
    dx, with a 4% acoustic oscillation that a steady-state test would have to average)."""
    out = tmp_path / "box.nc"
    case = case_from_text(BOX.replace("OUT", str(out)))
    res = Simulation(case).run()
    assert res.status == "finished"
    r = open_result(out)
    s = r.series
    half = s.sizes["row"] // 2
    fy = (s["force_pressure_y_body"].values + s["force_viscous_y_body"].values)[half:]
    fx = (s["force_pressure_x_body"].values + s["force_viscous_x_body"].values)[half:]
    mz = (s["moment_pressure_body"].values + s["moment_viscous_body"].values)[half:]
    r.close()
    buoyancy = 1000.0 * 9.81 * 0.4 * 0.2  # B = 0.4 m, T = 0.2 m below y = 0.6 m
    assert fy.mean() == pytest.approx(buoyancy, rel=0.01)  # upward: positive
    assert abs(fx.mean()) < 1e-3 * buoyancy
    assert np.std(fy) < 0.01 * buoyancy
    # about the body's centre (1.0, 0.6), on its symmetry line: the buoyancy and the side
    # pressures have no moment
    assert abs(mz.mean()) < 1e-3 * buoyancy * 0.4


def test_coarse_sway_run_gives_coefficients_beside_the_reference(tmp_path):
    """cases/sway_rectangle.yaml (WCSPH) at dx = 0.04 (T = 5 dx, A = dx / 2), cut to 2 cycles
    in the window: the pipeline from the forced motion to a', b' and the potential-flow values,
    and a force in phase with theory. Measured: a' = 0.131 (potential 0.145), b' = 0.824
    (0.859); at dx = 0.02 and 5 cycles a' = 0.163, b' = 0.791."""
    from sphsim.config import load_case
    from sphsim.post.run import postprocess
    from tests.conftest import CASES
    out = tmp_path / "sw.nc"
    case = load_case(CASES / "sway_rectangle.yaml", [f"output.path={out}", "solver.dx=0.04",
                                                     "solver.end_time=4.6"])
    assert case.solver.scheme == "wcsph"
    assert Simulation(case).run().status == "finished"
    s = postprocess(out, tmp_path / "post")["sway"][0]
    assert s["omega_prime"] == pytest.approx(1.0, rel=1e-4)
    assert s["cycles"] == 2 and s["window"][1] < 4.65  # the run ends at the first step past 4.6 s
    assert s["a_prime_potential"] == pytest.approx(0.1448, abs=2e-3)
    assert s["b_prime_potential"] == pytest.approx(0.8593, abs=2e-3)
    assert s["b_prime"] == pytest.approx(s["b_prime_potential"], rel=0.15)
    assert s["a_prime"] == pytest.approx(s["a_prime_potential"], abs=0.05)


@pytest.mark.parametrize("scheme", ["wcsph", "isph"])
def test_wall_loads_stay_with_their_walls_as_particles_move(tmp_path, scheme):
    # the dam-break front has not reached the right wall by t = 0.3 s (x < 2.2 m): no fluid
    # particle is within the kernel support of that wall, so its load must be exactly zero;
    # a load computed before the particles are re-sorted by cell and summed after it would
    # put other walls' loads there
    from tests.conftest import CASES
    from sphsim.config import load_case
    case = load_case(CASES / "dam_break.yaml", [f"output.path={tmp_path / 'db.nc'}",
                                                "solver.dx=0.04", "solver.end_time=0.3",
                                                f"solver.scheme={scheme}"])
    Simulation(case).run()
    r = open_result(tmp_path / "db.nc")
    ser = r.series
    assert float(ser["front_x"].values.max()) < 3.0
    for k in ("force_pressure_x_right", "force_pressure_y_right", "force_viscous_x_right"):
        assert np.all(ser[k].values == 0.0), k
    assert float(np.mean(ser["force_pressure_x_left"].values)) < 0.0
    r.close()
