"""Roll, the third prescribed motion of a body (issue 5, item 1): the rigid rotation about a
centre, and a coarse rolling rectangle whose recorded moment and power close the energy
balance."""

import math

import numpy as np
import pytest

from sphsim.config import case_from_text
from sphsim.motion import Kinematics, Motions
from sphsim.particles import BOUNDARY, Particles
from sphsim.post.result import open_result
from sphsim.post.stability import assess
from sphsim.simulation import Simulation


def test_roll_kinematics_is_a_rigid_rotation():
    kin = Kinematics(axis=Kinematics.ROLL, omega=2.0, amplitudes=[0.3], phases=[0.0],
                     ramp_time=1.0, centre=(1.0, 0.5))
    x0 = np.array([0.8, 1.2, 1.2, 0.8, 1.0])
    y0 = np.array([0.4, 0.4, 0.8, 0.8, 0.5])
    t, e = 1.7, 1e-6
    x, y, u, v, ax, ay = kin.rigid(x0, y0, t)
    th = kin.series(t)[0]
    assert th == pytest.approx(0.3 * math.sin(2.0 * t))  # past the ramp
    d0 = np.hypot(x0[:, None] - x0, y0[:, None] - y0)
    assert np.allclose(np.hypot(x[:, None] - x, y[:, None] - y), d0, atol=1e-12)
    assert (x[-1], y[-1]) == pytest.approx((1.0, 0.5))  # the centre stays
    xp, yp, up, vp, _, _ = kin.rigid(x0, y0, t + e)
    xm, ym, um, vm, _, _ = kin.rigid(x0, y0, t - e)
    assert np.allclose(u, (xp - xm) / (2 * e), atol=1e-6)
    assert np.allclose(v, (yp - ym) / (2 * e), atol=1e-6)
    assert np.allclose(ax, (up - um) / (2 * e), atol=1e-5)
    assert np.allclose(ay, (vp - vm) / (2 * e), atol=1e-5)
    assert kin(t)[0] == pytest.approx([0.0, 0.0])  # no translation
    # the particles follow it through Motions
    parts = Particles.create(x0, y0, np.full(5, BOUNDARY), np.zeros(5, int), np.ones(5),
                             np.full(5, 1000.0), ["body"])
    Motions({0: kin}).apply(parts, t)
    assert np.allclose(parts.x, x) and np.allclose(parts.bay, ay)


ROLL = """
name: roll
domain: {length: 2.0, height: 0.9, walls: [left, right, bottom]}
fluid: [{name: water, x: [0.0, 2.0], y: [0.0, 0.6]}]
boundaries:
  - name: body
    x: [0.8, 1.2]
    y: [0.4, 0.8]
    motion: {type: sinusoidal, axis: roll, amplitude: 0.1, omega: 6.0, ramp: 1.0, centre: [1.0, 0.6]}
solver: {scheme: wcsph, dx: 0.04, end_time: 3.0}
probes: {boundary_forces: true}
output: {path: OUT, snapshot_interval: 0.1, series_interval: 0.005}
"""


def test_rolling_rectangle_records_moment_and_power(tmp_path):
    """B = 0.4 m, T = 0.2 m rolled by 0.1 rad at omega = 6 rad/s about its waterline centre;
    the fluid's moment and the power -M theta' are in the series, the run passes the stability
    criteria (the rotated body is checked for penetration in its own frame), and over the
    cycles after the ramp the body does positive work on the fluid (it radiates waves)."""
    out = tmp_path / "roll.nc"
    case = case_from_text(ROLL.replace("OUT", str(out)))
    assert Simulation(case).run().status == "finished"
    r = open_result(out)
    try:
        crit = {c.name: c for c in assess(r)}
        for name in ("finite", "lost", "penetration", "mass", "energy", "dt"):
            assert crit[name].passed, crit[name].detail
        s = r.series
        t = s["time"].values
        P = s["power_body"].values
        M = s["moment_pressure_body"].values + s["moment_viscous_body"].values
        th1 = 0.1 * 6.0 * np.cos(6.0 * t)
        late = t > 1.0 + 1e-9
        assert np.allclose(P[late], -M[late] * th1[late], rtol=1e-6, atol=1e-9)
        k = late & (t < 1.0 + 2 * (2 * np.pi / 6.0))  # two whole periods after the ramp
        W = np.trapezoid(P[k], t[k])
        assert W > 0
        assert np.max(np.abs(M)) > 0
    finally:
        r.close()


def test_penetration_check_follows_the_rotation():
    from sphsim.post.stability import _inside
    th = math.pi / 4  # a 0.4 x 0.4 square about (1, 0.6) turned by 45 degrees
    box = [("box", (0.8, 1.2, 0.4, 0.8), ((1.0, 0.6), th))]
    x = np.array([1.0, 1.0 + 0.27, 1.18, 1.0])
    y = np.array([0.6, 0.6, 0.78, 0.6 + 0.3])
    # centre in; 0.27 along x is inside the diamond (half-diagonal 0.283); the corner (1.18,
    # 0.78) of the square at rest is outside the diamond; 0.3 up is outside
    assert _inside(x, y, box, 0.0).tolist() == [True, True, False, False]
    assert _inside(x, y, [("box", (0.8, 1.2, 0.4, 0.8), None)], 0.0).tolist() == [
        True, False, True, False]
