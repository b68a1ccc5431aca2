"""Cell-linked list: neighbour lists equal a brute-force search; sorting is a permutation."""

import numpy as np
import pytest

from sphsim.kernels import dwdr_quartic, w_quartic
from sphsim.neighbours import (Grid, PairBuffer, bin_particles, candidate_pairs, pair_list,
                               pairs_within)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_pair_list_matches_brute_force(seed):
    """The pairs within 2h are those of a brute-force search (i itself and the particles in
    the overflow bucket left out), with the kernel values of each pair."""
    rng = np.random.default_rng(seed)
    n = 1500
    h = 0.025
    x = rng.uniform(0, 1, n)
    y = rng.uniform(0, 0.6, n)
    x[:20] = x[20]  # coincident and clustered particles
    y[:20] = y[20]
    x[-5:] = 7.0  # off the grid: overflow bucket
    g = Grid.around(0, 1, 0, 0.6, 2 * h)
    perm, cs, cell, outside = bin_particles(x, y, np.ones(n, bool), g.xmin, g.ymin, g.size,
                                            g.nx, g.ny)
    assert sorted(perm) == list(range(n))
    assert outside.sum() == 5
    xs, ys = x[perm], y[perm]
    assert np.all(np.diff(cell) >= 0)
    pr = pair_list(xs, ys, cell, cs, g, h, "quartic")
    d2 = (xs[:, None] - xs[None, :]) ** 2 + (ys[:, None] - ys[None, :]) ** 2
    ok = outside == 0
    for i in range(n):
        got = pr.j[pr.start[i]:pr.start[i + 1]]
        if not ok[i]:
            assert got.size == 0
            continue
        brute = np.flatnonzero((d2[i] < 4 * h * h) & ok)
        assert set(got) == set(brute) - {i}
        assert got.size == len(set(got))
        r = np.sqrt(d2[i, got])
        np.testing.assert_allclose(pr.w[pr.start[i]:pr.start[i + 1]],
                                   [w_quartic(v, h) for v in r], rtol=1e-12, atol=0)
        f = np.array([dwdr_quartic(v, h) / v if v > 0 else 0.0 for v in r])
        np.testing.assert_allclose(pr.f[pr.start[i]:pr.start[i + 1]], f, rtol=1e-12, atol=0)
    assert np.any(pr.f == 0.0), "the coincident particles should have a pair with f = 0"


def test_pair_list_into_a_reused_buffer():
    """Lists built one after another into one PairBuffer equal lists built afresh, also when
    the second needs more room (a dense cluster: 400 particles in one cell, many more
    candidates than a lattice gives) and when the third needs less."""
    rng = np.random.default_rng(4)
    h = 0.025
    g = Grid.around(0, 1, 0, 0.6, 2 * h)
    buf = PairBuffer()
    for n, cluster in ((800, 0), (1500, 400), (600, 0)):
        x = rng.uniform(0, 1, n)
        y = rng.uniform(0, 0.6, n)
        x[:cluster] = 0.5 + rng.uniform(0, 0.2 * h, cluster)
        y[:cluster] = 0.3 + rng.uniform(0, 0.2 * h, cluster)
        perm, cs, cell, _ = bin_particles(x, y, np.ones(n, bool), g.xmin, g.ymin, g.size,
                                          g.nx, g.ny)
        xs, ys = x[perm], y[perm]
        fresh = pair_list(xs, ys, cell, cs, g, h, "wendland")
        into = pair_list(xs, ys, cell, cs, g, h, "wendland", buf)
        for a, b in zip(fresh, into):
            np.testing.assert_array_equal(a, b)
        assert into.j.base is buf.j and into.start is buf.start
        if cluster:
            assert np.diff(into.start).max() >= cluster - 1


def _binned_at_random(rng, n, h):
    """n particles uniform over 1 x 0.6 m, sorted by the cells of size 2h: x, y, cell,
    cell_start, grid."""
    x = rng.uniform(0, 1, n)
    y = rng.uniform(0, 0.6, n)
    g = Grid.around(0, 1, 0, 0.6, 2 * h)
    perm, cs, cell, _ = bin_particles(x, y, np.ones(n, bool), g.xmin, g.ymin, g.size,
                                      g.nx, g.ny)
    return x[perm], y[perm], cell, cs, g


