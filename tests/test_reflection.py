"""ISPH's last-resort wall safeguard (sphsim/terms/reflection.py): a fluid particle inside a
fixed solid is put back across the face it crossed least deeply, its velocity into that face
removed; one behind the piston's face is put in front of it with at least the piston's speed.
Particles outside the solids, and boundary particles, are left alone; the count is returned."""

import numpy as np

from sphsim.particles import BOUNDARY, FLUID
from sphsim.terms.reflection import reflect_from_piston, reflect_out_of_solids


def test_fixed_box_puts_a_particle_back_across_its_nearest_face():
    boxes = np.array([[-np.inf, 0.0, -np.inf, np.inf],  # left wall x < 0
                      [1.0, 2.0, 0.0, 0.5]])  # a box
    x = np.array([-0.003, 1.9, 0.5, 1.5])
    y = np.array([0.3, 0.2, 0.3, 0.45])
    u = np.array([-1.0, 0.5, -1.0, 0.2])
    v = np.array([0.2, 0.1, 0.0, -0.3])
    kind = np.array([FLUID, FLUID, FLUID, BOUNDARY])
    x0, y0, u0, v0 = x.copy(), y.copy(), u.copy(), v.copy()
    n = reflect_out_of_solids(x, y, u, v, kind, boxes, 0.001)
    assert n == 2
    # left wall: out through x = 0, the velocity into the wall removed, the tangential kept
    assert (x[0], y[0], u[0], v[0]) == (0.001, 0.3, 0.0, 0.2)
    # box: 0.1 from its right face (x1 = 2), 0.2 from its top: out through the right face;
    # its velocity there points out of the box (u > 0) and is kept
    assert (x[1], y[1], u[1], v[1]) == (2.001, 0.2, 0.5, 0.1)
    # outside every solid, and a boundary particle inside one: untouched
    np.testing.assert_array_equal([x[2], y[2], u[2], v[2]], [x0[2], y0[2], u0[2], v0[2]])
    np.testing.assert_array_equal([x[3], y[3], u[3], v[3]], [x0[3], y0[3], u0[3], v0[3]])


def test_piston_puts_a_particle_behind_its_face_in_front_with_its_speed():
    face, speed, margin = 0.10, 0.3, 0.002
    x = np.array([0.085, 0.095, 0.11, 0.09])
    u = np.array([0.1, 0.5, -0.2, 0.0])
    kind = np.array([FLUID, FLUID, FLUID, BOUNDARY])
    n = reflect_from_piston(x, u, kind, face, speed, margin)
    assert n == 2
    np.testing.assert_array_equal(x, [face + margin, face + margin, 0.11, 0.09])
    # slower than the piston: raised to its speed; faster: kept; in front or a wall: untouched
    np.testing.assert_array_equal(u, [0.3, 0.5, -0.2, 0.0])
