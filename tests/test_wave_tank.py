"""Short coarse wave tank (cases/wave_tank.yaml cut to 3 m, dx = 0.025, H/dx = 2): the
first-harmonic height two depths from the paddle within 15% of Biesel's; the seed's kernel
keeps its waves with the hydrostatic split."""

import math

import numpy as np
import pytest

from sphsim.config import load_case
from sphsim.post.result import open_result
from sphsim.post.waves import harmonic_fit, height_decay, wave_analysis
from sphsim.simulation import Simulation
from tests.conftest import CASES

# the short coarse tank shared by the tests below
SHORT_TANK = ["solver.dx=0.025", "solver.end_time=5.0", "domain.length=3.0", "fluid[0].x=[0,3.0]",
              "damping.length=1.2", "wavemaker.ramp_periods=1"]


@pytest.fixture(scope="module")
def tank(tmp_path_factory):
    out = tmp_path_factory.mktemp("wt") / "wt.nc"
    case = load_case(CASES / "wave_tank.yaml", [
        f"output.path={out}", *SHORT_TANK, "probes.gauges=[1.05,1.3,2.9]",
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
    # the crest's arrival against linear theory's k (x - x_paddle): within 0.2 rad (T / 31;
    # 0.0004 and 0.033 rad at the two gauges when written)
    free = [q for q in wa["gauges"] if q["x"] < 1.8]  # the third is in the damping layer
    assert len(free) == 2 and all(abs(q["phase_error"]) < 0.2 for q in free), free


def test_postprocess_cli_window_and_tables(tank, tmp_path):
    """`sphsim postprocess --window` fits the given window (gauges.csv with the phase error,
    probes.csv against theory); a window that is not t0 < t1 is refused by name, exit 2."""
    import csv

    from typer.testing import CliRunner

    from sphsim.cli import app
    case, r = tank
    out = tmp_path / "post"
    res = CliRunner().invoke(app, ["postprocess", str(case.output.path), "--out", str(out),
                                   "--window", "3", "5"])
    assert res.exit_code == 0, res.output
    rows = list(csv.DictReader(open(out / "gauges.csv")))
    assert float(rows[0]["t0"]) == 3.0 and float(rows[0]["t1"]) == 5.0
    assert abs(float(rows[0]["phase_error"])) < 0.2
    probes = list(csv.DictReader(open(out / "probes.csv")))
    assert abs(float(probes[0]["u_error"])) < 0.3
    bad = CliRunner().invoke(app, ["postprocess", str(case.output.path), "--out", str(out),
                                   "--window", "5", "3"])
    assert bad.exit_code == 2 and "--window" in bad.output, bad.output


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



def test_damping_layer_absorbs_the_wave_that_enters_it(tank):
    """The layer (x from 1.8 m to the wall at 3 m) takes the wave out: 0.1 m from the wall, once
    the wave has run in (t = 4-5 s), the first-harmonic height is a fifth of the incident one
    at 1.3 m (0.0106 against 0.0478 m when written), where with the layer switched off
    (`damping.r_max=1e-9`) the wall's standing wave reads 0.0586 against 0.0539 m."""
    case, r = tank
    s = r.series
    t = s["time"].values
    heights = []
    for j, t0 in ((1, 3.0), (2, 4.0)):
        m = t >= t0
        _, a, b, _ = harmonic_fit(t[m], s[f"eta_{j}"].values[m], 2 * math.pi)
        heights.append(2 * math.hypot(a[0], b[0]))
    assert heights[1] < 0.4 * heights[0], heights


def test_height_decay_from_gauges_in_any_order():
    # H = 0.05 * 0.97^(x / L): 3% a wave length; the last two gauges listed out of order, as
    # the reflection pair is in the shallow case, must not shorten the span
    L = 5.236
    xs = [1.2, 3.818, 6.436, 9.054, 21.0, 20.5]
    Hs = [0.05 * 0.97 ** (x / L) for x in xs]
    decay, span = height_decay(xs, Hs, L)
    assert decay == pytest.approx(0.03, rel=1e-9)
    assert span == pytest.approx((21.0 - 1.2) / L)
