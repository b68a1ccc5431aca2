"""Commands end to end on small cases: run, check, postprocess, info, bench, schema."""

import json

import pytest

from typer.testing import CliRunner

from sphsim.cli import app
from tests.conftest import CASES

runner = CliRunner()
COARSE = ["--set", "solver.dx=0.04"]


def test_check_prints_counts_and_estimates():
    r = runner.invoke(app, ["check", str(CASES / "dam_break.yaml"), "--quiet"])
    assert r.exit_code == 0, r.output
    assert "fluid 20000" in r.output  # 1 m x 2 m at dx = 0.01
    for word in ("dt:", "steps:", "memory:", "run time:"):
        assert word in r.output
    r = runner.invoke(app, ["check", str(CASES / "hydrostatic.yaml")])
    assert r.exit_code == 0 and "# resolved case" in r.output and "h_factor: 1.3" in r.output


def test_run_postprocess_and_overwrite_protection(tmp_path):
    out = tmp_path / "db.nc"
    args = ["run", str(CASES / "dam_break.yaml"), *COARSE, "--set", f"output.path={out}",
            "--set", "solver.end_time=0.3", "--quiet"]
    r = runner.invoke(app, args)
    assert r.exit_code == 0, r.output
    assert "finished" in r.output and "steps/s" in r.output
    # the loop's wall by phase, the solver's and the output's, each a share of it
    phases = dict(item.rsplit(" ", 1) for item in
                  r.output.split("phases: ")[1].splitlines()[0].split(", "))
    assert {"neighbours", "rates", "health", "output"} <= set(phases)
    shares = [float(v.rstrip("%")) for v in phases.values()]
    assert all(0 <= v <= 100 for v in shares) and 50 <= sum(shares) <= 101
    before = out.read_bytes()
    r = runner.invoke(app, args)
    assert r.exit_code == 2 and "--overwrite" in r.output
    assert out.read_bytes() == before
    r = runner.invoke(app, args + ["--overwrite"])
    assert r.exit_code == 0
    r = runner.invoke(app, ["postprocess", str(out), "--out", str(tmp_path / "post")])
    assert r.exit_code == 0, r.output
    summary = json.loads((tmp_path / "post" / "summary.json").read_text())
    assert summary["front"]["T_max"] > 1.0
    assert (tmp_path / "post" / "front_vs_martin_moyce.png").stat().st_size > 10_000
    rows = (tmp_path / "post" / "front.csv").read_text().splitlines()
    assert rows[0].startswith("T,Z_reference,Z_sim") and len(rows) >= 4
    # info: what the file holds, as text and JSON
    r = runner.invoke(app, ["info", str(out)])
    assert r.exit_code == 0, r.output
    assert "case 'dam_break'" in r.output and "solver wcsph" in r.output
    assert "status: finished" in r.output and "forces on: bottom, left, right" in r.output
    r = runner.invoke(app, ["info", str(out), "--json"])
    i = json.loads(r.output)
    assert i["particles"]["fluid"] + i["particles"]["lost"] == 25 * 50
    assert i["time_span"][1] >= 0.3 and i["frames"] >= 7 and i["series_rows"] > 10
    assert i["checkpoint"]["t"] == i["time_span"][1] and i["resumable"] is False


def test_postprocess_corrupt_or_missing_file(tmp_path):
    bad = tmp_path / "bad.nc"
    bad.write_bytes(b"\x89HDF\r\n garbage" * 50)
    r = runner.invoke(app, ["postprocess", str(bad)])
    assert r.exit_code == 2 and "not a readable sphsim result" in r.output
    assert "Traceback" not in r.output
    r = runner.invoke(app, ["postprocess", str(tmp_path / "none.nc")])
    assert r.exit_code == 2 and "not found" in r.output
    r = runner.invoke(app, ["info", str(bad)])
    assert r.exit_code == 2 and "not a readable sphsim result" in r.output


@pytest.mark.parametrize("content", [b"", b"t,x\n0,1\n"])
def test_an_empty_or_foreign_result_file_is_named_as_such(tmp_path, content):
    bad = tmp_path / "bad.nc"
    bad.write_bytes(content)
    r = runner.invoke(app, ["postprocess", str(bad)])
    assert r.exit_code == 2 and "Traceback" not in r.output
    assert f"does not start with a NetCDF or HDF5 signature ({len(content[:8])} byte(s)" in r.output


def test_resume_without_checkpoint_is_clear(tmp_path):
    r = runner.invoke(app, ["run", str(CASES / "dam_break.yaml"), *COARSE, "--set",
                            f"output.path={tmp_path / 'x.nc'}", "--resume"])
    assert r.exit_code == 2 and "no checkpoint" in r.output


def test_bench_reports_rates():
    r = runner.invoke(app, ["bench", "--steps", "20", "--threads", "1", *COARSE])
    assert r.exit_code == 0, r.output
    assert "steps/s" in r.output and "particle-steps/s" in r.output and "JIT" in r.output


def test_schema_lists_units():
    r = runner.invoke(app, ["schema"])
    assert r.exit_code == 0
    s = json.loads(r.output)
    dx = s["$defs"]["Solver"]["properties"]["dx"]
    assert dx["units"] == "m" and "[m]" in dx["description"]


def test_template_prints_a_case_that_loads(tmp_path):
    from sphsim.config import load_case
    r = runner.invoke(app, ["template", "wave_tank"])
    assert r.exit_code == 0, r.output
    assert r.output.startswith("# Numerical wave tank")
    f = tmp_path / "mine.yaml"
    f.write_text(r.output)
    assert load_case(f).wavemaker.wave_height == 0.05
    r = runner.invoke(app, ["template", "sway"])  # the short name of sway_rectangle
    assert r.exit_code == 0 and "sway:" in r.output
    f.write_text(r.output)
    assert load_case(f).sway.omega_prime == 1.0
    r = runner.invoke(app, ["template", "heave"])
    assert r.exit_code == 2 and "expected one of" in r.output
