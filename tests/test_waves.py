"""Wave tank pieces: gauges on known surfaces, damping layer, piston wavemaker motion."""

import math

import numpy as np
import pytest

from sphsim.config import case_from_text
from sphsim.damping import apply_damping
from sphsim.gauges import make_gauges
from sphsim.neighbours import Grid, bin_particles
from sphsim.particles import FLUID
from sphsim.scene import build_scene
from sphsim import theory
from sphsim.wavemaker import madsen_second_order

DX = 0.01
H = 1.3 * DX


def _fluid_under(surface, x0=0.0, x1=1.0, dx=DX, extra=()):
    """Lattice particles below y = surface(x) (plus `extra` points), sorted on a grid as the
    solver does."""
    xs = x0 + dx * (0.5 + np.arange(int(round((x1 - x0) / dx))))
    X, Y = np.meshgrid(xs, dx * (0.5 + np.arange(100)))
    keep = Y < surface(X)
    x, y = X[keep], Y[keep]
    if len(extra):
        x = np.concatenate([x, [p[0] for p in extra]])
        y = np.concatenate([y, [p[1] for p in extra]])
    g = Grid.around(x0 - 0.1, x1 + 0.1, -0.1, 1.1, 2 * H)
    perm, cs, cell, out = bin_particles(x, y, np.ones(x.size, bool), g.xmin, g.ymin, g.size,
                                        g.nx, g.ny)
    x, y = x[perm], y[perm]
    m = np.full(x.size, 1000 * dx * dx)
    rho = np.full(x.size, 1000.0)
    kind = np.full(x.size, FLUID, np.int8)
    return x, y, m, rho, kind, cs, g


def _levels(gx, parts):
    x, y, m, rho, kind, cs, g = parts
    levels, _ = make_gauges("quartic")
    return levels(np.asarray(gx, float), H, 1.0, DX / 4, x, y, m, rho, kind, cs, g.xmin, g.ymin,
                  g.size, g.nx, g.ny, H)


def test_gauge_on_still_surface_within_dx_over_10():
    level = 0.5
    eta = _levels([0.3, 0.5, 0.71], _fluid_under(lambda X: np.full_like(X, level)))
    assert np.all(np.abs(eta - level) < DX / 10), eta


def test_gauge_on_sloped_surface():
    slope = 0.1
    surf = lambda X: 0.4 + slope * X
    eta = _levels([0.3, 0.5, 0.7], _fluid_under(surf))
    # the lattice stair-steps the slope by up to dx; the kernel sum averages it out
    assert np.all(np.abs(eta - surf(np.array([0.3, 0.5, 0.7]))) < DX / 4), eta


def test_gauge_ignores_spray_and_reports_dry():
    # a detached blob of spray above the surface at x = 0.5 must not be taken for the surface
    blob = [(0.5 + i * DX, 0.6 + j * DX) for i in range(-2, 3) for j in range(-2, 3)]
    parts = _fluid_under(lambda X: np.full_like(X, 0.3), extra=blob)
    eta = _levels([0.5], parts)
    assert abs(eta[0] - 0.3) < DX / 10
    eta = _levels([5.0], parts)  # outside the grid: dry
    assert np.isnan(eta[0])


def test_damping_profile_and_energy_removal():
    x = np.linspace(0, 2, 201)
    u = np.ones_like(x); v = np.ones_like(x); u1 = u.copy(); v1 = v.copy()
    kind = np.zeros(x.size, np.int8)
    apply_damping(x, u, v, u1, v1, kind, 1.0, 1.0, 10.0, 0.01, 1.0)
    assert np.all(u[x <= 1.0] == 1.0)
    s = (x[x > 1.0] - 1.0).clip(0, 1)
    np.testing.assert_allclose(u[x > 1.0], 1 - 0.01 * 10 * s**2)
    np.testing.assert_allclose(u1, u)
    # repeated application drains the layer's kinetic energy
    for _ in range(2000):
        apply_damping(x, u, v, u1, v1, kind, 1.0, 1.0, 10.0, 0.01, 1.0)
    assert np.all(u[x > 1.5] < 1e-3)


WT = """
domain: {length: 6.0, height: 0.7, walls: [right, bottom]}
fluid: [{x: [0, 6.0], y: [0, 0.5]}]
wavemaker: {wave_height: 0.05, period: 1.0, ramp_periods: 2}
damping: {}
solver: {dx: 0.02, end_time: 1.0}
"""


