"""Linear wave theory (sphsim.theory): Biesel table, limits, dispersion, the wave's own equations."""

import csv
import warnings
from pathlib import Path

import numpy as np
import pytest

from sphsim.theory import (
    LinearWave, biesel_piston, bottom_layer_attenuation, group_speed, omega_from_k, phase_speed, stroke_for_height,
    wavelength, wavenumber,
)

G = 9.81
TABLE = "piston_wavemaker_biesel_table.csv"
SHARED_TABLE = Path(__file__).resolve().parents[2] / "shared" / "reference" / TABLE
LOCAL_TABLE = Path(__file__).resolve().parent / "data" / TABLE


def _read_table(path):
    lines = [ln for ln in path.read_text().splitlines() if ln.strip() and not ln.lstrip().startswith("#")]
    rows = list(csv.DictReader(lines))
    return [(float(r["kh"]), float(r["H_over_S"]), float(r["cg_over_c"])) for r in rows]


def _table():
    return _read_table(SHARED_TABLE if SHARED_TABLE.exists() else LOCAL_TABLE)


def _d(f, x, h):
    """Fourth-order central difference of f at x with step h."""
    return (-f(x + 2 * h) + 8 * f(x + h) - 8 * f(x - h) + f(x - 2 * h)) / (12 * h)


@pytest.mark.parametrize("kh,h_over_s,cg_over_c", _table())
def test_biesel_table(kh, h_over_s, cg_over_c):
    assert biesel_piston(kh) == pytest.approx(h_over_s, rel=1e-5)
    depth = 2.0
    omega = omega_from_k(kh / depth, depth, G)
    assert group_speed(omega, depth, G) / phase_speed(omega, depth, G) == pytest.approx(cg_over_c, rel=1e-5)
    assert stroke_for_height(0.1, omega, depth, G) == pytest.approx(0.1 / h_over_s, rel=1e-5)


def test_local_table_copy_keeps_source_and_matches_shared():
    assert LOCAL_TABLE.read_text().startswith("# source")
    if SHARED_TABLE.exists():  # the shared set is present in CI and on developer machines
        assert _read_table(LOCAL_TABLE) == _read_table(SHARED_TABLE)


def test_shallow_limits():
    assert abs(biesel_piston(0.05) / 0.05 - 1.0) < 0.01
    kh = np.array([1e-3, 1e-2, 0.05])
    depth = 1.0
    omega = omega_from_k(kh / depth, depth, G)
    ratio = group_speed(omega, depth, G) / phase_speed(omega, depth, G)
    assert np.all(np.abs(ratio - 1.0) < kh ** 2)
    assert np.all(np.abs(phase_speed(omega, depth, G) / np.sqrt(G * depth) - 1.0) < kh ** 2)


def test_deep_limits():
    assert abs(biesel_piston(7.0) - 2.0) < 1e-4
    # leading deep-water correction: 2 - H/S ~ (8 kh + 4) exp(-2 kh); equals 3.2e-4 at kh = 6
    for kh in (6.0, 8.0, 10.0):
        assert 2.0 - biesel_piston(kh) == pytest.approx((8 * kh + 4) * np.exp(-2 * kh), rel=0.01)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert biesel_piston(1e4) == 2.0
        omega = np.sqrt(G * 10.0)
        assert group_speed(omega, 1e3, G) == pytest.approx(0.5 * phase_speed(omega, 1e3, G), rel=1e-12)


def test_dispersion_relation():
    omega, depth = np.meshgrid(np.geomspace(0.01, 50.0, 40), np.geomspace(1e-3, 5e3, 40))
    k = wavenumber(omega, depth, G)
    assert k.shape == omega.shape
    kh = k * depth
    assert kh.min() < 1e-3 and kh.max() > 100
    np.testing.assert_allclose(G * k * np.tanh(kh), omega ** 2, rtol=1e-12, atol=0)
    np.testing.assert_allclose(omega_from_k(k, depth, G), omega, rtol=1e-12)
    np.testing.assert_allclose(wavelength(omega, depth, G), 2 * np.pi / k, rtol=1e-14)


def test_dispersion_scalar_and_broadcast():
    k = wavenumber(1.0, 3.0)
    assert isinstance(k, float)
    assert G * k * np.tanh(3.0 * k) == pytest.approx(1.0, rel=1e-12)
    row = wavenumber(np.array([0.5, 1.0, 2.0]), 3.0)
    np.testing.assert_allclose(row, [wavenumber(w, 3.0) for w in (0.5, 1.0, 2.0)], rtol=1e-15)


def test_dispersion_deep_and_shallow_limits():
    omega = np.array([2.0, 5.0, 10.0])
    np.testing.assert_allclose(wavenumber(omega, 1e3, G), omega ** 2 / G, rtol=1e-12)
    depth = 1.0
    omega = np.array([1e-3, 1e-2, 1e-1])
    k = wavenumber(omega, depth, G)
    k_shallow = omega / np.sqrt(G * depth)
    kh = k * depth
    np.testing.assert_allclose(k / k_shallow - 1.0, kh ** 2 / 6, rtol=0.01)


