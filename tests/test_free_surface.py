"""Free-surface detection on shapes whose boundary particles are known: a particle of a lattice
shape is on the boundary when one of its four lattice neighbours is empty (no fluid, no wall).
The arc method must reach 99% precision and recall on each; the two integral criteria are
reported beside it (scripts/free_surface_report.py writes the table)."""

import numpy as np
import pytest

from sphsim.neighbours import Grid, bin_particles, pair_list
from sphsim.particles import BOUNDARY, FLUID, Particles
from sphsim.scene import tank_walls
from sphsim.terms.free_surface import _arcs_cover, detect

DX = 0.01
H = 1.3 * DX
RADIUS = 1.0  # arc radius in dx


def lattice(inside, x0=0.0, x1=1.0, y0=0.0, y1=1.0):
    xs = x0 + DX * (0.5 + np.arange(int(round((x1 - x0) / DX))))
    ys = y0 + DX * (0.5 + np.arange(int(round((y1 - y0) / DX))))
    X, Y = np.meshgrid(xs, ys)
    keep = inside(X, Y)
    return X[keep], Y[keep]


def shape(name):
    """(fluid x, fluid y, wall x, wall y) for each test shape."""
    walls = np.empty(0), np.empty(0)
    if name == "block_in_tank":
        fx, fy = lattice(lambda X, Y: Y < 0.3)
        w = tank_walls(1.0, 0.5, DX, ["left", "right", "bottom"])
        walls = (np.concatenate([v[0] for v in w.values()]),
                 np.concatenate([v[1] for v in w.values()]))
    elif name == "free_block":
        fx, fy = lattice(lambda X, Y: (X > 0.2) & (X < 0.6) & (Y > 0.2) & (Y < 0.5))
    elif name == "disc":
        fx, fy = lattice(lambda X, Y: (X - 0.5) ** 2 + (Y - 0.5) ** 2 < 0.2**2)
    elif name == "sloped":
        fx, fy = lattice(lambda X, Y: Y < 0.3 + 0.2 * X)
        w = tank_walls(1.0, 0.7, DX, ["left", "right", "bottom"])
        walls = (np.concatenate([v[0] for v in w.values()]),
                 np.concatenate([v[1] for v in w.values()]))
    elif name == "wavy":
        fx, fy = lattice(lambda X, Y: Y < 0.3 + 0.05 * np.sin(2 * np.pi * X / 0.5))
        w = tank_walls(1.0, 0.7, DX, ["left", "right", "bottom"])
        walls = (np.concatenate([v[0] for v in w.values()]),
                 np.concatenate([v[1] for v in w.values()]))
    elif name == "droplet":
        fx, fy = lattice(lambda X, Y: (Y < 0.2) | ((X - 0.5) ** 2 + (Y - 0.45) ** 2 < 0.05**2))
        w = tank_walls(1.0, 0.7, DX, ["left", "right", "bottom"])
        walls = (np.concatenate([v[0] for v in w.values()]),
                 np.concatenate([v[1] for v in w.values()]))
    return fx, fy, walls[0], walls[1]


def truth(fx, fy, wx, wy):
    occ = {(int(round(x / DX - 0.5)), int(round(y / DX - 0.5)))
           for x, y in zip(np.concatenate([fx, wx]), np.concatenate([fy, wy]))}
    out = np.zeros(fx.size, bool)
    for k, (x, y) in enumerate(zip(fx, fy)):
        i, j = int(round(x / DX - 0.5)), int(round(y / DX - 0.5))
        out[k] = any((i + a, j + b) not in occ for a, b in ((1, 0), (-1, 0), (0, 1), (0, -1)))
    return out


def scores(name, jitter=0.0):
    """{method: (precision, recall)}, number of true surface particles; fluid positions
    jittered by up to `jitter` dx (the truth is that of the lattice before the jitter)."""
    fx, fy, wx, wy = shape(name)
    gt_fluid = truth(fx, fy, wx, wy)
    rng = np.random.default_rng(7)
    fx = fx + jitter * DX * rng.uniform(-1, 1, fx.size)
    fy = fy + jitter * DX * rng.uniform(-1, 1, fy.size)
    x = np.concatenate([fx, wx]); y = np.concatenate([fy, wy])
    kind = np.concatenate([np.full(fx.size, FLUID), np.full(wx.size, BOUNDARY)])
    p = Particles.create(x, y, kind, np.zeros(x.size), np.full(x.size, 1000 * DX * DX),
                         np.full(x.size, 1000.0), ["all"])
    gt = np.concatenate([gt_fluid, np.zeros(wx.size, bool)])
    g = Grid.around(-0.1, 1.1, -0.1, 1.1, 2 * H)
    perm, cs, cell, _ = bin_particles(p.x, p.y, np.ones(p.n, bool), g.xmin, g.ymin, g.size,
                                      g.nx, g.ny)
    p.reorder(perm)
    gt = gt[perm]
    flags = detect(p, cell, cs, g, H, "quartic", radius=RADIUS * DX)
    out = {}
    for method, f in flags.items():
        tp = np.count_nonzero(f & gt)
        out[method] = (tp / max(np.count_nonzero(f), 1), tp / max(np.count_nonzero(gt), 1))
    return out, int(gt.sum())


