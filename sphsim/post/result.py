"""Open a result file as xarray datasets, with one clear error for a missing or corrupt file."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import xarray as xr

from ..config import Case, case_from_text
from ..errors import CaseError


@dataclass
class Result:
    path: Path
    snapshots: xr.Dataset
    series: xr.Dataset
    case: Case
    status: str

    def close(self):
        self.snapshots.close()
        self.series.close()


def open_result(path) -> Result:
    path = Path(path)
    if not path.exists():
        raise CaseError(f"result file not found: {path}")
    with open(path, "rb") as f:
        head = f.read(8)
    if not head.startswith((b"\x89HDF\r\n\x1a\n", b"CDF")):
        raise CaseError(f"{path} is not a readable sphsim result (NetCDF4) file: it does not "
                        f"start with a NetCDF or HDF5 signature ({len(head)} byte(s) read; "
                        "empty, cut at the start, or another kind of file)")
    snaps = None
    try:
        snaps = xr.open_dataset(path)
        series = xr.open_dataset(path, group="series")
    except Exception as e:  # netCDF4/HDF5 raise OSError, ValueError or KeyError on damage
        if snaps is not None:
            snaps.close()
        reason = str(e).strip().splitlines()[0] if str(e).strip() else type(e).__name__
        raise CaseError(f"{path} is not a readable sphsim result (NetCDF4) file: {reason} "
                        "(damaged or cut short)") from None
    yaml_text = snaps.attrs.get("case_yaml")
    if not yaml_text:
        raise CaseError(f"{path} has no case_yaml attribute: not a sphsim result file")
    case = case_from_text(yaml_text, source=f"{path}:case_yaml")
    return Result(path, snaps, series, case, str(snaps.attrs.get("status", "unknown")))
