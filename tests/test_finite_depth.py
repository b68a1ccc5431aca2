"""Finite-depth sway of a rectangle by matched eigenfunctions (sphsim/finite_depth.py): its
deep-water limit against the independent Frank panel method, damping from the radiated waves'
energy flux, convergence with the number of modes, the piston limit of a keel on the bed, an
independent Rankine panel solution at intermediate depths (tests/rankine_bem.py), bad input."""

import math

import numpy as np
import pytest

from sphsim import finite_depth as fd
from sphsim import potential as pt
from sphsim import theory as th

G = 9.81
B, T = 0.4, 0.2


def _omega(wp):
    return wp * math.sqrt(2 * G / B)


@pytest.mark.parametrize("wp", [0.5, 0.7, 0.9, 1.1, 1.3, 1.5])
def test_deep_limit_matches_the_frank_panel_method(wp):
    """Three wave lengths deep (tanh k h = 1 - 1e-16) the eigenfunction result is the deep
    water one: within 1% of Frank's 120 panels in a' and b' (each method converges to about
    0.1-0.5% at the rectangle's corners); 1.3 lies next to an irregular frequency of the panel
    method, which the eigenfunction method does not have."""
    w = _omega(wp)
    L = 2 * math.pi * G / w**2
    e = fd.rectangle_sway(B, T, 3 * L, w)
    f = pt.solve(pt.section("rectangle", B, T), w)
    assert e["kh"] == pytest.approx(6 * math.pi, rel=1e-6)
    assert e["a22_prime"] == pytest.approx(f["a22_prime"], rel=0.01)
    assert e["b22_prime"] == pytest.approx(f["b22_prime"], rel=0.01)


@pytest.mark.parametrize("depth", [0.25, 0.6, 2.5])
def test_damping_from_the_pressure_equals_the_radiated_energy_flux(depth):
    e = fd.rectangle_sway(B, T, depth, _omega(0.8))
    assert e["b22"] > 0
    assert e["b22_prime_energy"] == pytest.approx(e["b22_prime"], rel=1e-6)


def test_converges_with_the_number_of_modes():
    w = _omega(0.7)
    vals = [fd.rectangle_sway(B, T, 1.28, w, modes=m) for m in (50, 100, 200, 400, 800)]
    da = np.abs(np.diff([v["a22_prime"] for v in vals]))
    db = np.abs(np.diff([v["b22_prime"] for v in vals]))
    assert np.all(np.diff(da) < 0) and np.all(np.diff(db) < 0)
    assert da[-1] < 1e-3 * vals[-1]["a22_prime"] and db[-1] < 1e-3 * vals[-1]["b22_prime"]


@pytest.mark.parametrize("depth", [0.3, 0.6, 1.0])
@pytest.mark.parametrize("omega", [2.0, 8.0])
def test_a_keel_on_the_bed_radiates_the_biesel_piston_waves(depth, omega):
    """With the gap under the keel 0.1% of the depth the section is a piston wavemaker on each
    side: its damping is the energy flux of Biesel's waves (sphsim/theory.py), b = 2 rho g
    (H / S)^2 c_g / omega^2, to within the gap's own effect (2% at a 1% gap, 0.2% at 0.1%)."""
    e = fd.rectangle_sway(B, depth * (1 - 1e-3), depth, omega, rho=1000.0)
    k = float(th.wavenumber(omega, depth))
    piston = 2 * 1000.0 * G * float(th.biesel_piston(k * depth)) ** 2 \
        * float(th.group_speed(omega, depth)) / omega**2
    assert e["b22"] == pytest.approx(piston, rel=0.005)


@pytest.mark.parametrize("kw", [dict(depth=0.2), dict(depth=0.1), dict(omega=0.0),
                                dict(beam=-1.0), dict(modes=1)])
def test_bad_input_is_refused(kw):
    args = dict(beam=B, draft=T, depth=1.0, omega=_omega(1.0))
    args.update(kw)
    with pytest.raises(ValueError, match="depth > draft"):
        fd.rectangle_sway(**args)


@pytest.mark.parametrize("depth, wp", [(0.3, 1.1), (0.5, 1.0), (0.63, 1.0)])
def test_intermediate_depth_matches_an_independent_rankine_panel_solution(depth, wp):
    """Where the bed moves a' by 5-22% (the sway tanks of docs/validation/sway.md, sessions
    28-29), the eigenfunction result agrees with a Rankine boundary-element solution of the
    whole fluid boundary (tests/rankine_bem.py, no shared code) within 1% in a' and b'; the
    panel solution converges from above, 0.3-0.4% high in a' on this mesh."""
    from tests.rankine_bem import rectangle_sway as bem
    w = _omega(wp)
    e = fd.rectangle_sway(B, T, depth, w, rho=1000.0)
    a, b = bem(B, T, depth, w)
    assert a == pytest.approx(e["a22"], rel=0.01)
    assert b == pytest.approx(e["b22"], rel=0.01)
    deep = fd.rectangle_sway(B, T, 3 * 2 * math.pi * G / w**2, w, rho=1000.0)
    assert abs(e["a22"] / deep["a22"] - 1) > 0.05  # the check is where the depth matters


