"""Hard cases in their small sizes (sphsim/stability_suite.py), judged by the automatic
criteria of sphsim/post/stability.py: still water for 100 crossing times, the dam-break
impact, steep waves, large-amplitude sway, the coarsest accepted dx and a too large dt."""

import subprocess
import sys

import pytest

from sphsim.stability_suite import by_name, run_hard_case


def _crit(row):
    return {c["name"]: c for c in row["criteria"]}


@pytest.mark.parametrize("scheme", ["wcsph", "isph"])
def test_still_water_100_crossings(tmp_path, scheme):
    row = run_hard_case(by_name("still_water"), scheme, "small", tmp_path)
    c = _crit(row)
    assert row["t"] >= 45.0 - 1e-9
    # WCSPH from the lattice: 0.90% of sqrt(g d) at the top corners at this dx (2.3% before
    # the mirror floor of terms/wall_adami2012.py; docs/validation/stability.md)
    for name in ("status", "finite", "lost", "outside", "penetration", "mass", "energy", "dt",
                 "still speed", "settled speed", "flat surface", "spacing"):
        assert c[name]["passed"], c[name]["detail"]


def test_closest_pair_finds_a_pair_that_clusters():
    """The spacing criterion's distance: a lattice of spacing 0.1 with one particle moved to
    0.03 of its neighbour."""
    import numpy as np

    from sphsim.post.stability import _closest_pair
    X, Y = np.meshgrid(np.arange(10) * 0.1, np.arange(5) * 0.1)
    x, y = X.ravel(), Y.ravel()
    assert _closest_pair(x, y) == pytest.approx(0.1)
    x = x.copy()
    x[12] = x[11] + 0.03
    assert _closest_pair(x, y) == pytest.approx(0.03)


@pytest.mark.parametrize("scheme", ["wcsph", "isph"])
def test_dam_break_impact_and_steep_waves_stay_stable(tmp_path, scheme):
    for name in ("dam_break_impact", "steep_waves"):
        row = run_hard_case(by_name(name), scheme, "small", tmp_path)
        assert row["outcome"] == "stable" and row["passed"], (name, row.get("failed"),
                                                               row.get("message"))
        assert _crit(row)["energy"]["value"] < 0.01


def test_large_sway_wcsph_stable(tmp_path):
    row = run_hard_case(by_name("sway_large"), "wcsph", "small", tmp_path)
    assert row["passed"], row["failed"]
    c = _crit(row)
    assert "power_body" in c["energy"]["detail"]


def test_too_coarse_and_too_large_dt_refused_or_caught(tmp_path):
    row = run_hard_case(by_name("too_coarse_dam_break"), "wcsph", "small", tmp_path)
    assert row["outcome"] == "refused" and "fluid[0]" in row["message"]
    row = run_hard_case(by_name("dt_refused"), "wcsph", "small", tmp_path)
    assert row["outcome"] == "refused" and "solver.dt" in row["message"]
    for scheme in ("wcsph", "isph"):
        row = run_hard_case(by_name("dt_too_large"), scheme, "small", tmp_path)
        assert row["outcome"] == "caught" and row["passed"], row
        assert _crit(row)["finite"]["passed"]  # stopped before any NaN
    row = run_hard_case(by_name("coarsest_dam_break"), "isph", "small", tmp_path)
    assert row["passed"] and row["outcome"] in ("stable", "caught")


def test_cli_stability_exit_codes(tmp_path):
    run_hard_case(by_name("dt_too_large"), "isph", "small", tmp_path)
    run_hard_case(by_name("coarsest_dam_break"), "wcsph", "small", tmp_path)
    cmd = [sys.executable, "-m", "sphsim.cli", "stability"]
    bad = subprocess.run(cmd + [str(tmp_path / "dt_too_large_isph_small.nc")],
                         capture_output=True, text=True)
    assert bad.returncode == 1 and "FAIL status" in bad.stdout and "Traceback" not in bad.stderr
    ok = subprocess.run(cmd + [str(tmp_path / "coarsest_dam_break_wcsph_small.nc")],
                        capture_output=True, text=True)
    assert ok.returncode == 0, ok.stdout + ok.stderr
    assert "ok   penetration" in ok.stdout
    missing = subprocess.run(cmd + [str(tmp_path / "nope.nc")], capture_output=True, text=True)
    assert missing.returncode == 2 and "not found" in missing.stderr