@pytest.mark.parametrize("kernel", ["quartic", "wendland"])
def test_pairs_within_candidates_equal_pair_list_after_small_moves(kernel):
    """The pairs taken from a candidate list with a skin, after every particle has moved by at
    most half the skin (as ISPH's shifting moves them), are pair_list's at the moved positions
    with the same cells: the same pairs in the same order with bit-identical kernel values; at
    the positions of the candidates themselves too. Moves past the skin lose pairs, so the
    comparison can fail."""
    rng = np.random.default_rng(7)
    n, h, dx = 2000, 0.013, 0.01
    xs, ys, cell, cs, g = _binned_at_random(rng, n, h)
    skin = 0.2 * dx
    cand = candidate_pairs(xs, ys, cell, cs, g, h, skin, kernel, PairBuffer())[0]
    for a, b in zip(pair_list(xs, ys, cell, cs, g, h, kernel), pairs_within(xs, ys, cand, h,
                                                                            kernel)):
        np.testing.assert_array_equal(a, b)
    ang = rng.uniform(0, 2 * np.pi, n)
    mx, my = xs + 0.5 * skin * np.cos(ang), ys + 0.5 * skin * np.sin(ang)
    want = pair_list(mx, my, cell, cs, g, h, kernel)
    got = pairs_within(mx, my, cand, h, kernel, PairBuffer())
    for a, b in zip(want, got):
        np.testing.assert_array_equal(a, b)
    far_x, far_y = xs + 3 * skin * np.cos(ang), ys + 3 * skin * np.sin(ang)
    assert (pairs_within(far_x, far_y, cand, h, kernel).j.size
            < pair_list(far_x, far_y, cell, cs, g, h, kernel).j.size)


def test_particles_leaving_grid_go_to_overflow():
    x = np.array([0.5, 5.0, -3.0, 0.2])
    y = np.array([0.5, 0.5, 0.5, 0.2])
    g = Grid.around(0, 1, 0, 1, 0.1)
    perm, cs, cell, outside = bin_particles(x, y, np.ones(4, bool), g.xmin, g.ymin, g.size,
                                            g.nx, g.ny)
    out_ids = set(perm[outside == 1])
    assert out_ids == {1, 2}
    assert np.all(cell[outside == 1] == g.ncell)


@pytest.mark.parametrize("kernel", ["quartic", "wendland"])
def test_candidate_pairs_weigh_the_extra_candidates_zero(kernel):
    """candidate_pairs: the candidate list with kernel values at the same positions. Its
    entries within 2h are pairs_within's, in the same order and to the bit; the others carry
    W = W'/r = 0, so a weighted sum over it equals the sum over pair_list to the bit."""
    rng = np.random.default_rng(11)
    n, h, dx = 3000, 0.013, 0.01
    xs, ys, cell, cs, g = _binned_at_random(rng, n, h)
    cand, cp = candidate_pairs(xs, ys, cell, cs, g, h, 0.2 * dx, kernel)
    ref = pair_list(xs, ys, cell, cs, g, h, kernel)
    assert cp.j.size > ref.j.size, "the skin should add candidates beyond 2h"
    np.testing.assert_array_equal(cand.start, cp.start)
    f = rng.normal(size=n)
    for i in range(0, n, 7):
        c = slice(cp.start[i], cp.start[i + 1])
        r2 = (xs[i] - xs[cp.j[c]]) ** 2 + (ys[i] - ys[cp.j[c]]) ** 2
        inside = r2 < 4 * h * h
        s = slice(ref.start[i], ref.start[i + 1])
        np.testing.assert_array_equal(cp.j[c][inside], ref.j[s])
        np.testing.assert_array_equal(cp.w[c][inside], ref.w[s])
        np.testing.assert_array_equal(cp.f[c][inside], ref.f[s])
        assert np.all(cp.w[c][~inside] == 0.0) and np.all(cp.f[c][~inside] == 0.0)
        a = 0.0
        for k in range(s.start, s.stop):
            a += ref.f[k] * f[ref.j[k]]
        b = 0.0
        for k in range(c.start, c.stop):
            b += cp.f[k] * f[cp.j[k]]
        assert a == b
