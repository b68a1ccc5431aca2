"""Sway added mass and damping of a rectangle in water of finite depth, by matched eigenfunction
expansions (Black, Mei & Bray 1971; Mei, Stiassnie & Yue 2005, ch. 7; the sway problem of
Zheng, You & Shen 2004): the second potential-flow reference beside the deep-water Frank panel
method (sphsim/potential.py).

Why: the sway tanks are sized to a depth of L / 2 (sphsim/sway.py), so the deep-water reference
holds only up to the depth's own effect, which issue 5 asks to state; and an independent method
checks the panel method, with no irregular frequencies of its own.

The sway potential is odd in x. Outside the body (x > B / 2) it is a sum of the outgoing wave
and the evanescent modes cos(kappa_n (z + h)), kappa_n tan(kappa_n h) = -K with K = omega^2 / g
(kappa_0 = -i k, k tanh(k h) = K); in the gap under the body (depth d = h - T) a sum of
x / (B / 2) and sinh(lambda_m x) cos(lambda_m (z + h)), lambda_m = m pi / d. Continuity of the
potential across the gap and of the normal velocity over the whole depth (1 on the body's side)
give one linear system for the outer amplitudes. Convergence with the number of modes is slow
(the corner's singular velocity): 100 against 400 modes move a' and b' by 0.1-0.3%.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.optimize import brentq

from .theory import wavenumber


def _evanescent(K: float, depth: float, n: int) -> np.ndarray:
    """The first n roots of kappa tan(kappa h) = -K, one in each ((j - 1/2) pi / h, j pi / h)."""
    out = np.empty(n)
    for j in range(1, n + 1):
        lo, hi = (j - 0.5) * math.pi / depth, j * math.pi / depth
        eps = 1e-12 * hi
        out[j - 1] = brentq(lambda q: q * math.sin(q * depth) + K * math.cos(q * depth),
                            lo + eps, hi - eps)
    return out


def _solve(beam: float, draft: float, depth: float, omega: float, g: float, modes: int):
    """The outer amplitudes and their modes (module docstring), per unit sway velocity."""
    if not (beam > 0 and draft > 0 and depth > draft and omega > 0 and modes >= 2):
        raise ValueError("need beam, draft, omega > 0, depth > draft and at least 2 modes")
    half, h = 0.5 * beam, depth
    d = h - draft
    K = omega * omega / g
    k = float(wavenumber(omega, h, g))
    kap = np.concatenate([[-1j * k], _evanescent(K, h, modes - 1)]).astype(complex)
    lam = np.arange(max(2, int(round(modes * d / h))) + 1) * math.pi / d
    norm = h / 2 + np.sin(2 * kap * h) / (4 * kap)
    side = (np.sin(kap * h) - np.sin(kap * d)) / kap  # int over the body's side of cos kappa (z+h)
    KK, LL = np.meshgrid(kap, lam, indexing="ij")
    with np.errstate(divide="ignore", invalid="ignore"):
        cross = np.where(LL == 0, np.sin(KK * d) / KK,
                         0.5 * np.sin((KK - LL) * d) / (KK - LL)
                         + 0.5 * np.sin((KK + LL) * d) / (KK + LL))  # int over the gap
    gap_norm = np.full(lam.size, d / 2)
    gap_norm[0] = d
    dx_gap = np.empty(lam.size)  # x-derivative of each gap mode at x = B / 2, per amplitude
    dx_gap[0] = 1.0 / half
    dx_gap[1:] = lam[1:] / np.tanh(lam[1:] * half)
    system = -np.diag(kap * norm) - (cross * (dx_gap / gap_norm)) @ cross.T
    amp = np.linalg.solve(system, side)
    gap = (amp @ cross) / gap_norm  # the gap modes' amplitudes, each 1 at x = B / 2
    return {"k": k, "kap": kap, "lam": lam, "norm": norm, "side": side, "amp": amp, "gap": gap}


def rectangle_sway(beam: float, draft: float, depth: float, omega: float, g: float = 9.81,
                   rho: float = 1.0, modes: int = 400) -> dict:
    """a22, b22 (per unit length, density rho) of a rectangle B x T swaying in depth h > T,
    with the primed values of Vugts (1968) and b22 also from the radiated waves' energy flux."""
    s = _solve(beam, draft, depth, omega, g, modes)
    amp, side, norm, k = s["amp"], s["side"], s["norm"], s["k"]
    integral = np.sum(amp * side)  # int of the potential over one side, per unit velocity
    a22 = -2.0 * rho * integral.real
    b22 = -2.0 * rho * omega * integral.imag
    b_energy = 2.0 * rho * omega * k * abs(amp[0]) ** 2 * norm[0].real
    area = beam * draft
    sc = math.sqrt(beam / (2 * g))
    return {"omega": omega, "omega_prime": omega * sc, "depth": depth, "kh": k * depth,
            "a22": a22, "b22": b22, "a22_prime": a22 / (rho * area),
            "b22_prime": b22 / (rho * area) * sc, "b22_prime_energy": b_energy / (rho * area) * sc,
            "modes": modes}


