"""Dam break (cases/dam_break.yaml, coarse twin dx = 0.04) against Martin & Moyce (1952)."""

import numpy as np
import pytest

from sphsim.post.dam_break import front_comparison
from sphsim.post.result import open_result
from sphsim.simulation import Simulation


@pytest.fixture(scope="module")
def dam(tmp_path_factory):
    from sphsim.config import load_case
    from tests.conftest import CASES
    out = tmp_path_factory.mktemp("db") / "db.nc"
    case = load_case(CASES / "dam_break.yaml", [f"output.path={out}", "solver.dx=0.04",
                                                "solver.end_time=0.62"])
    res = Simulation(case).run()
    assert res.status == "finished"
    r = open_result(out)
    yield case, r
    r.close()


def test_front_against_martin_moyce(dam):
    case, r = dam
    cmp = front_comparison(r, t_max_nondim=2.6)
    assert cmp["T_max"] >= 2.5
    # with the gate-opening shift of the reference data (T + 0.175): within 10%
    assert cmp["max_abs_relative_error_gate_shifted"] < 0.10, cmp["relative_error_gate_shifted"]
    # as is, the instantly released column runs ahead of the experiment by up to ~15% here
    assert cmp["max_abs_relative_error"] < 0.20, cmp["relative_error"]
    assert np.all(np.array(cmp["Z_sim"]) >= 1.0)


def test_mass_and_walls(dam):
    case, r = dam
    mass = r.series["total_mass"].values
    assert np.all(mass == mass[0])
    s = r.snapshots
    fluid = s["kind"].values == 0
    assert np.all(s["x"].values[fluid] > 0) and np.all(s["x"].values[fluid] < 4.0)
    assert np.all(s["y"].values[fluid] > 0)
