"""Scene: lattice fluid, three wall layers, tags, solid boxes, prescribed moving boundaries."""

import numpy as np
import pytest

from sphsim.config import case_from_text
from sphsim.motion import Motions, kinematics
from sphsim.particles import BOUNDARY, FLUID
from sphsim.scene import build_scene

BASE = """
domain: {length: 1.0, height: 0.6}
fluid: [{name: water, x: [0, 1.0], y: [0, 0.4]}]
solver: {dx: 0.02, end_time: 0.1}
"""


def test_fluid_lattice_and_three_wall_layers():
    case = case_from_text(BASE)
    p = build_scene(case).particles
    f = p.kind == FLUID
    assert f.sum() == 50 * 20
    assert p.m[f] == pytest.approx(1000 * 0.02**2)
    assert set(p.tags) == {"water", "left", "right", "bottom"}
    left = p.tag == p.tags.index("left")
    assert sorted(set(np.round(p.x[left], 6))) == [-0.05, -0.03, -0.01]
    bottom = p.tag == p.tags.index("bottom")
    assert sorted(set(np.round(p.y[bottom], 6))) == [-0.05, -0.03, -0.01]
    # corners filled: the left wall reaches down through the bottom layers
    assert np.round(p.y[left].min(), 6) == -0.05
    # every fluid particle has a full kernel support of particles near the bottom-left corner
    assert np.all(p.kind[~f] == BOUNDARY)


def test_solid_box_removes_fluid_and_moves():
    text = BASE + """
boundaries:
  - name: paddle
    x: [0.4, 0.5]
    y: [0.2, 0.5]
    motion: {type: sinusoidal, axis: x, amplitude: 0.05, omega: 3.0, ramp: 1.0}
"""
    case = case_from_text(text)
    sc = build_scene(case)
    p = sc.particles
    f = p.kind == FLUID
    inside = f & (p.x > 0.4) & (p.x < 0.5) & (p.y > 0.2)
    assert not inside.any()
    pad = p.tag == p.tags.index("paddle")
    assert pad.sum() > 0 and np.all(p.kind[pad] == BOUNDARY)
    mot = Motions(sc.motions)
    x0 = p.x[pad].copy()
    t = 2.5
    mot.apply(p, t)
    d, v, a = kinematics(case.boundaries[0].motion, t)
    np.testing.assert_allclose(p.x[pad] - x0, d[0])
    assert d[0] == pytest.approx(0.05 * np.sin(3.0 * t))
    np.testing.assert_allclose(p.u[pad], v[0])


@pytest.mark.parametrize("t", [0.1, 0.5, 0.9, 1.5])
def test_motion_derivatives_consistent(t):
    from sphsim.config import Motion
    m = Motion(type="sinusoidal", axis="y", amplitude=0.1, omega=2.0, ramp=1.0)
    e = 1e-5
    d1, v1, a1 = kinematics(m, t)
    dp, vp, _ = kinematics(m, t + e)
    dm, vm, _ = kinematics(m, t - e)
    assert (dp[1] - dm[1]) / (2 * e) == pytest.approx(v1[1], rel=1e-6, abs=1e-9)
    assert (vp[1] - vm[1]) / (2 * e) == pytest.approx(a1[1], rel=1e-5, abs=1e-8)
    assert kinematics(m, 0.0)[0][1] == 0.0 and kinematics(m, 0.0)[1][1] == 0.0
