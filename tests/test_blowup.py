"""A run that blows up stops with a diagnosis, a non-zero exit code and its output intact;
a too large fixed dt is refused before the run starts."""

import numpy as np
import pytest
import xarray as xr
from typer.testing import CliRunner

from sphsim.cli import app
from sphsim.config import load_case
from sphsim.errors import CaseError
from sphsim.simulation import Simulation
from tests.conftest import CASES

runner = CliRunner()


def test_too_large_fixed_dt_is_refused(tmp_path):
    case = load_case(CASES / "dam_break.yaml", [f"output.path={tmp_path / 'r.nc'}",
                                                "solver.dx=0.04", "solver.dt=0.01"])
    with pytest.raises(CaseError, match="acoustic limit"):
        Simulation(case)
    assert not (tmp_path / "r.nc").exists()


def test_unstable_fixed_dt_is_caught_with_diagnosis(tmp_path):
    # 1.9 x the acoustic limit passes the start-up check but is unstable: caught, not NaN
    case = load_case(CASES / "dam_break.yaml", [f"output.path={tmp_path / 'r.nc'}",
                                                "solver.dx=0.04"])
    from sphsim.simulation import acoustic_dt_limit
    dt = 1.9 * acoustic_dt_limit(case)
    case = load_case(CASES / "dam_break.yaml", [f"output.path={tmp_path / 'r.nc'}",
                                                "solver.dx=0.04", f"solver.dt={dt}",
                                                "solver.check_every=1"])
    res = Simulation(case).run()
    assert res.status == "failed"
    msg = res.diagnosis.format()
    assert "likely cause" in msg
    ds = xr.open_dataset(tmp_path / "r.nc")
    assert ds.attrs["status"].startswith("failed")
    assert ds.sizes["time"] >= 2
    good = ds.isel(time=slice(0, -1))
    assert np.all(np.isfinite(good["x"].values))


def test_cli_blowup_exit_code_and_kept_output(tmp_path):
    out = tmp_path / "b.nc"
    # a speed of sound far too low for the column: density leaves its range
    r = runner.invoke(app, ["run", str(CASES / "dam_break.yaml"), "--set", "solver.dx=0.04",
                            "--set", f"output.path={out}", "--set",
                            "physics.sound_speed_factor=1.0", "--quiet"])
    assert r.exit_code == 1, r.output
    assert "run stopped at t =" in r.output and "likely cause" in r.output
    assert "Traceback" not in r.output
    ds = xr.open_dataset(out)
    assert ds.sizes["time"] >= 2 and ds.attrs["status"].startswith("failed")
