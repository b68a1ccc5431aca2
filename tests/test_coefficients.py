"""The force fit recovers added mass and damping from a synthetic signal (issue 5, item 8)."""

import math

import numpy as np
import pytest

from sphsim.post.coefficients import radiation_coefficients


def test_fit_recovers_a_and_b_from_a_noisy_signal():
    rng = np.random.default_rng(3)
    A, omega, a, b = 0.01, 2 * math.pi / 1.2, 35.0, 12.0
    t = np.arange(0.0, 12.0, 0.005)
    x_dd = -A * omega**2 * np.sin(omega * t)
    x_d = A * omega * np.cos(omega * t)
    F = -a * x_dd - b * x_d + 4.0 + 0.3 * np.sin(2 * omega * t + 0.4)
    sigma = 0.1 * np.abs(F).max()
    noisy = F + rng.normal(0.0, sigma, t.size)
    r = radiation_coefficients(t, noisy, A, omega, window=(2.4, 12.0), rho=1000.0, area=0.02,
                               beam=0.2)
    # white noise of std sigma over N samples leaves sigma sqrt(2 / N) on each harmonic
    n = np.count_nonzero((t >= 2.4) & (t <= 12.0))
    e = sigma * math.sqrt(2.0 / n)
    assert abs(r["a"] - a) < 4 * e / (A * omega**2)
    assert abs(r["b"] - b) < 4 * e / (A * omega)
    assert r["F0"] == pytest.approx(4.0, abs=0.05)
    assert r["cycles"] == 8 and r["a_scatter"] > 0 and r["b_scatter"] > 0
    # the scatter from cycle to cycle is about the noise's share of one cycle's fit
    assert r["a_scatter"] < 0.1 * a
    assert r["a_prime"] == pytest.approx(r["a"] / (1000.0 * 0.02))
    assert r["omega_prime"] == pytest.approx(omega * math.sqrt(0.2 / (2 * 9.81)))
    clean = radiation_coefficients(t, F, A, omega, window=(2.4, 12.0))
    assert clean["a"] == pytest.approx(a, rel=1e-9) and clean["b"] == pytest.approx(b, rel=1e-9)


def test_window_shorter_than_a_period_is_refused():
    t = np.linspace(0, 1, 100)
    with pytest.raises(ValueError, match="less than one period"):
        radiation_coefficients(t, np.sin(t), 0.01, 2.0, window=(0.0, 1.0))


def test_force_step_is_the_solvers_step_and_half_a_step_moves_a_pure_inertia_into_damping():
    """A pure inertia force (a = 120 kg/m, b = 0) recorded half a step late, as ISPH's load on
    a submerged circle reads (docs/validation/sway.md, session 34): fitted at the recorded
    time it shows b = a omega^2 dt / 2; read half a step earlier (what sway_analysis reports as
    *_half_step_earlier, with the step from force_step) the damping is gone."""
    import xarray as xr

    from sphsim.post.coefficients import force_step
    a, A, omega, dt = 120.0, 0.01, 10.0, 0.01
    t_end = np.arange(1, 400) * dt
    ft = t_end - dt
    F = a * omega**2 * A * np.sin(omega * (ft - 0.5 * dt))
    ser = xr.Dataset({"force_time": ("time", ft)}, coords={"time": t_end})
    assert force_step(ser) == pytest.approx(dt)
    assert force_step(xr.Dataset(coords={"time": t_end})) == pytest.approx(dt)
    T = 2 * math.pi / omega
    late = radiation_coefficients(ft, F, A, omega, (T, 5 * T))
    early = radiation_coefficients(ft - 0.5 * force_step(ser), F, A, omega, (T, 5 * T))
    assert late["b"] == pytest.approx(a * omega**2 * 0.5 * dt, rel=0.01)
    assert abs(early["b"]) < 1e-6 * a * omega
    assert early["a"] == pytest.approx(a, rel=1e-6)
