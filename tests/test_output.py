"""Output that streams and survives: self-describing NetCDF, exact resume, SIGKILL mid-run."""

import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
import xarray as xr

from sphsim import __version__
from sphsim.config import load_case
from sphsim.errors import CaseError
from sphsim.output import checkpoint_path, read_checkpoint
from sphsim.simulation import Simulation
from tests.conftest import CASES, ROOT

COARSE = ["solver.dx=0.04", "output.snapshot_interval=0.05", "output.series_interval=0.01"]


def _final_state(path):
    arrays, tags, meta = read_checkpoint(checkpoint_path(path))
    return arrays, meta


def test_result_file_explains_itself(tmp_path):
    out = tmp_path / "r.nc"
    case = load_case(CASES / "dam_break.yaml", [f"output.path={out}", *COARSE,
                                                "solver.end_time=0.1"])
    Simulation(case).run()
    ds = xr.open_dataset(out)
    assert ds.attrs["sphsim_version"] == __version__
    assert "dam_break" in ds.attrs["case_yaml"] and ds.attrs["status"] == "finished"
    assert ds["x"].dtype == np.float32 and ds["x"].attrs["units"] == "m"
    assert ds.sizes["time"] == 3  # t = 0, 0.05, 0.1 (+ the final frame coincides)
    ser = xr.open_dataset(out, group="series")
    for name in ("time", "dt", "kinetic_energy", "potential_energy", "total_mass",
                 "max_velocity", "particles_lost"):
        assert ser[name].dtype == np.float64, name
    assert np.all(np.diff(ser["time"].values) > 0)


def test_existing_result_not_overwritten(tmp_path):
    out = tmp_path / "r.nc"
    out.write_bytes(b"precious")
    case = load_case(CASES / "dam_break.yaml", [f"output.path={out}", *COARSE])
    with pytest.raises(CaseError, match="--overwrite"):
        Simulation(case)
    assert out.read_bytes() == b"precious"


def test_resume_gives_identical_state(tmp_path):
    """2N steps straight against N, resume, N: every array identical."""
    a = tmp_path / "a.nc"
    b = tmp_path / "b.nc"
    straight = load_case(CASES / "dam_break.yaml", [f"output.path={a}", *COARSE,
                                                    "solver.end_time=0.3"])
    ra = Simulation(straight).run()
    first = load_case(CASES / "dam_break.yaml", [f"output.path={b}", *COARSE,
                                                 "solver.end_time=0.15"])
    rb1 = Simulation(first).run()
    assert 0 < rb1.steps < ra.steps
    second = load_case(CASES / "dam_break.yaml", [f"output.path={b}", *COARSE,
                                                  "solver.end_time=0.3"])
    Simulation(second, resume=True).run()
    sa, ma = _final_state(a)
    sb, mb = _final_state(b)
    assert ma["step"] == mb["step"] and ma["t"] == mb["t"]
    for k in sa:
        np.testing.assert_array_equal(sa[k], sb[k], err_msg=k)
    da, db = xr.open_dataset(a), xr.open_dataset(b)
    assert da.sizes["time"] == db.sizes["time"]
    np.testing.assert_array_equal(da["x"].values, db["x"].values)
    np.testing.assert_array_equal(da["time"].values, db["time"].values)
    sera, serb = xr.open_dataset(a, group="series"), xr.open_dataset(b, group="series")
    np.testing.assert_array_equal(sera["kinetic_energy"].values, serb["kinetic_energy"].values)


def test_resume_refuses_other_case(tmp_path):
    out = tmp_path / "r.nc"
    c = load_case(CASES / "dam_break.yaml", [f"output.path={out}", *COARSE, "solver.end_time=0.05"])
    Simulation(c).run()
    other = load_case(CASES / "dam_break.yaml", [f"output.path={out}", *COARSE,
                                                 "physics.rho0=1025"])
    with pytest.raises(CaseError, match="different case"):
        Simulation(other, resume=True)


def test_resume_takes_other_pressure_solver_settings_not_another_tolerance(tmp_path):
    """The pressure solver's settings (simulation.SOLVE_SETTINGS) may change on resuming, as
    the diagnosis of a failed solve suggests another preconditioner; its tolerance, which
    changes the answer, may not."""
    out = tmp_path / "r.nc"
    base = [f"output.path={out}", *COARSE, "solver.scheme=isph"]
    Simulation(load_case(CASES / "dam_break.yaml", [*base, "solver.end_time=0.05"])).run()
    other = load_case(CASES / "dam_break.yaml", [
        *base, "solver.end_time=0.1", "solver.isph.amg=smoothed_aggregation",
        "solver.isph.smoother_blocks=1", "solver.isph.fine_update=false"])
    res = Simulation(other, resume=True).run()
    assert res.t >= 0.1 - 1e-12
    tighter = load_case(CASES / "dam_break.yaml", [*base, "solver.end_time=0.15",
                                                   "solver.isph.rtol=1e-8"])
    with pytest.raises(CaseError, match="different case"):
        Simulation(tighter, resume=True)
    # a checkpoint of an older sphsim, whose key held the solver settings, still resumes
    from sphsim.simulation import _resume_key
    ck = checkpoint_path(out)
    with np.load(ck) as z:
        data = {k: z[k] for k in z.files}
    data["meta_resume_key"] = np.asarray(_resume_key(other, solve_settings=True))
    with open(ck, "wb") as f:
        np.savez(f, **data)
    later = load_case(CASES / "dam_break.yaml", [*base, "solver.end_time=0.15",
                                                 "solver.isph.amg=smoothed_aggregation",
                                                 "solver.isph.smoother_blocks=1",
                                                 "solver.isph.fine_update=false"])
    assert Simulation(later, resume=True).run().t >= 0.15 - 1e-12


