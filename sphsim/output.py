"""Streamed NetCDF output and atomic checkpoints.

The result file holds particle snapshots (dimensions `time`, unlimited, and `particle`) and,
in the group `series`, the time series (dimension `row`, unlimited, float64). Each write
opens the file, appends, syncs and closes (after Oceananigans' writers), so a run killed at
any moment between writes leaves a file that plain `xarray.open_dataset` reads with every
frame before the kill. Time-series rows are buffered in memory and flushed with every
snapshot and at least every `output.flush_seconds` of wall time: a kill loses at most those
rows. The resolved case YAML and the sphsim version are global attributes.

Checkpoints hold the full float64 state (every particle array, time, step, next dt, output
counters) in `<result>.ckpt.npz`, written to a temporary file then renamed, so a checkpoint
on disk is always complete. Snapshots are written in particle id order.
"""

from __future__ import annotations

import datetime as _dt
import os
import time
from pathlib import Path

import netCDF4
import numpy as np

from . import __version__
from .config import case_to_yaml
from .errors import CaseError, RunFailed

SNAPSHOT_FIELDS = {
    "x": ("m", "x position"),
    "y": ("m", "y position"),
    "u": ("m s-1", "x velocity"),
    "v": ("m s-1", "y velocity"),
    "p": ("Pa", "pressure"),
    "rho": ("kg m-3", "density"),
}

WALL_LOAD_FIELDS = {
    "wall_force_x": ("N m-1", "x force per unit length of the fluid on each boundary particle, "
                              "dynamic pressure plus viscous part (terms/boundary_force.py); 0 on "
                              "fluid particles"),
    "wall_force_y": ("N m-1", "y force per unit length of the fluid on each boundary particle, "
                              "dynamic pressure plus viscous part; 0 on fluid particles"),
}
"""Written with each snapshot when output.wall_loads is set, with the frame's `force_time`."""

SERIES_BASE = {
    "time": ("s", "simulated time"),
    "step": ("1", "step number"),
    "dt": ("s", "time step"),
    "kinetic_energy": ("J m-1", "kinetic energy of the fluid per unit length"),
    "potential_energy": ("J m-1", "gravitational potential energy of the fluid per unit length"),
    "total_mass": ("kg m-1", "total fluid mass per unit length (lost particles included)"),
    "max_velocity": ("m s-1", "largest fluid speed"),
    "particles_lost": ("1", "fluid particles that left the domain"),
    "wall_time": ("s", "wall-clock time of the run, summed over its resumptions"),
}


def checkpoint_path(result: str | Path) -> Path:
    return Path(str(result) + ".ckpt.npz")


