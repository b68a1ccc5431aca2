"""Where a sway run's force departs from potential flow: the pressure on the body and the free
surface beside it, split into the parts in phase with the displacement (added mass) and with
the velocity (damping), each set beside the deep-water potential flow of the same section
(sphsim/potential.py, `field_potential`), or for a rectangle the potential flow at the tank's
own depth (sphsim/finite_depth.py, `rectangle_sway_field`; the default for rectangles, `--deep`
for the deep-water one).

    python scripts/sway_near_field.py RESULT.nc [--out PREFIX] [--deep] [--map]

The run needs snapshots at least 8 per period (`--set output.snapshot_interval=...`). Over the
postprocess window (sphsim/post/coefficients.py) each wetted body particle of the outer layer
(dx / 2 inside the outline, where the pressure solve or the wall model sets the wall
pressure) has its pressure fitted as p0 + ps sin(omega t) + pc cos(omega t), the body moving
as A sin(omega t); potential flow gives ps, pc = rho A omega^2 (Re phi, -Im phi) at the
outline. The surface is the top fluid particle of each dx-wide column plus dx / 2 (columns
the body's walls sweep left out), fitted the same way, against eta = (omega^2 / g) A (Re phi,
-Im phi) at y = 0. From the wall pressures alone, a' = -sum ps n_x ds / (rho A omega^2 A0),
to set beside the postprocess value (the pair-sum force). Writes PREFIX.csv (every point),
PREFIX.md (summary) and PREFIX.png.

With --map the dynamic pressure p - rho g (level - y) of the fluid particles is binned in cells
of 2 dx over the body's neighbourhood (2 B each side, down to the bed or 2 B), fitted the same
way in each cell and set beside the potential flow at the cell's centre: PREFIX_map.png and
PREFIX_map.csv, and a table of the mean errors by region in units of the largest in-phase
reference value on the map: where in the water the run's added-mass pressure departs.

A run made with `--set probes.load_bands=true` (the body's load in bands of dx by height, every
row) or `--set output.wall_loads=true` (each body particle's load with every snapshot) also
gets its force taken apart along the hull, the bands' or particles' loads fitted at the times
they belong to, beside potential flow's side pressure over the same heights (PREFIX_hull.csv
and a table). The bands are the better measure: a fit of 16 snapshots a period reads a' up to
0.008 off the fit of every step (the step-to-step jitter of the force, aliased). Rectangles
only."""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from sphsim import potential as pt  # noqa: E402
from sphsim.finite_depth import rectangle_sway_field  # noqa: E402
from sphsim.post.coefficients import sway_analysis  # noqa: E402
from sphsim.post.result import open_result  # noqa: E402
from sphsim.post.waves import harmonic_fit  # noqa: E402


def fit(t, omega, values):
    """First-harmonic parts (sin, cos) of each column of values, the project's harmonic fit."""
    _, cos, sin, _ = harmonic_fit(t, values, omega, 1)
    return sin[0], cos[0]


def reference_field(r, depth, deep, g):
    """phi(x, y) of the reference the run is held to, and its a', b', and a label."""
    beam, draft, w = r["beam"], r["draft"], r["omega"]
    ref = pt.solve(pt.section(r["section"], beam, draft), w, g)
    out = {"area": ref["a22"] / ref["a22_prime"]}
    if deep or r["section"] == "circle" or not depth > draft:
        out.update(phi=lambda x, y: pt.field_potential(ref, x, y, g), a=ref["a22_prime"],
                   b=ref["b22_prime"], wave=ref["wave_ratio"], label="deep-water potential flow")
        return out
    from sphsim.finite_depth import rectangle_sway
    fd = rectangle_sway(beam, draft, depth, w, g)
    phi = lambda x, y: rectangle_sway_field(beam, draft, depth, w, x, y, g)  # noqa: E731
    far = 0.5 * beam + 3 * 2 * math.pi / fd["kh"] * depth  # three wave lengths out
    out.update(phi=phi, a=fd["a22_prime"], b=fd["b22_prime"],
               wave=float(abs(w * w / g * phi(np.array([far]), 0.0)[0])),
               label=f"potential flow at the tank's depth, {depth:.3g} m")
    return out