def rectangle_sway_field(beam: float, draft: float, depth: float, omega: float, x, y,
                         g: float = 9.81, modes: int = 400) -> np.ndarray:
    """phi per unit sway velocity at fluid points (x, y) in body-centred axes (y up from the
    still level, -depth <= y <= 0; beside the body |x| >= B / 2, or in the gap under it), in
    the convention of potential.field_potential: with the body at A sin(omega t),
    p = rho A omega^2 (Re phi sin omega t - Im phi cos omega t), so a22 = -rho int Re phi n_x ds.
    What scripts/sway_near_field.py sets beside a run in a tank of this depth."""
    s = _solve(beam, draft, depth, omega, g, modes)
    half, h = 0.5 * beam, depth
    x = np.atleast_1d(np.asarray(x, float))
    y = np.broadcast_to(np.asarray(y, float), x.shape)
    z = y + h  # height above the bed
    ax = np.abs(x)
    sign = np.sign(x)
    out = np.empty(x.shape, complex)
    outer = ax >= half
    if outer.any():
        kap = s["kap"][None, :]
        modes_x = np.exp(-kap * (ax[outer, None] - half))
        out[outer] = sign[outer] * np.sum(s["amp"][None, :] * np.cos(kap * z[outer, None])
                                          * modes_x, axis=1)
    inner = ~outer
    if inner.any():
        if np.any(z[inner] > h - draft + 1e-9 * h):
            raise ValueError("points with |x| < B / 2 must lie under the body")
        lam = s["lam"][None, 1:]
        xi = x[inner, None]
        ratio = ((np.exp(lam * (xi - half)) - np.exp(-lam * (xi + half)))
                 / (1.0 - np.exp(-2.0 * lam * half)))  # sinh(lam x) / sinh(lam B / 2)
        out[inner] = (s["gap"][0] * x[inner] / half
                      + np.sum(s["gap"][None, 1:] * ratio * np.cos(lam * z[inner, None]), axis=1))
    return out


def rectangle_sway_transient(beam: float, draft: float, depth: float, omega: float,
                             ramp_time: float, t_end: float, g: float = 9.81,
                             modes: int = 40, frequencies: int = 60,
                             samples_per_period: int = 100):
    """(t, F): the linear potential-flow force per unit length and density on the rectangle moved
    from rest by x(t) = r(t) sin(omega t), sphsim's ramped sway (sphsim/motion.py ramp), over
    0 <= t <= t_end, in an unbounded tank of this depth: the start-up transient included, the
    tank's ends and damping layers left out. Fourier synthesis F = ifft(H X) with the frequency
    response H(w) = w^2 a22(w) - i w b22(w) of `rectangle_sway` (Cummins 1962: the same force as
    the impulse-response convolution), a22 and b22 as cubic splines through `frequencies` points
    over (0, 3 omega], a22 held at its last value above and b22 zero (fitted over the sway
    window, a' and b' against the steady values at the same modes move by 0.01% or less from 40
    to 240 points or 20 to 40 modes); the motion is held to 1.5 t_end + 20 periods and tapered
    off, and the record padded to eight times that, so that neither the taper nor the
    transform's periodicity reaches t_end. Fitted over postprocess's window it tells how much of what a run
    reads is the transient and not the steady coefficients (docs/validation/sway.md, session 32)."""
    from scipy.interpolate import CubicSpline

    from .motion import ramp

    P = 2 * math.pi / omega
    dt = P / samples_per_period
    hold = 1.5 * t_end + 20 * P
    n = int(math.ceil(8 * (hold + 4 * P) / dt))
    n += n % 2
    t = np.arange(n) * dt
    r = np.array([ramp(tt, ramp_time)[0] for tt in t[t < hold + 4 * P]])
    r = np.concatenate([r, np.zeros(n - r.size)])
    off = (t >= hold) & (t < hold + 4 * P)
    r[off] *= 0.5 * (1.0 + np.cos(math.pi * (t[off] - hold) / (4 * P)))
    x = r * np.sin(omega * t)
    w = 2 * math.pi * np.fft.rfftfreq(n, dt)
    grid = np.linspace(3.0 * omega / frequencies, 3.0 * omega, frequencies)
    coeff = [rectangle_sway(beam, draft, depth, wg, g, 1.0, modes) for wg in grid]
    inside = w <= grid[-1]
    a = np.full(w.shape, coeff[-1]["a22"])
    b = np.zeros(w.shape)
    a[inside] = CubicSpline(grid, [c["a22"] for c in coeff])(w[inside])
    b[inside] = CubicSpline(grid, [c["b22"] for c in coeff])(w[inside])
    F = np.fft.irfft((a * w**2 - 1j * b * w) * np.fft.rfft(x), n)
    keep = t <= t_end + 1e-12 * t_end
    return t[keep], F[keep]
