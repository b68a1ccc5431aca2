"""The damping layer's reflection estimate (sphsim/damping.layer_reflection)."""

import cmath
import math

import pytest

from sphsim.damping import layer_reflection
from sphsim.theory import wavenumber

G = 9.81


def _uniform_layer(omega, length, r, depth):
    """Closed form for a uniform layer (r constant, then a wall): phi = cos k1 (x - length)
    inside; phi and C phi' continuous where the layer starts."""
    k0 = float(wavenumber(omega, depth, G))
    k1 = complex(k0)
    for _ in range(80):
        t = cmath.tanh(k1 * depth)
        k1 -= (G * k1 * t - omega * (omega + 1j * r)) / (G * (t + k1 * depth * (1 - t * t)))

    def c(k):
        q = 2 * k * depth
        return (omega / k) ** 2 * 0.5 * (1 + q / cmath.sinh(q))

    phi = cmath.cos(k1 * length)
    dphi = c(k1) * k1 * cmath.sin(k1 * length) / c(k0)
    return abs((phi - dphi / (1j * k0)) / (phi + dphi / (1j * k0)))


def test_a_layer_without_damping_is_a_wall():
    assert layer_reflection(7.0, 1.26, 0.0, 0.63) == pytest.approx(1.0, abs=1e-6)


@pytest.mark.parametrize("omega, length, r, depth", [(7.0, 1.26, 10.0, 0.63), (3.5, 1.26, 4.0, 0.63),
                                                      (5.0, 0.5, 20.0, 0.3)])
def test_uniform_layer_matches_its_closed_form(omega, length, r, depth):
    got = layer_reflection(omega, length, r, depth, power=0.0)
    assert got == pytest.approx(_uniform_layer(omega, length, r, depth), rel=1e-4)


def test_a_layer_returns_the_long_waves_of_a_ramp():
    """The sway sizing's layer (one wave length at omega, r_max 10 1/s, L / 2 deep) keeps
    within 3% of a wave at omega, but returns more than 10% of one at 0.75 omega and
    0.85 omega; a layer twice as long returns under 3% at both."""
    w = 7.004
    L = 2 * math.pi * G / w**2
    assert layer_reflection(w, L, 10.0, L / 2) < 0.03
    for q in (0.75, 0.85):
        assert layer_reflection(q * w, L, 10.0, L / 2) > 0.1
        assert layer_reflection(q * w, 2 * L, 10.0, L / 2) < 0.03


def test_check_gives_each_layers_reflection_at_the_cases_frequencies():
    """`sphsim check` (estimate's notes) gives the layer's reflection at the wavemaker's omega;
    the sweep's cost order asks for no notes and gets none."""
    from sphsim.config import load_case
    from sphsim.estimate import estimate
    from tests.conftest import CASES
    case = load_case(CASES / "wave_tank.yaml")
    e = estimate(case)
    wm_omega = 2 * math.pi / case.wavemaker.period
    want = layer_reflection(wm_omega, case.damping.length, case.damping.r_max, case.fluid_depth)
    lines = [n for n in e.notes if n.startswith("damping layer")]
    assert lines and all(f"returns about {want:.1%} of a wave at the wavemaker's omega" in n
                         for n in lines)
    assert estimate(case, with_notes=False).notes == []


def test_an_estimate_past_its_model_is_not_printed_as_a_share():
    """In 0.6 m of water the mild-slope estimate for the sway sizing's 0.745 m layer at the
    ramp's 0.5 omega (omega' 1.3) comes out above 1, which no damping layer can return: check
    says that most of such a wave comes back, not '114%'; in deep water the estimate stays a
    share below 1."""
    from sphsim.config import load_case
    from sphsim.estimate import estimate
    from tests.conftest import CASES
    assert layer_reflection(4.55, 0.745, 10.0, 0.6) > 1.0
    assert layer_reflection(4.55, 0.745, 10.0, 5.0) < 1.0
    case = load_case(CASES / "sway_rectangle.yaml", ["sway.omega_prime=1.3", "solver.dx=0.02"])
    lines = [n for n in estimate(case).notes if n.startswith("damping layer")]
    assert lines and all("most of a wave at the ramp's 0.5 omega (the estimate, 11" in n
                         and "% of a wave at omega" in n for n in lines)