def test_piston_stroke_and_motion_against_formula():
    case = case_from_text(WT)
    sc = build_scene(case)
    wm = sc.wavemaker
    k = theory.wavenumber(2 * math.pi, 0.5)
    assert wm.S == pytest.approx(0.05 / theory.biesel_piston(k * 0.5), rel=1e-12)
    assert wm.x == pytest.approx(0.02 * math.ceil((wm.S / 2 + 0.06) / 0.02 - 1e-9))
    kin = wm.kinematics()
    for t in (2.5, 3.1, 7.77):  # after the ramp: X = S/2 sin(omega t)
        d, v, a = kin(t)
        assert d[0] == pytest.approx(wm.S / 2 * math.sin(2 * math.pi * t), abs=1e-14)
        assert v[0] == pytest.approx(wm.S / 2 * 2 * math.pi * math.cos(2 * math.pi * t), abs=1e-12)
    d, v, a = kin(0.0)
    assert d[0] == 0 and v[0] == 0 and a[0] == 0
    assert "piston" in sc.particles.tags
    fluid = sc.particles.kind == FLUID
    assert sc.particles.x[fluid].min() > wm.x
    ((x0, length, r, direction),) = sc.damping
    assert direction == 1.0
    assert length == pytest.approx(wm.wavelength) and x0 + length == pytest.approx(6.0)


def test_madsen_second_order_term():
    # deep water limit: the bracket 3 cosh/sinh^3 - 2/m1 -> -1 as kh grows (m1 -> 2)
    kh = 8.0
    assert madsen_second_order(0.1, kh, 1.0) == pytest.approx(0.1**2 / 32 * -1.0, rel=1e-3)
    # shallow water: positive, growing like 3/(kh)^3
    assert madsen_second_order(0.01, 0.3, 0.5) > 0


def test_left_wall_with_wavemaker_is_refused():
    from sphsim.errors import CaseError
    with pytest.raises(CaseError, match="replaces the left wall"):
        case_from_text(WT.replace("walls: [right, bottom]", "walls: [left, right, bottom]"))


def test_reflection_two_gauge_method_on_a_synthetic_standing_wave():
    """Goda & Suzuki (1976): an incident wave a cos(kx - wt) and a reflected one
    K_r a cos(kx + wt + phi), recorded at two gauges L/4 apart and fitted harmonic by
    harmonic, give back K_r and both amplitudes; with noise at 2% of a, K_r within 0.01;
    gauges L/2 apart (a singular system) give NaN, not a number."""
    from sphsim.post.waves import harmonic_fit, reflection
    omega = 2 * math.pi
    k = float(theory.wavenumber(omega, 0.5))
    L = 2 * math.pi / k
    a, Kr, phi = 0.025, 0.08, 0.7
    t = np.arange(0.0, 6.0, 0.01)
    rng = np.random.default_rng(3)
    for noise, tol in ((0.0, 1e-9), (0.02, 0.01)):
        xs = [4.0, 4.0 + 0.25 * L]
        Z = []
        for x in xs:
            eta = a * np.cos(k * x - omega * t) + Kr * a * np.cos(k * x + omega * t + phi)
            eta += noise * a * rng.standard_normal(t.size)
            _, A, B, _ = harmonic_fit(t, eta, omega)
            Z.append(complex(A[0], B[0]))
        K, I, R = reflection(xs, Z, k)
        assert K == pytest.approx(Kr, abs=tol)
        assert I == pytest.approx(a, rel=max(tol, 1e-9) * 10)
        assert R == pytest.approx(Kr * a, abs=tol * a * 2)
    K, _, _ = reflection([4.0, 4.0 + 0.5 * L], [1 + 0j, -1 + 0j], k)
    assert math.isnan(K)


def test_stroke_given_directly_is_used_as_is():
    """A case that gives the stroke S rather than the wave height: the paddle moves S / 2 and
    `sphsim check` reports the Biesel height it should make."""
    case = case_from_text(WT.replace("wave_height: 0.05", "stroke: 0.04"))
    wm = build_scene(case).wavemaker
    assert wm.S == pytest.approx(0.04, rel=1e-12)
    k = theory.wavenumber(2 * math.pi, 0.5)
    assert wm.H == pytest.approx(0.04 * theory.biesel_piston(k * 0.5), rel=1e-12)
    d, _, _ = wm.kinematics()(3.25)  # after the ramp, at a crest of sin
    assert d[0] == pytest.approx(0.02, rel=1e-12)
    assert "stroke" in wm.describe().lower()
