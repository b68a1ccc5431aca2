"""Collision control (Xu, Stansby & Laurence 2009): an approaching fluid pair closer than the
set distance loses its relative normal velocity, shared equally (momentum kept); a fluid
particle approaching a wall loses all of its normal velocity; tangential motion, separating
pairs and pairs beyond the distance are left alone."""

import numpy as np
import pytest

from sphsim.particles import BOUNDARY, FLUID
from sphsim.terms.collision import collision_control

DX = 0.01


def _apply(xy, uv, kind, dist=0.5 * DX, fluid_pairs=True):
    """Every particle a neighbour of every other (a full pair list)."""
    n = len(xy)
    x, y = (np.array([p[i] for p in xy], float) for i in (0, 1))
    u, v = (np.array([p[i] for p in uv], float) for i in (0, 1))
    start = np.arange(n + 1, dtype=np.int64) * (n - 1)
    jj = np.array([j for i in range(n) for j in range(n) if j != i], np.int64)
    du, dv = np.zeros(n), np.zeros(n)
    collision_control(x, y, u, v, np.array(kind, np.int8), start, jj, dist, du, dv, fluid_pairs)
    return u + du, v + dv


@pytest.mark.parametrize("angle", [0.0, 0.3, np.pi / 4, 2.0])
def test_approaching_fluid_pair_loses_its_normal_relative_velocity(angle):
    e = np.array([np.cos(angle), np.sin(angle)])
    t = np.array([-e[1], e[0]])
    xy = [(0.0, 0.0), tuple(0.4 * DX * e)]
    # approaching along e at 2 m/s in all, with tangential parts of their own
    uv = [tuple(1.0 * e + 0.3 * t), tuple(-1.0 * e - 0.5 * t)]
    u, v = _apply(xy, uv, [FLUID, FLUID])
    vel = np.stack([u, v], axis=1)
    assert (vel[0] - vel[1]) @ e == pytest.approx(0.0, abs=1e-12)
    np.testing.assert_allclose(vel.sum(axis=0), np.array(uv).sum(axis=0), atol=1e-12)
    np.testing.assert_allclose(vel @ t, [0.3, -0.5], atol=1e-12)  # tangential kept


def test_separating_or_distant_pairs_and_walls():
    # separating: unchanged
    u, v = _apply([(0, 0), (0.4 * DX, 0)], [(-1, 0), (1, 0)], [FLUID, FLUID])
    np.testing.assert_array_equal(u, [-1, 1])
    # approaching but beyond the distance: unchanged
    u, v = _apply([(0, 0), (0.6 * DX, 0)], [(1, 0), (-1, 0)], [FLUID, FLUID])
    np.testing.assert_array_equal(u, [1, -1])
    # fluid moving into a wall particle at rest: its normal velocity goes, the tangential one
    # stays, the wall is not changed
    u, v = _apply([(0, 0.4 * DX), (0, 0)], [(0.7, -2.0), (0, 0)], [FLUID, BOUNDARY])
    assert v[0] == pytest.approx(0.0, abs=1e-12) and u[0] == pytest.approx(0.7)
    assert u[1] == 0 and v[1] == 0


def test_walls_only_leaves_fluid_pairs_alone_and_still_stops_the_fluid_at_a_wall():
    """collision.pairs = walls (the wave cases): an approaching fluid pair keeps its velocities,
    a fluid particle moving into a wall particle still loses its normal velocity."""
    u, v = _apply([(0, 0), (0.4 * DX, 0)], [(1, 0.2), (-1, 0)], [FLUID, FLUID],
                  fluid_pairs=False)
    np.testing.assert_array_equal(u, [1, -1])
    np.testing.assert_array_equal(v, [0.2, 0])
    u, v = _apply([(0, 0.4 * DX), (0, 0), (0.45 * DX, 0.4 * DX)], [(0.7, -2.0), (0, 0), (-1, 0)],
                  [FLUID, BOUNDARY, FLUID], fluid_pairs=False)
    assert v[0] == pytest.approx(0.0, abs=1e-12)  # the wall stops it
    assert u[0] == pytest.approx(0.7) and u[2] == pytest.approx(-1.0)  # the pair is left alone