def analyse(path, deep=False, cell_map=False, map_reach=None):
    res = open_result(path)
    sway = sway_analysis(res)
    if not sway:
        raise SystemExit(f"{path}: no body in sinusoidal sway with a recorded force")
    r = sway[0]
    case = res.case
    w, A = r["omega"], r["amplitude"]
    g, rho, dx = case.g, case.physics.rho0, case.solver.dx
    body = next(b for b in case.boundaries if b.name == r["body"])
    level = max(b.y[1] for b in case.fluid)
    beam, draft = r["beam"], r["draft"]
    xc = 0.5 * (body.x[0] + body.x[1])
    t = res.snapshots["time"].values
    w0, w1 = r["window"]
    fr = np.where((t >= w0) & (t <= w1))[0]
    per_period = len(fr) / max((w1 - w0) * w / (2 * math.pi), 1e-9)
    if per_period < 8:
        raise SystemExit(f"{path}: {per_period:.1f} snapshots per period in the window "
                         f"{w0:.2f}-{w1:.2f} s; rerun with output.snapshot_interval <= "
                         f"{2 * math.pi / w / 10:.3g} s")
    tags = res.snapshots.attrs["tags"].split(",")
    tag = res.snapshots["tag"].values
    ib = np.where(tag == tags.index(body.name))[0]
    iw = np.where(np.isin(tag, [tags.index(f.name) for f in case.fluid]))[0]
    X = res.snapshots["x"].values[fr].astype(float)
    Y = res.snapshots["y"].values[fr].astype(float)
    P = res.snapshots["p"].values[fr].astype(float)
    tt = t[fr]
    # body-centred rest positions (the body only translates in x)
    disp = A * np.sin(w * tt)
    bx = X[:, ib] - disp[:, None] - xc
    by = Y[:, ib] - level
    bx, by = bx.mean(axis=0), by.mean(axis=0)
    if body.shape == "circle":
        R = 0.5 * beam
        rad = np.hypot(bx, by)
        inside = R - rad
        nrm = np.c_[bx, by] / np.maximum(rad, 1e-12)[:, None]
        on = np.c_[bx, by] / np.maximum(rad, 1e-12)[:, None] * R
    else:
        d_side = 0.5 * beam - np.abs(bx)
        d_bot = by + draft
        inside = np.minimum(d_side, d_bot)
        side = d_side < d_bot
        nrm = np.where(side[:, None], np.c_[np.sign(bx), 0 * bx], np.c_[0 * bx, -np.ones_like(bx)])
        on = np.where(side[:, None], np.c_[np.sign(bx) * 0.5 * beam, by], np.c_[bx, -draft + 0 * bx])
    outer = (np.abs(inside - 0.5 * dx) < 0.25 * dx) & (by < 0)
    depth = level - min(b.y[0] for b in case.fluid)
    ref = reference_field(r, depth, deep, g)
    area = ref["area"]
    phi_w = ref["phi"](on[outer, 0] + 1e-3 * nrm[outer, 0], on[outer, 1] + 1e-3 * nrm[outer, 1])
    ps, pc = fit(tt, w, P[:, ib[outer]])
    scale = rho * A * w * w
    wet = 2 * draft + beam if body.shape != "circle" else math.pi * 0.5 * beam
    ds = wet / outer.sum()
    nx = nrm[outer, 0]
    wall = {"s": on[outer], "n_x": nx, "sph": (ps / scale, pc / scale),
            "pot": (phi_w.real, -phi_w.imag),
            "a_wall": float(-(nx * ps).sum() * ds / (scale * area)),
            "a_pot_wall": float(-(nx * phi_w.real).sum() * ds / area)}
    # surface columns beside the body, out to the damping layers or 1.5 wave lengths
    L = 2 * math.pi * g / w**2
    reach = min(1.5 * L, xc - 0.5 * beam - 2 * dx)
    edges = np.r_[xc - 0.5 * beam - np.arange(int(reach / dx), -1, -1) * dx,
                  xc + 0.5 * beam + np.arange(0, int(reach / dx) + 1) * dx]
    cols = 0.5 * (edges[1:] + edges[:-1])
    keep = np.abs(cols - xc) > 0.5 * beam + A + 0.5 * dx  # columns the body never sweeps
    eta = np.full((len(fr), len(cols)), -np.inf)
    for k in range(len(fr)):
        x, y = X[k, iw], Y[k, iw]
        j = np.digitize(x, edges) - 1
        ok = (j >= 0) & (j < len(cols))
        np.maximum.at(eta[k], j[ok], y[ok])
    eta = eta + 0.5 * dx - level
    keep &= np.all(np.isfinite(eta), axis=0)
    es, ec = fit(tt, w, eta[:, keep])
    xs = cols[keep] - xc
    phi_s = ref["phi"](xs, 0.0)
    surf = {"x": xs, "sph": (es / A, ec / A), "pot": (w * w / g * phi_s.real,
                                                      -w * w / g * phi_s.imag)}
    far = (np.abs(xs) > 0.5 * beam + 0.5 * L) & (np.abs(xs) < 0.5 * beam + L)
    wave = {"sph": float(np.hypot(es[far], ec[far]).mean() / A) if far.any() else float("nan"),
            "pot": ref["wave"]}
    hull = None
    bands = sorted((c for c in res.series.data_vars if c.startswith(f"load_x_{body.name}_band_")),
                   key=lambda c: int(c.rsplit("_", 1)[1]))
    if bands and body.shape != "circle":
        ser = res.series
        ft = ser["force_time"].values if "force_time" in ser else ser["time"].values
        rows = (ft >= w0) & (ft <= w1)
        FX = np.stack([ser[c].values[rows] for c in bands], axis=1)
        hull = hull_loads(ft[rows], FX, None, beam, draft, dx, A, w, rho, area, ref["phi"], True)
        hull["source"] = f"probes.load_bands, {rows.sum()} rows"
    elif "wall_force_x" in res.snapshots and body.shape != "circle":
        ft = res.snapshots["force_time"].values[fr].astype(float)
        FX = res.snapshots["wall_force_x"].values[fr][:, ib].astype(float)
        hull = hull_loads(ft, FX, by, beam, draft, dx, A, w, rho, area, ref["phi"])
        hull["source"] = f"output.wall_loads, {len(fr)} snapshots"
    field = None
    if cell_map:
        field = pressure_map(X, Y, P, tt, iw, xc, level, depth, beam, draft, A, w, rho, g, dx,
                             ref["phi"], map_reach)
    return r, ref, wall, surf, wave, per_period, field, hull