WAVES = [
    LinearWave(height=0.05, omega=float(omega_from_k(0.3 / 0.5, 0.5, G)), depth=0.5),
    LinearWave(height=0.10, omega=float(omega_from_k(1.2 / 0.8, 0.8, G)), depth=0.8, phase=0.7),
    LinearWave(height=0.02, omega=float(omega_from_k(4.0 / 0.6, 0.6, G)), depth=0.6, rho=1025.0),
]
IDS = ["kh=0.3", "kh=1.2", "kh=4"]


def _points(wave):
    x = np.array([0.0, 0.13, 0.41]) * wave.wavelength
    z = np.array([-1.0, -0.7, -0.3, -0.05, 0.0]) * wave.depth
    t = np.array([0.0, 0.21, 0.66]) * wave.period
    return np.meshgrid(x, z, t, indexing="ij")


@pytest.mark.parametrize("wave,kh", list(zip(WAVES, [0.3, 1.2, 4.0])), ids=IDS)
def test_properties(wave, kh):
    assert wave.kh == pytest.approx(kh, rel=1e-12)
    assert wave.c == pytest.approx(wave.wavelength / wave.period, rel=1e-14)
    assert wave.cg == pytest.approx(group_speed(wave.omega, wave.depth, wave.g), rel=1e-14)
    assert wave.steepness == pytest.approx(wave.height / wave.wavelength, rel=1e-14)
    assert wave.k == pytest.approx(wavenumber(wave.omega, wave.depth, wave.g), rel=1e-15)


@pytest.mark.parametrize("wave", WAVES, ids=IDS)
def test_continuity_and_irrotationality(wave):
    x, z, t = _points(wave)
    dx = dz = 1e-3 / wave.k
    dudx = _d(lambda s: wave.velocity(s, z, t)[0], x, dx)
    dwdz = _d(lambda s: wave.velocity(x, s, t)[1], z, dz)
    dudz = _d(lambda s: wave.velocity(x, s, t)[0], z, dz)
    dwdx = _d(lambda s: wave.velocity(s, z, t)[1], x, dx)
    scale = wave.k * 0.5 * wave.height * wave.omega / np.tanh(wave.kh)
    np.testing.assert_allclose(dudx + dwdz, 0.0, atol=1e-8 * scale)
    np.testing.assert_allclose(dudz - dwdx, 0.0, atol=1e-8 * scale)
    assert np.abs(dudx).max() > 0.1 * scale


@pytest.mark.parametrize("wave", WAVES, ids=IDS)
def test_kinematic_surface_condition(wave):
    x, _, t = _points(wave)
    detadt = _d(lambda s: wave.elevation(x, s), t, 1e-3 / wave.omega)
    w0 = wave.velocity(x, 0.0, t)[1]
    scale = 0.5 * wave.height * wave.omega
    np.testing.assert_allclose(detadt, w0, atol=1e-9 * scale)
    assert np.abs(w0).max() > 0.1 * scale


@pytest.mark.parametrize("wave", WAVES, ids=IDS)
def test_dynamic_conditions(wave):
    x, z, t = _points(wave)
    rho = wave.rho
    # surface: total pressure p_d - rho g eta vanishes at z = 0 (linearised)
    np.testing.assert_allclose(wave.dynamic_pressure(x, 0.0, t), rho * wave.g * wave.elevation(x, t),
                               rtol=1e-13, atol=1e-13 * rho * wave.g * wave.height)
    # interior: linearised Euler rho du/dt = -dp_d/dx, rho dw/dt = -dp_d/dz
    dt, ds = 1e-3 / wave.omega, 1e-3 / wave.k
    dudt = _d(lambda s: wave.velocity(x, z, s)[0], t, dt)
    dwdt = _d(lambda s: wave.velocity(x, z, s)[1], t, dt)
    dpdx = _d(lambda s: wave.dynamic_pressure(s, z, t), x, ds)
    dpdz = _d(lambda s: wave.dynamic_pressure(x, s, t), z, ds)
    scale = rho * 0.5 * wave.height * wave.omega ** 2 / np.tanh(wave.kh)
    np.testing.assert_allclose(rho * dudt, -dpdx, atol=1e-8 * scale)
    np.testing.assert_allclose(rho * dwdt, -dpdz, atol=1e-8 * scale)


@pytest.mark.parametrize("wave", WAVES, ids=IDS)
def test_bottom_condition(wave):
    x, _, t = _points(wave)
    u, w = wave.velocity(x, -wave.depth, t)
    np.testing.assert_allclose(w, 0.0, atol=1e-15 * wave.height * wave.omega)
    u_bottom = 0.5 * wave.height * wave.omega / np.sinh(wave.kh)
    np.testing.assert_allclose(u, u_bottom * np.cos(wave.k * x - wave.omega * t + wave.phase),
                               rtol=1e-12, atol=1e-14)


