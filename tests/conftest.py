"""Shared helpers: the bundled cases at coarse resolution, written to a temporary folder."""

from pathlib import Path

import pytest

from sphsim.config import load_case

ROOT = Path(__file__).resolve().parent.parent
CASES = ROOT / "cases"


@pytest.fixture
def make_case(tmp_path):
    def _make(name, *overrides, out="result.nc"):
        return load_case(CASES / f"{name}.yaml", [f"output.path={tmp_path / out}", *overrides])
    return _make