class ResultWriter:
    def __init__(self, path, case, parts, series_fields: dict, *, overwrite=False,
                 resume_at: tuple[int, int] | None = None):
        self.path = Path(path)
        self.case = case
        self.series_fields = {**SERIES_BASE, **series_fields}
        self.dtype = "f4" if case.output.precision == "float32" else "f8"
        self.wall_loads = bool(case.output.wall_loads)
        self.flush_seconds = case.output.flush_seconds
        self.rows: list[dict] = []
        self.last_flush = time.monotonic()
        if resume_at is None:
            if self.path.exists() and not overwrite:
                raise CaseError(f"result file {self.path} exists; pass --overwrite to replace it "
                                "or --resume to continue it", path="output.path")
            self._create(parts)
            self.frame = 0
            self.row = 0
        else:
            if not self.path.exists():
                raise CaseError(f"cannot resume: result file {self.path} is missing")
            self.frame, self.row = resume_at
            with self._open("r") as ds:
                if ds.dimensions["time"].size < self.frame or \
                        ds["series"].dimensions["row"].size < self.row:
                    raise CaseError(f"cannot resume: {self.path} holds fewer frames than its "
                                    "checkpoint records (was it replaced?)")
                missing = [k for k in self.series_fields if k not in ds["series"].variables]
            if missing:  # a column this version records and the run's first piece did not
                with self._open("a") as ds:
                    for name in missing:
                        units, long = self.series_fields[name]
                        var = ds["series"].createVariable(name, "f8", ("row",),
                                                          fill_value=np.nan)
                        var.units, var.long_name = units, long + " (from the resume on)"
                        var.first_row = self.row  # NaN before it
            self.set_status("running")

    def _open(self, mode, tries: int = 20):
        """Open the result file, retrying for a while: another process may hold it briefly.
        Fails with CaseError before the run has written anything, RunFailed once it has."""
        for k in range(tries):
            try:
                return netCDF4.Dataset(self.path, mode)
            except OSError as e:
                if k == tries - 1:
                    msg = f"cannot open result file {self.path}: {e}"
                    if getattr(self, "frame", 0):
                        raise RunFailed(msg + "; the last checkpoint is kept, continue with "
                                        "--resume") from None
                    raise CaseError(msg) from None
                time.sleep(min(0.05 * 2**k, 2.0))

    def _create(self, parts):
        self.path.parent.mkdir(parents=True, exist_ok=True)
        tmp = self.path.with_name(self.path.name + ".tmp")
        order = parts.by_id()
        with netCDF4.Dataset(tmp, "w", format="NETCDF4") as ds:
            c = self.case
            ds.title = f"sphsim result: {c.name}"
            ds.Conventions = "CF-1.8"
            ds.sphsim_version = __version__
            ds.case_name = c.name
            ds.solver = c.solver.scheme
            ds.case_yaml = case_to_yaml(c)
            ds.created = _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds")
            ds.status = "running"
            ds.dx = c.solver.dx
            ds.h = c.h
            ds.c0 = c.c0
            ds.tags = ",".join(parts.tags)
            ds.createDimension("time", None)
            ds.createDimension("particle", parts.n)
            t = ds.createVariable("time", "f8", ("time",))
            t.units, t.long_name = "s", "simulated time"
            kind = ds.createVariable("kind", "i1", ("time", "particle"), zlib=True)
            kind.long_name = "particle kind"
            kind.flag_values = np.array([0, 1, 2], dtype="i1")
            kind.flag_meanings = "fluid boundary lost"
            tag = ds.createVariable("tag", "i2", ("particle",))
            tag.long_name = "boundary or fluid-block tag (index into the global attribute tags)"
            tag[:] = parts.tag[order]
            mass = ds.createVariable("mass", "f8", ("particle",))
            mass.units, mass.long_name = "kg m-1", "particle mass per unit length"
            mass[:] = parts.m[order]
            for name, (units, long) in SNAPSHOT_FIELDS.items():
                var = ds.createVariable(name, self.dtype, ("time", "particle"),
                                        chunksizes=(1, parts.n))
                var.units, var.long_name = units, long
            if self.wall_loads:
                for name, (units, long) in WALL_LOAD_FIELDS.items():
                    var = ds.createVariable(name, self.dtype, ("time", "particle"),
                                            chunksizes=(1, parts.n))
                    var.units, var.long_name = units, long
                ft = ds.createVariable("force_time", "f8", ("time",))
                ft.units = "s"
                ft.long_name = "time the frame's wall forces belong to (ISPH: the start of the step)"
            g = ds.createGroup("series")
            g.createDimension("row", None)
            for name, (units, long) in self.series_fields.items():
                var = g.createVariable(name, "f8", ("row",))
                var.units, var.long_name = units, long
        os.replace(tmp, self.path)

    def write_snapshot(self, t: float, parts, loads: dict | None = None) -> None:
        """One frame; `loads` (wall_force_x, wall_force_y per particle in the arrays' order,
        and force_time) where output.wall_loads is set and the file holds those variables."""
        order = parts.by_id()
        with self._open("a") as ds:
            k = self.frame
            for name in SNAPSHOT_FIELDS:
                ds[name][k, :] = getattr(parts, name)[order]
            if loads is not None and "wall_force_x" in ds.variables:
                for name in WALL_LOAD_FIELDS:
                    ds[name][k, :] = loads[name][order]
                ds["force_time"][k] = loads["force_time"]
            ds["kind"][k, :] = parts.kind[order]
            ds["time"][k] = t
            ds.sync()
        self.frame += 1
        self.flush(force=True)

    def add_row(self, row: dict) -> None:
        self.rows.append(row)
        if time.monotonic() - self.last_flush > self.flush_seconds:
            self.flush(force=True)

    def flush(self, force=False) -> None:
        if not self.rows:
            self.last_flush = time.monotonic()
            return
        with self._open("a") as ds:
            g = ds["series"]
            k0 = self.row
            k1 = k0 + len(self.rows)
            for name in self.series_fields:
                g[name][k0:k1] = np.array([r.get(name, np.nan) for r in self.rows], dtype="f8")
            ds.sync()
        self.row = k1
        self.rows.clear()
        self.last_flush = time.monotonic()

    def set_status(self, status: str) -> None:
        self.flush()
        with self._open("a") as ds:
            ds.status = status
            ds.sync()


def write_checkpoint(path, state, extra: dict) -> None:
    """Atomically write the float64 state and the loop counters."""
    path = Path(path)
    tmp = path.with_name(path.name + ".tmp.npz")
    arrays = state.particles.state()
    meta = {"t": state.t, "step": state.step, "dt": state.dt, **extra}
    with open(tmp, "wb") as f:
        np.savez(f, **arrays, tags=np.array(state.particles.tags),
                 **{f"meta_{k}": np.asarray(v) for k, v in meta.items()})
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


def read_checkpoint(path):
    """(arrays, tags, meta) from a checkpoint; CaseError when it is missing or unreadable."""
    path = Path(path)
    if not path.exists():
        raise CaseError(f"cannot resume: no checkpoint {path} (was the run started with this "
                        "output.path?)")
    try:
        with np.load(path, allow_pickle=False) as z:
            arrays = {k: z[k] for k in z.files if not k.startswith("meta_") and k != "tags"}
            tags = [str(s) for s in z["tags"]]
            meta = {k[5:]: z[k].item() if z[k].ndim == 0 else z[k] for k in z.files
                    if k.startswith("meta_")}
    except Exception as e:  # a damaged zip raises several kinds of error
        raise CaseError(f"checkpoint {path} is unreadable: {e}") from None
    return arrays, tags, meta