def hull_loads(ft, FX, by, beam, draft, dx, A, w, rho, area, phi, banded=False):
    """Where on the hull the force's added-mass (in phase with x) and damping parts come
    from, in a' and b' units, in bands of dx by height, beside potential flow's
    -2 Re phi (B / 2, y) dy / A0 (and -2 omega Im phi ...) over each band (both sides; the keel
    carries no x load in potential flow). FX: the body particles' loads at the times ft they
    belong to (output.wall_loads snapshots, by their heights `by`), fitted per particle and
    summed by band; or with `banded`, the recorded bands themselves (probes.load_bands, every
    row, band 0 at the top), fitted each. Rectangles only."""
    fs, fc = fit(ft, w, FX)
    edges = np.arange(0.0, -draft - 1e-9, -dx)[::-1]  # the body's particles lie inside it
    nb = edges.size - 1
    if banded:
        fs, fc = fs[::-1][-nb:], fc[::-1][-nb:]
        if fs.size < nb:
            fs, fc = np.r_[np.zeros(nb - fs.size), fs], np.r_[np.zeros(nb - fc.size), fc]
    else:
        band = (np.digitize(by, edges) - 1).clip(0, nb - 1)
        fs, fc = np.bincount(band, fs, nb), np.bincount(band, fc, nb)
    sa = fs / (rho * A * w * w * area)
    sb = -fc / (rho * A * w * area) * math.sqrt(beam / 19.62)
    mid = 0.5 * (edges[1:] + edges[:-1])
    n = 20  # points a band for the reference's integral
    ra = np.zeros(nb)
    rb = np.zeros(nb)
    for k in range(nb):
        lo, hi = max(edges[k], -draft), min(edges[k + 1], 0.0)
        if hi <= lo:
            continue
        yy = lo + (np.arange(n) + 0.5) / n * (hi - lo)
        ph = phi(np.full(n, 0.5 * beam + 1e-6), yy)
        ra[k] = -2 * ph.real.sum() * (hi - lo) / n / area
        rb[k] = -2 * w * ph.imag.sum() * (hi - lo) / n / area * math.sqrt(beam / 19.62)
    return {"y": mid, "sph": (sa, sb), "pot": (ra, rb), "total": (sa.sum(), sb.sum()), "dx": dx}


