"""Short coarse wave tank (cases/wave_tank.yaml cut to 3 m, dx = 0.025, H/dx = 2): the
first-harmonic height two depths from the paddle within 15% of Biesel's; the seed's kernel
keeps its waves with the hydrostatic split."""

import math

import numpy as np
import pytest

from sphsim.config import load_case
from sphsim.post.result import open_result
from sphsim.post.waves import harmonic_fit, wave_analysis
from sphsim.simulation import Simulation
from tests.conftest import CASES

# the short coarse tank shared by the tests below
SHORT_TANK = ["solver.dx=0.025", "solver.end_time=5.0", "domain.length=3.0", "fluid[0].x=[0,3.0]",
              "damping.length=1.2", "wavemaker.ramp_periods=1"]


@pytest.fixture(scope="module")
def tank(tmp_path_factory):
    out = tmp_path_factory.mktemp("wt") / "wt.nc"
    case = load_case(CASES / "wave_tank.yaml", [
        f"output.path={out}", *SHORT_TANK, "probes.gauges=[1.05,1.3]",
        "probes.points=[[1.05,0.3]]", "output.snapshot_interval=1.0"])
    res = Simulation(case).run()
    assert res.status == "finished"
    r = open_result(out)
    yield case, r
    r.close()


def test_height_near_paddle_within_15_percent_of_biesel(tank):
    case, r = tank
    s = r.series
    t = s["time"].values
    m = t >= 3.0  # the ramped front passed 1.05 m at about 1 + 1.2 s
    _, a, b, _ = harmonic_fit(t[m], s["eta_0"].values[m], 2 * math.pi)
    H1 = 2 * math.hypot(a[0], b[0])
    assert abs(H1 / 0.05 - 1) < 0.15, H1
    # the run recorded the theoretical elevation and the paddle motion beside it
    th = s["eta_theory_0"].values[m]
    assert np.max(th) == pytest.approx(0.025, rel=0.02)
    assert np.max(np.abs(s["piston_x"].values)) == pytest.approx(
        0.5 * 0.05 / 1.71422593, rel=5e-3)  # sampled every 0.02 s


def test_postprocess_tables(tank):
    case, r = tank
    wa = wave_analysis(r, window=(3.0, 5.0))
    g = wa["gauges"][0]
    assert g["samples"] > 50 and abs(g["H_error"]) < 0.15
    assert abs(g["T_zero_crossing"] - 1.0) < 0.05
    p = wa["probes"][0]
    assert abs(p["p_error"]) < 0.3 and abs(p["u_error"]) < 0.3, p


def _seed_kernel_height(tmp_path, split: bool) -> float:
    """First-harmonic height at 1.05 m over 3-5 s on the short coarse tank, with the seed's
    quartic kernel at h = 1.3 dx."""
    out = tmp_path / f"q{int(split)}.nc"
    case = load_case(CASES / "wave_tank.yaml", [
        f"output.path={out}", *SHORT_TANK, "probes.gauges=[1.05]", "probes.points=[]",
        "output.snapshot_interval=5.0",
        "solver.kernel=quartic", "solver.h_factor=1.3", f"physics.hydrostatic_split={split}"])
    assert Simulation(case).run().status == "finished"
    r = open_result(out)
    s = r.series
    t = s["time"].values
    m = t >= 3.0
    _, a, b, _ = harmonic_fit(t[m], s["eta_0"].values[m], 2 * math.pi)
    r.close()
    return 2 * math.hypot(a[0], b[0]) / 0.05


def test_hydrostatic_split_keeps_the_seed_kernels_waves(tmp_path):
    """With the seed's quartic kernel at h = 1.3 dx, WCSPH loses most of the wave within a
    wave length at this resolution (docs/validation/waves.md: 0.40 of the height at 1 m); the
    hydrostatic split, which keeps the symmetric pressure term's error on disordered particles
    from multiplying the hydrostatic background, keeps it: within 30% of the target with it,
    below 60% without."""
    without = _seed_kernel_height(tmp_path, False)
    with_split = _seed_kernel_height(tmp_path, True)
    assert 0.7 < with_split < 1.1, with_split  # measured 0.78 (dx 0.025, 3 m tank)
    assert without < 0.6, without  # measured 0.49
