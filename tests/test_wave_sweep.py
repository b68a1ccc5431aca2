"""The kh sweep's tanks (scripts/wave_sweep.py) are valid cases sized from each wave length:
gauges every L/2 from two depths off the paddle over four wave lengths, two wave lengths of
clear water, then a one-wave-length damping layer, and a run long enough for the last gauge to
see the wave before anything reflected from the layer returns."""

import importlib.util
import math

import pytest

from sphsim.config import load_case
from sphsim.theory import group_speed, wavenumber
from sphsim.scene import resolve_damping, resolve_wavemaker
from tests.conftest import CASES, ROOT


def _sweep():
    spec = importlib.util.spec_from_file_location("wave_sweep", ROOT / "scripts" / "wave_sweep.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.mark.parametrize("kh", [3.0, 1.6, 1.2, 0.8])
def test_sweep_tank_is_sized_from_the_wave_length(kh, tmp_path):
    sets = _sweep().overrides(kh, 0.02, "isph", str(tmp_path / "x.nc"))
    case = load_case(CASES / "wave_tank.yaml", sets)
    wm = resolve_wavemaker(case)
    assert wm.kh == pytest.approx(kh, rel=1e-9)
    L = 2 * math.pi / float(wavenumber(wm.omega, 0.5))
    assert wm.wavelength == pytest.approx(L, rel=1e-6)
    g = list(case.probes.gauges)
    assert g[0] - wm.x >= 2 * 0.5 and len(g) == 10
    assert g[8] - g[0] == pytest.approx(4 * L, rel=1e-3)
    assert g[9] - g[8] == pytest.approx(0.25 * L, rel=1e-3)
    start, _ = resolve_damping(case, wm)[:2]
    assert start - g[8] == pytest.approx(2 * L, rel=1e-2)
    assert case.damping.length == pytest.approx(L, rel=1e-3)
    assert wm.H <= 0.04 * L + 1e-4  # H is written to 4 decimals
    cg = float(group_speed(wm.omega, 0.5))
    arrive = wm.ramp_time + (g[8] - wm.x) / cg + 2 * wm.period
    assert case.solver.end_time > arrive


def test_sweep_resumes_only_a_run_cut_short(tmp_path):
    """A point whose run was killed (status still 'running', a checkpoint beside it) is
    continued with --resume; a finished or failed one, or one without a checkpoint, is not."""
    import netCDF4

    from sphsim.output import checkpoint_path
    from sphsim.simulation import Simulation
    sweep = _sweep()
    out = tmp_path / "r.nc"
    assert not sweep.resumable(str(out))
    case = load_case(CASES / "dam_break.yaml", [f"output.path={out}", "solver.dx=0.04",
                                                "solver.end_time=0.02",
                                                "output.snapshot_interval=0.01"])
    Simulation(case).run()
    assert not sweep.resumable(str(out))  # finished
    for status, expect in (("running", True), ("failed: NaN in the velocity", False)):
        with netCDF4.Dataset(out, "a") as ds:
            ds.status = status
        assert sweep.resumable(str(out)) is expect, status
    with netCDF4.Dataset(out, "a") as ds:
        ds.status = "running"
    checkpoint_path(out).unlink()
    assert not sweep.resumable(str(out))
    assert sweep.loop_wall(str(out)) > 0