def hull_summary(hull, draft, dx):
    y = hull["y"]
    bands = (("top 2 dx (contact line)", y > -2 * dx),
             ("2 dx to T / 2", (y <= -2 * dx) & (y > -0.5 * draft)),
             ("T / 2 to T - 2 dx", (y <= -0.5 * draft) & (y > -draft + 2 * dx)),
             ("last 2 dx above the keel, with the keel's layers", y <= -draft + 2 * dx))
    out = [f"Hull loads ({hull['source']}; the body's x loads by height in bands of dx, both "
           f"sides): a' and b' by part of the hull, against "
           f"potential flow's pressure on the side over the same heights. Sum over the hull: "
           f"a' {hull['total'][0]:.4f}, b' {hull['total'][1]:.4f}.", "",
           "| part of the hull | a' run | a' potential | b' run | b' potential |",
           "|---|---|---|---|---|"]
    for lab, sel in bands:
        out.append(f"| {lab} | {hull['sph'][0][sel].sum():+.4f} | {hull['pot'][0][sel].sum():+.4f}"
                   f" | {hull['sph'][1][sel].sum():+.4f} | {hull['pot'][1][sel].sum():+.4f} |")
    return out


def pressure_map(X, Y, P, tt, iw, xc, level, depth, beam, draft, A, w, rho, g, dx, phi,
                 reach=None):
    """The fluid's dynamic pressure in cells of 2 dx near the body, fitted per cell to its
    first harmonic, beside the reference's; cells the body's walls or the surface leave empty
    in any frame are left out. Parts in units of rho A omega^2 (metres), as on the walls."""
    c = 2 * dx
    reach = reach or 2.5 * beam
    x0, x1 = -reach, reach
    y0 = max(-depth, -reach)
    nx, ny = int(round((x1 - x0) / c)), int(round(-y0 / c))
    n = nx * ny
    sums = np.zeros((len(tt), n))
    counts = np.zeros((len(tt), n))
    for k in range(len(tt)):
        x, y = X[k, iw] - xc, Y[k, iw] - level
        pd = P[k, iw] - rho * g * np.maximum(-y, 0.0)
        i, j = np.floor((x - x0) / c).astype(int), np.floor((y - y0) / c).astype(int)
        ok = (i >= 0) & (i < nx) & (j >= 0) & (j < ny)
        idx = j[ok] * nx + i[ok]
        sums[k] = np.bincount(idx, pd[ok], n)
        counts[k] = np.bincount(idx, None, n)
    cx = x0 + (np.arange(nx) + 0.5) * c
    cy = y0 + (np.arange(ny) + 0.5) * c
    CX, CY = np.meshgrid(cx, cy)
    CX, CY = CX.ravel(), CY.ravel()
    clear = (np.abs(CX) >= 0.5 * beam + A + c) | (CY <= -draft - c)
    full = np.all(counts > 0, axis=0) & clear & (CY < -c)
    mean = sums[:, full] / counts[:, full]
    ps, pc = fit(tt, w, mean)
    ph = phi(CX[full], CY[full])
    scale = rho * A * w * w
    return {"x": CX[full], "y": CY[full], "sph": (ps / scale, pc / scale),
            "pot": (ph.real, -ph.imag), "cell": c, "extent": (x0, x1, y0)}


def map_summary(field, r):
    """Mean in-phase and quadrature errors by region, in units of the largest in-phase
    reference value on the map."""
    B, T = r["beam"], r["draft"]
    x, y = np.abs(field["x"]), field["y"]
    sgn = np.sign(field["x"])  # the sway pressure is odd in x: fold the left side onto the right
    scale = np.abs(field["pot"][0]).max()
    regions = (("beside the body, within B / 4 of its side", (x < 0.75 * B) & (x >= 0.5 * B)),
               ("under the keel, within B / 4", (x < 0.5 * B) & (y > -T - 0.25 * B)),
               ("under the keel, deeper", (x < 0.5 * B) & (y <= -T - 0.25 * B)),
               ("B / 4 to B from the side, above the keel", (x >= 0.75 * B) & (x < 1.5 * B)
                & (y > -T)),
               ("B / 4 to B from the side, below the keel", (x >= 0.75 * B) & (x < 1.5 * B)
                & (y <= -T)),
               ("farther", x >= 1.5 * B))
    out = [f"Dynamic pressure map (cells of {field['cell']:g} m, {x.size} cells): run minus "
           f"reference (times the sign of x, the left side folded onto the right), mean over each region, in units of the largest in-phase reference value "
           f"on the map ({scale:.4f} m).", "",
           "| region | cells | in phase with x | in phase with x' |", "|---|---|---|---|"]
    for lab, sel in regions:
        if sel.any():
            di = (sgn * (field["sph"][0] - field["pot"][0]))[sel].mean() / scale
            dq = (sgn * (field["sph"][1] - field["pot"][1]))[sel].mean() / scale
            out.append(f"| {lab} | {sel.sum()} | {di:+.3f} | {dq:+.3f} |")
    return out