def test_run_survives_a_reader_holding_the_file(tmp_path):
    """A user's xarray session (with HDF5 file locking on) holding the result open must not
    stop the run, which opens the file for every write."""
    out = tmp_path / "held.nc"
    args = [sys.executable, "-m", "sphsim.cli", "run", str(CASES / "dam_break.yaml"),
            "--set", f"output.path={out}", "--set", "solver.dx=0.04",
            "--set", "solver.end_time=0.6", "--set", "output.snapshot_interval=0.01", "--quiet"]
    env = {k: v for k, v in os.environ.items() if k != "HDF5_USE_FILE_LOCKING"}
    env["PYTHONPATH"] = str(ROOT)
    reader = ("import sys, time, xarray as xr\n"
              "ds = xr.open_dataset(sys.argv[1])\n"
              "print(ds.sizes['time'], flush=True)\n"
              "time.sleep(30)\n")
    proc = subprocess.Popen(args, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True)
    deadline = time.time() + 120
    while not out.exists() and time.time() < deadline:
        time.sleep(0.02)
    time.sleep(0.5)
    held = subprocess.Popen([sys.executable, "-c", reader, str(out)], env=env,
                            stdout=subprocess.PIPE, text=True)
    try:
        assert held.stdout.readline().strip().isdigit()  # the reader has the file open
        _, err = proc.communicate(timeout=240)
        assert proc.returncode == 0, err
    finally:
        held.kill()
    ds = xr.open_dataset(out)
    assert ds.attrs["status"] == "finished" and ds.sizes["time"] >= 50


def test_sigkill_leaves_readable_file_and_resumes(tmp_path):
    out = tmp_path / "k.nc"
    args = [sys.executable, "-m", "sphsim.cli", "run", str(CASES / "dam_break.yaml"),
            "--set", f"output.path={out}", "--set", "solver.dx=0.02",
            "--set", "solver.end_time=0.5", "--set", "output.snapshot_interval=0.02",
            "--set", "output.series_interval=0.005", "--set", "output.checkpoint_interval=0.04",
            "--quiet"]
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    proc = subprocess.Popen(args, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    ck = checkpoint_path(out)
    deadline = time.time() + 240
    while time.time() < deadline and proc.poll() is None:
        if ck.exists():
            _, meta = _final_state(out)
            if meta["t"] >= 0.12:
                break
        time.sleep(0.05)
    assert proc.poll() is None, "run ended before it could be killed"
    time.sleep(0.37)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    ds = xr.open_dataset(out)
    n = ds.sizes["time"]
    assert n >= 4
    assert np.all(np.isfinite(ds["x"].values))
    assert np.all(np.diff(ds["time"].values) > 0)
    assert ds.attrs["status"] == "running"
    ds.close()
    _, meta = _final_state(out)
    assert meta["t"] < 0.5
    done = subprocess.run(args + ["--resume"], env=env, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    ds = xr.open_dataset(out)
    assert ds.attrs["status"] == "finished"
    assert ds["time"].values[-1] >= 0.5
    assert np.all(np.diff(ds["time"].values) > 0)
    # the same final state as a run that never stopped
    ref = tmp_path / "ref.nc"
    straight = subprocess.run([a if a != str(out) else str(ref) for a in
                               [x.replace(f"output.path={out}", f"output.path={ref}")
                                for x in args]], env=env, capture_output=True, text=True)
    assert straight.returncode == 0, straight.stderr
    s1, m1 = _final_state(out)
    s2, m2 = _final_state(ref)
    assert m1["step"] == m2["step"]
    for k in s1:
        np.testing.assert_array_equal(s1[k], s2[k], err_msg=k)


def test_resume_adds_a_series_column_the_first_piece_lacked(tmp_path, monkeypatch):
    """A run started by an older version that recorded fewer series columns continues: the
    resume adds the new column (NaN over the rows written before it)."""
    import sphsim.output as output
    b = tmp_path / "b.nc"
    first = load_case(CASES / "dam_break.yaml", [f"output.path={b}", *COARSE,
                                                 "solver.end_time=0.05"])
    Simulation(first).run()
    monkeypatch.setattr(output, "SERIES_BASE",
                        {**output.SERIES_BASE, "new_column": ("1", "a column added later")})
    second = load_case(CASES / "dam_break.yaml", [f"output.path={b}", *COARSE,
                                                  "solver.end_time=0.1"])
    res = Simulation(second, resume=True).run()
    assert res.status == "finished"
    ser = xr.open_dataset(b, group="series")
    assert ser["time"].values[-1] >= 0.1 - 1e-9
    assert ser["new_column"].sizes["row"] == ser["time"].sizes["row"]
    assert "added later (from the resume on)" in ser["new_column"].attrs["long_name"]
    first = int(ser["new_column"].attrs["first_row"])
    assert 0 < first < ser.sizes["row"] and np.all(np.isnan(ser["new_column"].values[:first]))
    n = ser.sizes["row"]
    ser.close()
    import netCDF4

    from sphsim.post.result import open_result
    from sphsim.post.stability import assess
    with netCDF4.Dataset(b, "a") as ds:  # what a column the solver measures holds from there
        ds["series"]["new_column"][first:n] = np.zeros(n - first)
    r = open_result(b)
    finite = next(c for c in assess(r) if c.name == "finite")
    r.close()
    assert finite.passed, finite.detail  # the NaN before the column existed is not a NaN field
