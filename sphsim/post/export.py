"""`sphsim export --vtk`: one VTU file per frame (meshio) and a PVD collection with the frame
times, so that ParaView opens the whole series at once (File > Open > <result>.pvd)."""

from __future__ import annotations

from pathlib import Path
from xml.sax.saxutils import quoteattr

import numpy as np

from ..errors import CaseError
from ..particles import LOST
from .plots import frame_index


def export_vtk(res, outdir, frames: list[int] | None = None) -> list[Path]:
    """Write <stem>_NNNN.vtu for each frame (all when None) and <stem>.pvd; returns the paths
    (the PVD last). Points carry velocity (3 components, w = 0), pressure, density, speed,
    kind, boundary tag and particle id; lost particles are left out."""
    import meshio

    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    stem = res.path.stem
    snaps = res.snapshots
    n = snaps["time"].size
    if n == 0:
        raise CaseError(f"{res.path} holds no frames")
    frames = list(range(n)) if frames is None else frames
    tags = np.asarray(snaps["tag"].values, dtype=np.int32)
    mass = np.asarray(snaps["mass"].values, dtype=np.float64)
    pid = np.arange(tags.size, dtype=np.int32)
    files, entries = [], []
    for k in frames:
        s = snaps.isel(time=k)
        keep = s["kind"].values != LOST
        x = s["x"].values[keep].astype(np.float64)
        y = s["y"].values[keep].astype(np.float64)
        u = s["u"].values[keep].astype(np.float64)
        v = s["v"].values[keep].astype(np.float64)
        pts = np.column_stack([x, y, np.zeros_like(x)])
        data = {"velocity": np.column_stack([u, v, np.zeros_like(u)]),
                "pressure": s["p"].values[keep].astype(np.float64),
                "density": s["rho"].values[keep].astype(np.float64),
                "speed": np.hypot(u, v),
                "kind": s["kind"].values[keep].astype(np.int32),
                "tag": tags[keep], "mass": mass[keep], "id": pid[keep]}
        mesh = meshio.Mesh(pts, [("vertex", np.arange(x.size, dtype=np.int64)[:, None])],
                           point_data=data)
        name = f"{stem}_{k:04d}.vtu"
        meshio.write(outdir / name, mesh, file_format="vtu")
        files.append(outdir / name)
        entries.append((float(s["time"].values), name))
    pvd = outdir / f"{stem}.pvd"
    lines = ['<?xml version="1.0"?>',
             '<VTKFile type="Collection" version="0.1" byte_order="LittleEndian">',
             "  <Collection>"]
    lines += [f'    <DataSet timestep="{t:.9g}" group="" part="0" file={quoteattr(f)}/>'
              for t, f in entries]
    lines += ["  </Collection>", "</VTKFile>"]
    pvd.write_text("\n".join(lines) + "\n")
    files.append(pvd)
    return files


def frames_for(res, every: int = 1, time: float | None = None) -> list[int]:
    """Frame indices: the one nearest `time`, or every `every`-th frame."""
    if time is not None:
        return [frame_index(res, time)]
    if every < 1:
        raise CaseError("--every must be at least 1")
    return list(range(0, res.snapshots["time"].size, every))