def _on_grid(v, x, y, x0, y0, c, nx, ny):
    out = np.full((ny, nx), np.nan)
    out[np.floor((y - y0) / c).astype(int), np.floor((x - x0) / c).astype(int)] = v
    return out


def write_map(field, prefix, title):
    rows = ["x,y,sph_in_phase,sph_quadrature,potential_in_phase,potential_quadrature"]
    for i in range(field["x"].size):
        rows.append(f"{field['x'][i]:.4f},{field['y'][i]:.4f},{field['sph'][0][i]:.5f},"
                    f"{field['sph'][1][i]:.5f},{field['pot'][0][i]:.5f},{field['pot'][1][i]:.5f}")
    Path(prefix + "_map.csv").write_text("\n".join(rows) + "\n")
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    x, y, c = field["x"], field["y"], field["cell"]
    x0, x1, y0 = field["extent"]
    nx, ny = int(round((x1 - x0) / c)), int(round(-y0 / c))
    grid = lambda v: _on_grid(v, x, y, x0, y0, c, nx, ny)  # noqa: E731
    fig, ax = plt.subplots(3, 1, figsize=(9, 1.2 + 2.6 * (-y0) / (x1 - x0) * 3 * 3), sharex=True)
    scale = np.abs(field["pot"][0]).max()
    panels = ((field["pot"][0], "reference, in phase with x", 1.0),
              (field["sph"][0] - field["pot"][0], "run - reference, in phase with x", 0.2),
              (field["sph"][1] - field["pot"][1], "run - reference, in phase with x'", 0.2))
    for a, (val, lab, f) in zip(ax, panels):
        im = a.imshow(grid(val), origin="lower", extent=(x0, x1, y0, 0.0), cmap="RdBu_r",
                      vmin=-f * scale, vmax=f * scale, interpolation="nearest")
        fig.colorbar(im, ax=a, shrink=0.9)
        a.set_title(lab + ", p / (rho A omega^2) [m]"
                    + ("" if f == 1 else f" (colour range {f:g} of the top panel's)"), fontsize=9)
        a.set_ylabel("y [m]")
    ax[-1].set_xlabel("x from the body's centre [m]")
    fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(prefix + "_map.png", dpi=110)