@pytest.mark.parametrize("depth", [0.3, 0.63])
def test_field_integrates_to_the_coefficients_and_is_continuous_under_the_body(depth):
    """The potential the near-field comparison uses (rectangle_sway_field) gives back a22' and
    b22' by -int Re phi n_x ds over the two sides (midpoint rule, 4000 points a side), is odd
    in x, and the gap's expansion meets the outer one at x = B / 2 under the keel (within 1% of
    the side's largest |phi|, the slow convergence being the corner's)."""
    w = _omega(1.0)
    ref = fd.rectangle_sway(B, T, depth, w)
    n = 4000
    ys = -(np.arange(n) + 0.5) / n * T
    right = fd.rectangle_sway_field(B, T, depth, w, np.full(n, 0.5 * B), ys)
    left = fd.rectangle_sway_field(B, T, depth, w, np.full(n, -0.5 * B), ys)
    np.testing.assert_allclose(left, -right, atol=1e-12)
    a = -(right.real.sum() - left.real.sum()) * (T / n) / (B * T)
    b = -w * (right.imag.sum() - left.imag.sum()) * (T / n) / (B * T) * math.sqrt(B / (2 * G))
    assert a == pytest.approx(ref["a22_prime"], rel=1e-4)
    assert b == pytest.approx(ref["b22_prime"], rel=1e-4)
    zs = np.linspace(-depth + 0.02, -T - 0.02, 7)
    out = fd.rectangle_sway_field(B, T, depth, w, np.full(7, 0.5 * B), zs)
    gap = fd.rectangle_sway_field(B, T, depth, w, np.full(7, 0.5 * B - 1e-9), zs)
    assert np.abs(out - gap).max() < 0.01 * np.abs(right).max()
    with pytest.raises(ValueError):
        fd.rectangle_sway_field(B, T, depth, w, np.array([0.0]), np.array([-0.1]))


def test_field_in_deep_water_matches_the_panel_method_field():
    """Three wave lengths deep, the eigenfunction potential at points on the side, under the
    keel and on the free surface out to 2.5 B agrees with the Frank panels' field_potential
    within 1% of the side's largest |phi|."""
    w = _omega(1.0)
    L = 2 * math.pi * G / w**2
    f = pt.solve(pt.section("rectangle", B, T), w)
    x = np.array([0.201, 0.201, 0.201, 0.1, -0.05, 0.3, 0.6, 1.0, -0.6])
    y = np.array([-0.02, -0.1, -0.19, -0.201, -0.201, 0.0, 0.0, 0.0, -0.3])
    e = fd.rectangle_sway_field(B, T, 3 * L, w, x, y)
    p = pt.field_potential(f, x, y)
    scale = np.abs(pt.field_potential(f, np.full(20, 0.201), -np.linspace(0.005, 0.195, 20))).max()
    assert np.abs(e - p).max() < 0.01 * scale


@pytest.mark.parametrize("wp", [0.5, 1.0, 1.5])
def test_the_sway_window_leaves_the_start_up_transient_out(wp):
    """The linear force for sphsim's ramped motion (finite_depth.rectangle_sway_transient), in
    the sway sizing's tank depth with its two-period ramp and five cycles: fitted long after the
    ramp it is the steady a', b' (0.1%: the synthesis itself); over postprocess's window
    (post.coefficients.default_window, one period after the ramp) within 0.5%, so the window
    does not bias a run's coefficients; over the period right after the ramp a' is still 1-18%
    off (1.7%, 15%, 1.1% at omega' 0.5, 1.0, 1.5; 18% at 1.1), which is why the window waits
    that period."""
    from sphsim.config import Sway
    from sphsim.post.coefficients import default_window, radiation_coefficients
    from sphsim.sway import sizing

    s = sizing(Sway(beam=B, draft=T, omega_prime=wp), G, 0.005)
    w, P = s["omega"], 2 * math.pi / s["omega"]
    t, F = fd.rectangle_sway_transient(B, T, s["depth"], w, s["ramp"], s["end_time"] + 12 * P)
    steady = fd.rectangle_sway(B, T, s["depth"], w, G, 1.0, 40)
    assert abs(F[0]) < 5e-3 * np.abs(F).max()  # at rest: causal to that level

    def fit(win):
        r = radiation_coefficients(t, F, 1.0, w, win, 1.0, B * T, B, G)
        return r["a_prime"] / steady["a22_prime"] - 1, r["b_prime"] / steady["b22_prime"] - 1

    late = fit((s["end_time"] + 6 * P, s["end_time"] + 11 * P))
    assert max(map(abs, late)) < 1e-3
    window = fit(default_window(s["ramp"], w, s["end_time"], math.inf))
    assert max(map(abs, window)) < 5e-3
    first = fit((s["ramp"], s["ramp"] + 1.001 * P))
    assert abs(first[0]) > 0.01
