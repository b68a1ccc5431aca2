"""`sphsim plot`: pictures of a result, headless (Agg), PNG files named after what they show.

- snapshot: particles of one frame coloured by a field (pressure, speed, u, v, density, kind),
  walls in grey, and the free surface found by the arc method (Dilts 2000) on that frame;
- gauges: elevation at each gauge against linear theory (the postprocess picture);
- forces: force on each boundary against time, pressure and viscous parts apart;
- an animation of the snapshot field over all frames, GIF (Pillow) or MP4 (ffmpeg).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..errors import CaseError
from ..particles import BOUNDARY, FLUID, LOST

FIELDS = {"p": "pressure p [Pa]", "speed": "speed |u| [m/s]", "u": "u [m/s]",
          "v": "v [m/s]", "rho": "density [kg/m^3]", "kind": "kind (0 fluid, 1 boundary)"}


def _plt():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def frame_index(res, time: float | None) -> int:
    """Index of the frame nearest to `time` (the last frame when None)."""
    times = res.snapshots["time"].values
    if times.size == 0:
        raise CaseError(f"{res.path} holds no frames")
    return times.size - 1 if time is None else int(np.argmin(np.abs(times - time)))


def frame_arrays(res, k: int) -> dict:
    """Positions, kinds and fields of frame k, lost particles dropped."""
    s = res.snapshots.isel(time=k)
    kind = s["kind"].values.astype(np.int8)
    keep = kind != LOST
    out = {"t": float(s["time"].values), "kind": kind[keep]}
    for name in ("x", "y", "u", "v", "p", "rho"):
        out[name] = s[name].values[keep].astype(float)
    out["mass"] = res.snapshots["mass"].values[keep].astype(float)
    out["speed"] = np.hypot(out["u"], out["v"])
    return out


def surface_flags(res, f: dict) -> np.ndarray:
    """Arc-method free-surface flags of a frame's particles (the detection ISPH uses)."""
    from ..neighbours import Grid, bin_particles
    from ..particles import Particles
    from ..terms.free_surface import detect

    case = res.case
    dx, h = case.solver.dx, case.h
    p = Particles.create(f["x"], f["y"], f["kind"], np.zeros(f["x"].size), f["mass"], f["rho"],
                         ["all"])
    g = Grid.around(f["x"].min(), f["x"].max(), f["y"].min(), f["y"].max(), 2 * h)
    perm, cs, cell, _ = bin_particles(p.x, p.y, np.ones(p.n, bool), g.xmin, g.ymin, g.size,
                                      g.nx, g.ny)
    p.reorder(perm)
    flags = detect(p, cell, cs, g, h, case.solver.kernel,
                   radius=case.solver.isph.arc_radius * dx)["arc"]
    out = np.zeros(p.n, bool)
    out[perm] = flags
    return out


def _draw_frame(ax, res, f, field, surface, clim=None):
    fluid = f["kind"] == FLUID
    walls = f["kind"] == BOUNDARY
    size = max(0.5, min(8.0, 3e4 / max(f["x"].size, 1)))
    ax.scatter(f["x"][walls], f["y"][walls], s=size, c="0.6", lw=0)
    c = f["kind"][fluid] if field == "kind" else f[field][fluid]
    sc = ax.scatter(f["x"][fluid], f["y"][fluid], s=size, c=c, cmap="viridis", lw=0,
                    vmin=None if clim is None else clim[0], vmax=None if clim is None else clim[1])
    if surface is not None and surface.any():
        ax.scatter(f["x"][surface], f["y"][surface], s=size * 1.5, c="crimson", lw=0,
                   label=f"free surface (arc method, {int(surface.sum())})")
        ax.legend(loc="upper right", fontsize=7, markerscale=3)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(f"{res.case.name} ({res.case.solver.scheme}), t = {f['t']:.3f} s, "
                 f"dx = {res.case.solver.dx:g} m")
    return sc


def _crop(f, flags, xlim, ylim):
    """The particles inside the window (xlim, ylim: (min, max) or None)."""
    keep = np.ones(f["x"].size, bool)
    for lim, c in ((xlim, "x"), (ylim, "y")):
        if lim is not None:
            keep &= (f[c] >= lim[0]) & (f[c] <= lim[1])
    if not keep.any():
        raise CaseError("no particle inside the --xlim / --ylim window")
    g = {k: (v[keep] if isinstance(v, np.ndarray) else v) for k, v in f.items()}
    return g, (flags[keep] if flags is not None else None)


def plot_snapshot(res, path, field="p", time=None, surface=True, xlim=None, ylim=None) -> Path:
    if field not in FIELDS:
        raise CaseError(f"--field {field!r}: one of {', '.join(FIELDS)}")
    plt = _plt()
    f = frame_arrays(res, frame_index(res, time))
    flags = surface_flags(res, f) if surface else None
    f, flags = _crop(f, flags, xlim, ylim)
    x0, x1 = f["x"].min(), f["x"].max()
    y0, y1 = f["y"].min(), f["y"].max()
    width = 10.0
    fig, ax = plt.subplots(figsize=(width, max(2.5, min(8.0, 0.85 * width * (y1 - y0)
                                                         / max(x1 - x0, 1e-9) + 1.2))),
                           constrained_layout=True)
    sc = _draw_frame(ax, res, f, field, flags)
    fig.colorbar(sc, ax=ax, label=FIELDS[field], fraction=0.04, pad=0.01)
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return Path(path)


