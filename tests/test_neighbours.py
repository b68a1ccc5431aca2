"""Cell-linked list: neighbour lists equal a brute-force search; sorting is a permutation."""

import numpy as np
import pytest

from sphsim.neighbours import Grid, bin_particles, neighbour_lists


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_neighbour_lists_match_brute_force(seed):
    rng = np.random.default_rng(seed)
    n = 1500
    radius = 0.05
    x = rng.uniform(0, 1, n)
    y = rng.uniform(0, 0.6, n)
    x[:20] = x[20]  # coincident and clustered particles
    g = Grid.around(0, 1, 0, 0.6, radius)
    perm, cs, cell, outside = bin_particles(x, y, np.ones(n, bool), g.xmin, g.ymin, g.size,
                                            g.nx, g.ny)
    assert sorted(perm) == list(range(n))
    assert not outside.any()
    xs, ys = x[perm], y[perm]
    assert np.all(np.diff(cell) >= 0)
    off, idx = neighbour_lists(xs, ys, cell, cs, g.nx, g.ncell, radius)
    d2 = (xs[:, None] - xs[None, :]) ** 2 + (ys[:, None] - ys[None, :]) ** 2
    for i in range(n):
        brute = set(np.flatnonzero(d2[i] < radius**2))
        assert set(idx[off[i]:off[i + 1]]) == brute


def test_particles_leaving_grid_go_to_overflow():
    x = np.array([0.5, 5.0, -3.0, 0.2])
    y = np.array([0.5, 0.5, 0.5, 0.2])
    g = Grid.around(0, 1, 0, 1, 0.1)
    perm, cs, cell, outside = bin_particles(x, y, np.ones(4, bool), g.xmin, g.ymin, g.size,
                                            g.nx, g.ny)
    out_ids = set(perm[outside == 1])
    assert out_ids == {1, 2}
    assert np.all(cell[outside == 1] == g.ncell)
