"""Case -> particles: fluid blocks on a lattice, three layers of wall particles, solid boxes.

Wall particles sit on the lattice continued through the wall (seed §2.2: three layers of
dummy particles with the properties of the fluid). The fluid is initialised with the
hydrostatic density of its own block so a tank at rest starts near equilibrium.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .config import Case
from .motion import boundary_kinematics
from .neighbours import Grid
from .particles import BOUNDARY, FLUID, Particles
from .terms.eos import tait_density

WALL_LAYERS = 3


@dataclass
class Scene:
    particles: Particles
    grid: Grid
    motions: dict  # tag index -> motion.Kinematics, for boundaries that move
    solid_boxes: list  # (x0, x1, y0, y1) of solids fluid may not enter, tank walls included
    wavemaker: object = None  # wavemaker.PistonDesign
    damping: tuple | None = None  # layers (x0, length, r_max, direction), see damping_layers


def _lattice(x0, x1, y0, y1, dx):
    nx = int(round((x1 - x0) / dx))
    ny = int(round((y1 - y0) / dx))
    xs = x0 + dx * (0.5 + np.arange(nx))
    ys = y0 + dx * (0.5 + np.arange(ny))
    X, Y = np.meshgrid(xs, ys)
    return X.ravel(), Y.ravel()


def tank_walls(L, H, dx, walls, layers=WALL_LAYERS):
    """Wall particles of the tank [0, L] x [0, H]: {tag: (x, y)}, corners filled."""
    t = layers * dx
    y_low = -t if "bottom" in walls else 0.0
    out = {}
    if "left" in walls:
        out["left"] = _lattice(-t, 0.0, y_low, H, dx)
    if "right" in walls:
        out["right"] = _lattice(L, L + t, y_low, H, dx)
    if "bottom" in walls:
        out["bottom"] = _lattice(0.0, L, -t, 0.0, dx)
    return out


def build_tag_names(case: Case) -> list[tuple[str, bool]]:
    """(tag, is_boundary) in the order build_scene numbers them."""
    walls = [w for w in ("left", "right", "bottom") if w in case.domain.walls]
    return ([(b.name, False) for b in case.fluid] + [(w, True) for w in walls]
            + [(b.name, True) for b in case.boundaries]
            + ([("piston", True)] if case.wavemaker is not None else []))


def still_water_depth(case: Case) -> float:
    return max(b.y[1] for b in case.fluid)


def resolve_wavemaker(case: Case):
    if case.wavemaker is None:
        return None
    from .wavemaker import design
    return design(case.wavemaker, still_water_depth(case), case.solver.dx, case.g)


def resolve_damping(case: Case, wm) -> tuple | None:
    """(x0, length, r_max) of the damping layer; default length one wave length."""
    d = case.damping
    if d is None:
        return None
    L = case.domain.length
    length = d.length
    if length is None:
        if d.x0 is not None:
            length = L - d.x0
        elif wm is not None:
            length = wm.wavelength
        else:
            length = 0.25 * L
    x0 = d.x0 if d.x0 is not None else L - length
    return (x0, length, d.r_max)


def circle_layers(xc, yc, R, dx, layers):
    """Rings of radius R - (k + 1/2) dx, k < layers, each with particles spaced as close to
    dx as a whole number around it allows (the volume of each particle stays about dx^2)."""
    xs, ys = [], []
    for k in range(layers):
        r = R - (k + 0.5) * dx
        if r <= 0.25 * dx:
            if r > -0.5 * dx:
                xs.append(np.array([xc])); ys.append(np.array([yc]))
            break
        n = max(1, int(round(2 * np.pi * r / dx)))
        th = (np.arange(n) + 0.5) * 2 * np.pi / n
        xs.append(xc + r * np.cos(th)); ys.append(yc + r * np.sin(th))
    return np.concatenate(xs), np.concatenate(ys)


def damping_layers(case: Case, wm) -> tuple | None:
    """Every sponge layer as (x0, length, r_max, direction): the downstream one of
    resolve_damping (direction +1) and, when damping.ends has 'left', its mirror from x = 0
    (direction -1)."""
    d = resolve_damping(case, wm)
    if d is None:
        return None
    x0, length, r_max = d
    layers = []
    if "right" in case.damping.ends:
        layers.append((x0, length, r_max, 1.0))
    if "left" in case.damping.ends:
        layers.append((case.domain.length - x0, length, r_max, -1.0))
    return tuple(layers) or None


def build_scene(case: Case) -> Scene:
    dx = case.solver.dx
    L, H = case.domain.length, case.domain.height
    rho0 = case.physics.rho0
    B = rho0 * case.c0**2 / case.physics.gamma
    gy = case.physics.gravity[1]
    xs, ys, kinds, tags, rhos = [], [], [], [], []
    tag_names: list[str] = []
    motions = {}

    boxes = [(b.x[0], b.x[1], b.y[0], b.y[1]) for b in case.boundaries
             if b.shape == "rectangle"]
    circles = [(0.5 * (b.x[0] + b.x[1]), 0.5 * (b.y[0] + b.y[1]), 0.5 * (b.x[1] - b.x[0]))
               for b in case.boundaries if b.shape == "circle"]
    wm = resolve_wavemaker(case)
    for b in case.fluid:
        x, y = _lattice(b.x[0], b.x[1], b.y[0], b.y[1], dx)
        keep = np.ones(x.size, bool) if wm is None else x > wm.x
        tol = 0.5 * dx - 1e-9 * dx
        for (a0, a1, c0, c1) in boxes:
            keep &= ~((x > a0 - tol) & (x < a1 + tol) & (y > c0 - tol) & (y < c1 + tol))
        for (xc, yc, R) in circles:  # lattice points outside R: gaps of dx / 2 to 3 dx / 2
            keep &= np.hypot(x - xc, y - yc) >= R  # to the first ring, dx on average
        x, y = x[keep], y[keep]
        tag_names.append(b.name)
        depth = np.maximum(b.y[1] - y, 0.0)
        xs.append(x); ys.append(y); kinds.append(np.full(x.size, FLUID))
        tags.append(np.full(x.size, len(tag_names) - 1))
        rhos.append(tait_density(rho0 * (-gy) * depth, rho0, B, case.physics.gamma))

    walls = tank_walls(L, H, dx, case.domain.walls)
    for name in ("left", "right", "bottom"):
        if name not in walls:
            continue
        x, y = walls[name]
        tag_names.append(name)
        xs.append(x); ys.append(y); kinds.append(np.full(x.size, BOUNDARY))
        tags.append(np.full(x.size, len(tag_names) - 1)); rhos.append(np.full(x.size, rho0))

    for b in case.boundaries:
        if b.shape == "circle":
            x, y = circle_layers(0.5 * (b.x[0] + b.x[1]), 0.5 * (b.y[0] + b.y[1]),
                                 0.5 * (b.x[1] - b.x[0]), dx, b.layers)
        else:
            x, y = _lattice(b.x[0], b.x[1], b.y[0], b.y[1], dx)
            d = np.minimum.reduce([x - b.x[0], b.x[1] - x, y - b.y[0], b.y[1] - y])
            keep = d < b.layers * dx
            x, y = x[keep], y[keep]
        tag_names.append(b.name)
        if b.motion.type != "fixed":
            motions[len(tag_names) - 1] = boundary_kinematics(b)
        xs.append(x); ys.append(y); kinds.append(np.full(x.size, BOUNDARY))
        tags.append(np.full(x.size, len(tag_names) - 1)); rhos.append(np.full(x.size, rho0))

    if wm is not None:
        x, y = _lattice(wm.x - WALL_LAYERS * dx, wm.x, 0.0, H, dx)
        tag_names.append("piston")
        motions[len(tag_names) - 1] = wm.kinematics()
        xs.append(x); ys.append(y); kinds.append(np.full(x.size, BOUNDARY))
        tags.append(np.full(x.size, len(tag_names) - 1)); rhos.append(np.full(x.size, rho0))

    x = np.concatenate(xs); y = np.concatenate(ys)
    kind = np.concatenate(kinds); tag = np.concatenate(tags)
    m = np.full(x.size, rho0 * dx * dx)
    parts = Particles.create(x, y, kind, tag, m, np.concatenate(rhos), tag_names)

    h = case.h
    margin = WALL_LAYERS * dx + 2 * h
    grid = Grid.around(-margin, L + margin, -margin, H + 2 * h, 2.0 * h)
    solids = []
    if "left" in case.domain.walls:
        solids.append((-np.inf, 0.0, -np.inf, np.inf))
    if "right" in case.domain.walls:
        solids.append((L, np.inf, -np.inf, np.inf))
    if "bottom" in case.domain.walls:
        solids.append((-np.inf, np.inf, -np.inf, 0.0))
    solids += [(b.x[0], b.x[1], b.y[0], b.y[1]) for b in case.boundaries
               if b.motion.type == "fixed" and b.shape == "rectangle"]
    return Scene(parts, grid, motions, solids, wm, damping_layers(case, wm))
