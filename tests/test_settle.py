"""Settling pre-run (sphsim/settle.py): WCSPH still water started from the lattice has a
start-up transient at the top corners (0.75% of sqrt(g d) at dx = 0.025 m); after `solver.settle_time` it stays at rest, the clock
starts at 0 and the boundaries have not moved."""

import numpy as np
import pytest

from sphsim.config import load_case
from sphsim.particles import BOUNDARY, FLUID
from sphsim.post.result import open_result
from sphsim.simulation import Simulation
from sphsim.stability_suite import COARSE_TANK
from tests.conftest import CASES

G_D = (9.81 * 0.5) ** 0.5


def _still(tmp_path, name, extra):
    out = tmp_path / f"{name}.nc"
    case = load_case(CASES / "hydrostatic.yaml", [f"output.path={out}", "solver.dx=0.025",
                                                  "solver.end_time=0.3",
                                                  "output.snapshot_interval=0.1",
                                                  "output.series_interval=0.01"] + extra)
    res = Simulation(case).run()
    assert res.status == "finished"
    return open_result(out)


def test_settling_removes_the_start_up_transient(tmp_path):
    raw = _still(tmp_path, "raw", [])
    settled = _still(tmp_path, "settled", ["solver.settle_time=0.5"])
    v_raw = float(np.max(raw.series["max_velocity"].values)) / G_D
    v_set = float(np.max(settled.series["max_velocity"].values)) / G_D
    t = settled.series["time"].values
    # measured at dx = 0.025: 0.75% of sqrt(g d) from the lattice (1.6% before the mirror
    # floor of terms/wall_adami2012.py), 0.02% after settling
    assert v_raw > 0.005, v_raw
    assert v_set < 0.002 and v_set < v_raw / 5, (v_set, v_raw)
    assert t[0] == 0.0 and t[-1] == pytest.approx(0.3, abs=0.02)
    assert np.all(settled.series["total_mass"].values == raw.series["total_mass"].values[0])
    s = settled.snapshots
    kind = s["kind"].values
    y = s["y"].values
    fluid = kind[0] == FLUID
    # the surface has not sunk: the top particle within dx / 4 of the lattice's top row
    assert abs(y[0][fluid].max() - raw.snapshots["y"].values[0][fluid].max()) < 0.025 / 4
    raw.close()
    settled.close()


def test_settling_holds_the_boundaries_at_their_start(tmp_path):
    out = tmp_path / "wt.nc"
    case = load_case(CASES / "wave_tank.yaml", COARSE_TANK + [
        f"output.path={out}", "solver.dx=0.04", "solver.end_time=0.05",
        "output.snapshot_interval=0.05", "solver.settle_time=0.2"])
    sim = Simulation(case)
    x0 = sim.state.particles.x[sim.state.particles.kind == BOUNDARY].copy()
    assert sim.run().status == "finished"
    r = open_result(out)
    first = r.snapshots.isel(time=0)
    assert float(first["time"]) == 0.0
    xb = first["x"].values[first["kind"].values == BOUNDARY]
    assert np.allclose(np.sort(xb), np.sort(x0), atol=1e-12)
    r.close()


def test_negative_settle_time_is_refused():
    from sphsim.errors import CaseError
    with pytest.raises(CaseError, match="settle_time"):
        load_case(CASES / "hydrostatic.yaml", ["solver.settle_time=-1"])