def test_deep_water_wave_is_finite():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        wave = LinearWave(height=1.0, omega=float(omega_from_k(10.0, 100.0, G)), depth=100.0)
        u, w = wave.velocity(0.0, 0.0, 0.0)
        assert u == pytest.approx(0.5 * wave.omega, rel=1e-12)
        assert wave.velocity(0.0, -100.0, 0.0)[1] == 0.0
        assert wave.dynamic_pressure(0.0, -50.0, 0.0) == pytest.approx(
            wave.rho * G * 0.5 * np.exp(-500.0), rel=1e-12)


@pytest.mark.parametrize("omega,depth", [(0.0, 1.0), (-1.0, 1.0), (1.0, 0.0), (1.0, -2.0),
                                         (np.array([1.0, 0.0]), 1.0), (1.0, np.array([1.0, -1.0])),
                                         (np.nan, 1.0)])
def test_invalid_input_raises(omega, depth):
    with pytest.raises(ValueError):
        wavenumber(omega, depth)
    with pytest.raises(ValueError):
        wavelength(omega, depth)
    with pytest.raises(ValueError):
        stroke_for_height(0.1, omega, depth)
    if np.ndim(omega) == 0 and np.ndim(depth) == 0:
        with pytest.raises(ValueError):
            LinearWave(height=0.1, omega=omega, depth=depth)


def test_invalid_kh_and_height_raise():
    with pytest.raises(ValueError):
        biesel_piston(0.0)
    with pytest.raises(ValueError):
        LinearWave(height=-0.1, omega=1.0, depth=1.0)


@pytest.mark.parametrize("kh", [0.3, 0.6, 2.0])
def test_bottom_layer_attenuation_is_the_stokes_layer_energy_balance(kh):
    """k_i from Hunt's closed form equals the Stokes layer's dissipation, integrated numerically
    over its profile and a period, over twice the wave's energy flux (dF/dx = -2 k_i F)."""
    depth, nu, H = 0.5, 2.0e-4, 0.05
    omega = float(omega_from_k(kh / depth, depth, G))
    wave = LinearWave(height=H, omega=omega, depth=depth, g=G)
    ub = float(np.max(np.abs(wave.velocity(np.linspace(0, wave.wavelength, 401), -depth, 0.0)[0])))
    delta = np.sqrt(2.0 * nu / omega)
    z = np.linspace(0.0, 30.0 * delta, 6001)
    t = np.linspace(0.0, 2 * np.pi / omega, 257)[:-1]
    zeta = z[:, None] / delta
    # u = U [cos wt - exp(-zeta) cos(wt - zeta)], so du/dz = -(U / delta) exp(-zeta) [cos(wt - zeta) - sin(wt - zeta)]
    dudz = -(ub / delta) * np.exp(-zeta) * (np.cos(omega * t - zeta) - np.sin(omega * t - zeta))
    dissipation = wave.rho * nu * np.trapezoid(np.mean(dudz ** 2, axis=1), z)
    flux = 0.5 * wave.rho * G * (H / 2) ** 2 * wave.cg
    assert bottom_layer_attenuation(omega, depth, nu, G) == pytest.approx(dissipation / (2 * flux), rel=1e-3)


def test_bottom_layer_attenuation_limits():
    """No viscosity, no damping; it scales as sqrt(nu) and vanishes in deep water."""
    omega = 2 * np.pi / 2.5
    assert bottom_layer_attenuation(omega, 0.5, 0.0) == 0.0
    a, b = bottom_layer_attenuation(omega, 0.5, [1e-6, 4e-6])
    assert b / a == pytest.approx(2.0, rel=1e-12)
    assert bottom_layer_attenuation(2 * np.pi / 0.5, 50.0, 1e-6) < 1e-30
    with pytest.raises(ValueError):
        bottom_layer_attenuation(omega, 0.5, -1e-6)


def test_check_prints_the_wall_viscositys_bottom_damping():
    """`sphsim check` on a wave case with the artificial viscosity on the walls names its
    nominal no-slip nu = alpha h c0 / 8 and Hunt's loss a wave length; with wall_factor 0
    it says nothing."""
    from sphsim.config import load_case
    from sphsim.estimate import estimate
    from tests.conftest import CASES
    sets = ["solver.dx=0.02", "physics.viscosity.wall_factor=1"]
    case = load_case(CASES / "wave_tank_shallow.yaml", sets)
    note = [n for n in estimate(case).notes if n.startswith("artificial viscosity on the walls")]
    nu = 0.01 * 1.7 * 0.02 * 10.0 * np.sqrt(G * 0.5) / 8.0
    wm_k = 0.6 / 0.5
    loss = 1.0 - np.exp(-bottom_layer_attenuation(float(omega_from_k(wm_k, 0.5, G)), 0.5, nu, G)
                        * 2 * np.pi / wm_k)
    assert len(note) == 1
    assert f"nu = {nu:.2g} m^2/s" in note[0] and f"{loss:.1%}" in note[0]
    case0 = load_case(CASES / "wave_tank_shallow.yaml", ["solver.dx=0.02"])
    assert not [n for n in estimate(case0).notes if n.startswith("artificial viscosity")]