def write(path, prefix, note=None, deep=False, cell_map=False, map_reach=None):
    r, ref, wall, surf, wave, per_period, field, hull = analyse(path, deep, cell_map, map_reach)
    rows = ["where,x,y,n_x,sph_in_phase,sph_quadrature,potential_in_phase,potential_quadrature"]
    for i in range(len(wall["n_x"])):
        rows.append(f"wall,{wall['s'][i, 0]:.4f},{wall['s'][i, 1]:.4f},{wall['n_x'][i]:.3f},"
                    f"{wall['sph'][0][i]:.5f},{wall['sph'][1][i]:.5f},{wall['pot'][0][i]:.5f},"
                    f"{wall['pot'][1][i]:.5f}")
    for i in range(len(surf["x"])):
        rows.append(f"surface,{surf['x'][i]:.4f},0,0,{surf['sph'][0][i]:.5f},"
                    f"{surf['sph'][1][i]:.5f},{surf['pot'][0][i]:.5f},{surf['pot'][1][i]:.5f}")
    Path(prefix + ".csv").write_text("\n".join(rows) + "\n")
    side = np.abs(wall["n_x"]) > 0.5
    ratio_s = np.median(wall["sph"][0][side] / wall["pot"][0][side])
    ratio_c = np.median(wall["sph"][1][side] / wall["pot"][1][side])
    md = [f"# Near field of `{path}`", "",
          f"Made by `python scripts/sway_near_field.py {Path(path).name} --out {Path(prefix).name}"
          f"{' --deep' if deep else ''}{' --map' if cell_map else ''}"
          f"{f' --map-reach {map_reach:g}' if map_reach else ''}`. "
          f"omega' = {r['omega_prime']:.3f}, A = {r['amplitude']:.4g} m, window "
          f"{r['window'][0]:.2f}-{r['window'][1]:.2f} s, {per_period:.0f} snapshots per period.", "",
          f"Reference: {ref['label']}.", "",
          "| quantity | run | potential flow |", "|---|---|---|",
          f"| a' from the force (postprocess) | {r['a_prime']:.3f} | {ref['a']:.3f} |",
          f"| a' from the outer wall particles' pressure | {wall['a_wall']:.3f} | "
          f"{wall['a_pot_wall']:.3f} (same points) |",
          f"| b' from the force (postprocess) | {r['b_prime']:.3f} | {ref['b']:.3f} |",
          f"| side pressure, in phase with x, run / potential (median) | {ratio_s:.2f} | 1 |",
          f"| side pressure, in phase with x', run / potential (median) | {ratio_c:.2f} | 1 |",
          f"| radiated wave, 0.5-1 L from the body, per unit A | {wave['sph']:.3f} | "
          f"{wave['pot']:.3f} |", ""] + ([note, ""] if note else [])
    if hull is not None:
        md += hull_summary(hull, r["draft"], hull["dx"]) + [""]
        rows = ["y,a_run,a_potential,b_run,b_potential"]
        for k in range(hull["y"].size):
            rows.append(f"{hull['y'][k]:.5f},{hull['sph'][0][k]:.6f},{hull['pot'][0][k]:.6f},"
                        f"{hull['sph'][1][k]:.6f},{hull['pot'][1][k]:.6f}")
        Path(prefix + "_hull.csv").write_text("\n".join(rows) + "\n")
    if field is not None:
        md += map_summary(field, r) + [""]
        write_map(field, prefix, f"{Path(path).name}: dynamic pressure near the body, against "
                                 f"the {ref['label']}")
    Path(prefix + ".md").write_text("\n".join(md))
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(1, 2, figsize=(11, 4))
    o = np.argsort(wall["s"][side, 1])
    for k, (lab, st) in enumerate((("in phase with x", "o"), ("in phase with x'", "s"))):
        for sgn, sel in ((1, wall["n_x"][side] > 0), (-1, wall["n_x"][side] < 0)):
            yy = wall["s"][side, 1][sel]
            ax[0].plot(sgn * wall["sph"][k][side][sel], yy, st, ms=4, color=f"C{k}",
                       label=f"run, {lab}" if sgn > 0 else None)
        ax[0].plot(wall["pot"][k][side][o] * np.sign(wall["n_x"][side][o]),
                   wall["s"][side, 1][o], "-", color=f"C{k}", label=f"potential, {lab}")
    ax[0].set_xlabel("p n_x / (rho A omega^2) [m]")
    ax[0].set_ylabel("y below the still level [m]")
    ax[0].set_title("pressure on the body's sides")
    ax[0].legend(fontsize=7)
    for k, lab in enumerate(("in phase with x", "in phase with x'")):
        ax[1].plot(surf["x"], surf["sph"][k], ".", ms=3, color=f"C{k}", label=f"run, {lab}")
        ax[1].plot(surf["x"], surf["pot"][k], "-", color=f"C{k}", label=f"potential, {lab}")
    ax[1].set_xlabel("x from the body's centre [m]")
    ax[1].set_ylabel("eta / A")
    ax[1].set_title("free surface")
    ax[1].legend(fontsize=7)
    fig.suptitle(f"{Path(path).name}: omega' = {r['omega_prime']:.2f}, a' {r['a_prime']:.3f} "
                 f"(potential {ref['a']:.3f})")
    fig.tight_layout()
    fig.savefig(prefix + ".png", dpi=120)
    print("\n".join(md))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("result")
    ap.add_argument("--out", default=None, help="output prefix (default: RESULT without .nc "
                    "plus _near_field)")
    ap.add_argument("--note", default=None, help="a line for the summary (how the run was made)")
    ap.add_argument("--deep", action="store_true", help="hold a rectangle to the deep-water "
                    "potential flow instead of the one at the tank's depth")
    ap.add_argument("--map", action="store_true", help="also map the dynamic pressure's error "
                    "over the water near the body (PREFIX_map.png, PREFIX_map.csv)")
    ap.add_argument("--map-reach", type=float, default=None, help="half-width and depth of "
                    "the map [m] (default 2.5 B); implies --map")
    a = ap.parse_args()
    prefix = a.out or str(Path(a.result).with_suffix("")) + "_near_field"
    write(a.result, prefix, a.note, a.deep, a.map or a.map_reach is not None, a.map_reach)


if __name__ == "__main__":
    main()
