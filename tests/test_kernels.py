"""Kernels: unit integral, odd gradient summing to zero on a full lattice, dW/dr consistent."""

import math

import numpy as np
import pytest
from scipy.integrate import quad

from sphsim.kernels import KERNELS, SUPPORT


@pytest.mark.parametrize("name", sorted(KERNELS))
@pytest.mark.parametrize("h", [0.013, 0.5, 2.0])
def test_kernel_integrates_to_one(name, h):
    w, _ = KERNELS[name]
    val, _ = quad(lambda r: 2 * math.pi * r * w(r, h), 0, SUPPORT * h, epsabs=1e-13)
    assert abs(val - 1.0) < 1e-10


@pytest.mark.parametrize("name", sorted(KERNELS))
def test_dwdr_is_derivative_and_vanishes_at_support(name):
    w, dw = KERNELS[name]
    h = 0.7
    for r in np.linspace(0.01, 1.99 * h, 37):
        e = 1e-6
        num = (w(r + e, h) - w(r - e, h)) / (2 * e)
        assert abs(num - dw(r, h)) < 1e-6 * max(1.0, abs(dw(r, h)))
    assert w(SUPPORT * h, h) == 0.0 and dw(SUPPORT * h, h) == 0.0
    assert abs(w(SUPPORT * h * (1 - 1e-9), h)) < 1e-12


def _grad(dw, dx, dy, h):
    r = np.hypot(dx, dy)
    F = np.array([dw(ri, h) / ri if ri > 0 else 0.0 for ri in r])
    return dx * F, dy * F


@pytest.mark.parametrize("name", sorted(KERNELS))
def test_gradient_odd_and_zero_sum_on_lattice(name):
    _, dw = KERNELS[name]
    dx, h = 0.01, 0.013
    k = np.arange(-4, 5)
    X, Y = np.meshgrid(k * dx, k * dx)
    X, Y = X.ravel(), Y.ravel()
    gx, gy = _grad(dw, X, Y, h)
    gxm, gym = _grad(dw, -X, -Y, h)
    np.testing.assert_allclose(gxm, -gx, atol=1e-12)
    np.testing.assert_allclose(gym, -gy, atol=1e-12)
    assert abs(gx.sum()) < 1e-9 * np.abs(gx).sum()
    assert abs(gy.sum()) < 1e-9 * np.abs(gy).sum()
    assert np.abs(gx).sum() > 0


@pytest.mark.parametrize("name", sorted(KERNELS))
def test_f_is_dwdr_over_r(name):
    """kernel_f(r) = W'(r) / r to round-off over the support, 0 from 2h on, finite at r = 0."""
    from sphsim.kernels import kernel_dwdr, kernel_f, kernel_id
    k = kernel_id(name)
    h = 0.013
    for r in np.linspace(1e-4 * h, 2.2 * h, 101):
        f, ref = kernel_f(r, h, k), kernel_dwdr(r, h, k) / r
        assert abs(f - ref) <= 1e-13 * abs(kernel_f(1e-4 * h, h, k)), r
    assert kernel_f(2.0 * h, h, k) == 0.0 and math.isfinite(kernel_f(0.0, h, k))