def plot_forces(res, path) -> Path:
    """Force per unit length on each boundary tag that has recorded forces."""
    ser = res.series
    tags = sorted({k.removeprefix("force_pressure_x_") for k in ser.data_vars
                   if k.startswith("force_pressure_x_")})
    if not tags:
        raise CaseError(f"{res.path} records no boundary forces (probes.boundary_forces is off)")
    plt = _plt()
    t = ser["time"].values
    fig, axes = plt.subplots(len(tags), 2, figsize=(10, 1.9 * len(tags) + 0.8), sharex=True,
                             squeeze=False)
    for j, tag in enumerate(tags):
        for c, comp in enumerate("xy"):
            ax = axes[j, c]
            fp = ser[f"force_pressure_{comp}_{tag}"].values
            fv = ser[f"force_viscous_{comp}_{tag}"].values
            ax.plot(t, fp + fv, lw=1, label="total")
            ax.plot(t, fp, lw=0.8, ls="--", label="pressure")
            ax.plot(t, fv, lw=0.8, ls=":", label="viscous")
            ax.set_ylabel(f"{tag}: F{comp} [N/m]", fontsize=8)
            ax.axhline(0.0, color="k", lw=0.4)
    axes[0, 0].legend(fontsize=7, loc="best")
    for ax in axes[-1]:
        ax.set_xlabel("t [s]")
    fig.suptitle(f"{res.case.name} ({res.case.solver.scheme}): force per unit length from the "
                 "fluid on each boundary")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return Path(path)


def plot_gauge_series(res, path) -> Path:
    from .waves import plot_gauges, wave_analysis

    if res.case.wavemaker is None or not res.case.probes.gauges:
        raise CaseError(f"{res.path} has no wavemaker gauges to plot")
    plot_gauges(res, wave_analysis(res), path)
    return Path(path)


def animate(res, path, field="p", fps=10, surface=False) -> Path:
    """All frames of the field as a GIF (Pillow) or, for .mp4, through ffmpeg."""
    if field not in FIELDS:
        raise CaseError(f"--field {field!r}: one of {', '.join(FIELDS)}")
    plt = _plt()
    from matplotlib import animation

    path = Path(path)
    if path.suffix == ".mp4":
        if not animation.FFMpegWriter.isAvailable():
            raise CaseError("MP4 needs ffmpeg on the PATH; use --format gif")
        writer = animation.FFMpegWriter(fps=fps)
    else:
        writer = animation.PillowWriter(fps=fps)
    n = res.snapshots["time"].size
    frames = [frame_arrays(res, k) for k in range(n)]
    vals = np.concatenate([fr[field][fr["kind"] == FLUID] for fr in frames])
    clim = (float(np.nanmin(vals)), float(np.nanmax(vals))) if vals.size else None
    xs = np.concatenate([fr["x"] for fr in frames])
    ys = np.concatenate([fr["y"] for fr in frames])
    fig, ax = plt.subplots(figsize=(8, max(2.5, min(7.0, 8 * np.ptp(ys) / max(np.ptp(xs), 1e-9)
                                                    + 1.0))))
    with writer.saving(fig, str(path), dpi=90):
        for k, fr in enumerate(frames):
            ax.clear()
            flags = surface_flags(res, fr) if surface else None
            _draw_frame(ax, res, fr, field, flags, clim)
            ax.set_xlim(xs.min(), xs.max())
            ax.set_ylim(ys.min(), ys.max())
            if k == 0:
                sm = plt.cm.ScalarMappable(cmap="viridis", norm=plt.Normalize(*clim))
                fig.colorbar(sm, ax=ax, label=FIELDS[field])
            writer.grab_frame()
    plt.close(fig)
    return path


def plot_result(res, outdir, what, field="p", time=None, surface=True, anim=False,
                fmt="gif", fps=10, xlim=None, ylim=None) -> list[Path]:
    """The pictures `what` asks for ('all': every one the result supports)."""
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    stem = res.path.stem
    want = set(what)
    auto = "all" in want
    files = []
    if auto or "snapshot" in want:
        k = frame_index(res, time)
        t = float(res.snapshots["time"].values[k])
        files.append(plot_snapshot(res, outdir / f"{stem}_snapshot_{field}_t{t:.2f}.png", field,
                                   time, surface, xlim, ylim))
    if "gauges" in want or (auto and res.case.wavemaker is not None and res.case.probes.gauges):
        files.append(plot_gauge_series(res, outdir / f"{stem}_gauges_vs_theory.png"))
    has_forces = any(k.startswith("force_pressure_x_") for k in res.series.data_vars)
    if "forces" in want or (auto and has_forces):
        files.append(plot_forces(res, outdir / f"{stem}_forces.png"))
    if anim:
        files.append(animate(res, outdir / f"{stem}_{field}.{fmt}", field, fps))
    return files