SHAPES = ["block_in_tank", "free_block", "disc", "sloped", "wavy", "droplet"]


@pytest.mark.parametrize("jitter", [0.0, 0.1, 0.2])
@pytest.mark.parametrize("name", SHAPES)
def test_arc_method_precision_and_recall(name, jitter):
    sc, n_true = scores(name, jitter)
    assert n_true > 20
    precision, recall = sc["arc"]
    assert precision >= 0.99 and recall >= 0.99, (name, sc)


def test_integral_criteria_find_most_of_a_flat_surface():
    sc, _ = scores("block_in_tank")
    assert sc["divergence"][1] > 0.9 and sc["density"][1] > 0.9, sc


def test_arc_cover_helper():
    full = np.array([0.0, 2.0, 4.0]), np.array([2.5, 4.5, 6.5])
    assert _arcs_cover(full[0], full[1], 3, 1e-9)
    gap = np.array([0.0, 2.0]), np.array([1.5, 4.0])
    assert not _arcs_cover(gap[0], gap[1], 2, 1e-9)
    wrap = np.array([-1.0, 1.0, 3.0]), np.array([1.2, 3.2, 5.4])
    assert _arcs_cover(wrap[0], wrap[1], 3, 1e-9)
    assert not _arcs_cover(np.empty(0), np.empty(0), 0, 1e-9)


def test_dry_walls_are_the_walls_above_the_water_line():
    """Wall particles above the still surface that touch it take p = 0 in ISPH (a wall model
    extends rho g (y_f - y_w) < 0 into them): the tank walls' and a floating box's rows above
    the water are dry; the bottom, the submerged walls and the box's bottom (fluid only
    below it) are not."""
    from sphsim.terms.free_surface import dry_walls
    box = lambda X, Y: (X > 0.4) & (X < 0.6) & (Y > 0.2) & (Y < 0.4)  # noqa: E731
    fx, fy = lattice(lambda X, Y: (Y < 0.3) & ~box(X, Y))
    w = tank_walls(1.0, 0.5, DX, ["left", "right", "bottom"])
    bx, by = lattice(lambda X, Y: box(X, Y) & ~((X > 0.43) & (X < 0.57) & (Y > 0.23)
                                                & (Y < 0.37)))
    wx = np.concatenate([v[0] for v in w.values()] + [bx])
    wy = np.concatenate([v[1] for v in w.values()] + [by])
    x = np.concatenate([fx, wx]); y = np.concatenate([fy, wy])
    kind = np.concatenate([np.full(fx.size, FLUID), np.full(wx.size, BOUNDARY)])
    p = Particles.create(x, y, kind, np.zeros(x.size), np.full(x.size, 1000 * DX * DX),
                         np.full(x.size, 1000.0), ["all"])
    g = Grid.around(-0.1, 1.1, -0.1, 1.1, 2 * H)
    perm, cs, cell, _ = bin_particles(p.x, p.y, np.ones(p.n, bool), g.xmin, g.ymin, g.size,
                                      g.nx, g.ny)
    p.reorder(perm)
    surface = detect(p, cell, cs, g, H, "quartic", radius=RADIUS * DX)["arc"]
    out = np.zeros(p.n, np.int8)
    pr = pair_list(p.x, p.y, cell, cs, g, H, "quartic")
    dry_walls(p.x, p.y, p.kind, surface.astype(np.int8), pr.start, pr.j, 0.0, 1.0, 0.5 * DX, out)
    dry = out == 1
    walls = p.kind == BOUNDARY
    assert not np.any(dry & (p.y < 0.3)), "a wall below the water line was taken as dry"
    # the first wall row above the surface wherever it is within 2h of a surface particle:
    # the tank's sides (two layers each) and the box's two outer columns on each side
    sx, sy = p.x[surface], p.y[surface]
    reach = np.array([np.any((sx - a) ** 2 + (sy - b) ** 2 < 4 * H * H) for a, b in zip(p.x, p.y)])
    first = walls & (np.abs(p.y - 0.305) < 1e-9) & reach
    assert first.sum() == 8 and np.all(dry[first])
    # nothing far above the water (out of reach of the surface particles) is dry
    assert not np.any(dry & (p.y > 0.3 + 2 * H))
