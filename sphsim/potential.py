"""2D potential-flow reference: sway added mass and damping of a floating section in deep water.

Frank's (1967) close-fit source method: constant-strength sources on straight panels of the
wetted contour, with the deep-water free-surface Green function (time factor e^{-i omega t},
nu = omega^2 / g, fluid in y < 0, source at (xi, eta)):

    G = ln r - ln r1 - 2 Re F(zeta) - 2 pi i exp(nu zeta),
    F(zeta) = exp(nu zeta) E1(nu zeta),  zeta = (y + eta) + i |x - xi|,

r the distance to the source and r1 to its image above the surface. The -2 Re F term is the
principal-value wave integral -2 PV int_0^inf e^{k(y+eta)} cos k(x - xi) / (k - nu) dk plus
2 pi e^{nu(y+eta)} sin nu|x - xi| (checked against quadrature in tests/test_potential.py); the
imaginary term makes the waves outgoing. The body condition dphi/dn = n_x (unit sway velocity,
n out of the body) gives sigma_i / 2 + (1 / 2 pi) sum_j sigma_j int_j dG/dn_i ds = n_x,i.

From phi = (1 / 2 pi) int sigma G ds on the body and the sway force F = -int p n_x ds,
a = -rho Re int phi n_x ds and b = -rho omega Im int phi n_x ds; b also follows from the
radiated waves, phi -> A+- exp(nu y + i nu |x|), as b = rho omega (|A+|^2 + |A-|^2) / 2, a
check of the solution. The radiated wave's elevation per unit sway amplitude (Vugts' wave
amplitude ratio) is omega^2 |A+-| / g, the same on both sides for a symmetric section.
Coefficients as Vugts (1968) gives them: a' = a / (rho A0),
b' = b / (rho A0) sqrt(B / 2g), omega' = omega sqrt(B / 2g), A0 the immersed area.

Irregular frequencies (where the source formulation has no unique solution) are marked, not
removed: for a rectangle of beam B and draft T the first is nu = (pi / B) coth(pi T / B)
(omega' = 1.31 for B/T = 2).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.special import exp1

GAUSS = np.polynomial.legendre.leggauss(8)
REFERENCE_PANELS = 120  # the panels of the reference postprocess and sphsim check give


@dataclass
class Section:
    """Wetted contour from the right waterline to the left one, below y = 0."""

    points: np.ndarray  # (N + 1, 2) panel ends
    beam: float
    area: float  # immersed area per unit length
    kind: str
    draft: float

    @property
    def n_panels(self) -> int:
        return self.points.shape[0] - 1


def circle(radius: float, n: int = 64) -> Section:
    """Half-immersed circle, panels of equal arc."""
    th = np.linspace(0.0, -math.pi, n + 1)
    pts = np.c_[radius * np.cos(th), radius * np.sin(th)]
    return Section(pts, 2 * radius, 0.5 * math.pi * radius**2, "circle", radius)


def rectangle(beam: float, draft: float, n: int = 60) -> Section:
    """Rectangle, panels refined toward the corners (cosine spacing on each side), about in
    proportion to the side lengths."""
    per = beam + 2 * draft
    ns = max(4, int(round(n * draft / per)))
    nb = max(4, n - 2 * ns)

    def cos_space(a, b, m):
        s = 0.5 * (1 - np.cos(np.linspace(0, math.pi, m + 1)))
        return a + (b - a) * s

    b2 = 0.5 * beam
    right = np.c_[np.full(ns + 1, b2), cos_space(0.0, -draft, ns)]
    bottom = np.c_[cos_space(b2, -b2, nb), np.full(nb + 1, -draft)]
    left = np.c_[np.full(ns + 1, -b2), cos_space(-draft, 0.0, ns)]
    pts = np.vstack([right, bottom[1:], left[1:]])
    return Section(pts, beam, beam * draft, "rectangle", draft)


def section(shape: str, beam: float, draft: float, n: int | None = None) -> Section:
    """The section of a sway case or a boundary: "circle" (half-immersed, diameter beam; its
    draft is beam / 2) or "rectangle"; n panels, or each shape's default."""
    kw = {} if n is None else {"n": n}
    return circle(0.5 * beam, **kw) if shape == "circle" else rectangle(beam, draft, **kw)


def _wave_part(dx, Y, nu):
    """W = -2 Re F(zeta) - 2 pi i exp(nu zeta) and its derivatives (dW/dx, dW/dY),
    zeta = Y + i |dx|, dx = x - xi."""
    X = np.abs(dx)
    zeta = Y + 1j * X
    z = nu * zeta
    F = np.exp(z) * exp1(z)
    e = np.exp(z)
    W = -2.0 * F.real - 2j * math.pi * e
    dF = nu * F - 1.0 / zeta
    dWdY = -2.0 * dF.real - 2j * math.pi * nu * e
    dWdX = 2.0 * dF.imag + 2.0 * math.pi * nu * e
    return W, np.sign(dx) * dWdX, dWdY


def solve(section: Section, omega: float, g: float = 9.81, rho: float = 1.0) -> dict:
    """Sway added mass and damping at frequency omega (deep water)."""
    nu = omega * omega / g
    P = section.points
    a, b = P[:-1], P[1:]
    L = np.hypot(*(b - a).T)
    t = (b - a) / L[:, None]
    nrm = np.c_[-t[:, 1], t[:, 0]]  # out of the body, into the fluid
    mid = 0.5 * (a + b)
    N = mid.shape[0]
    gx, gw = GAUSS
    # quadrature points of every panel: (N, q, 2), weights (N, q)
    q = a[:, None, :] + (0.5 * (gx[None, :, None] + 1.0)) * (b - a)[:, None, :]
    w = 0.5 * L[:, None] * gw[None, :]
    Xi = mid[:, None, None, 0] - q[None, :, :, 0]  # (field i, panel j, point)
    Yi = mid[:, None, None, 1] - q[None, :, :, 1]
    Ys = mid[:, None, None, 1] + q[None, :, :, 1]
    r2 = Xi**2 + Yi**2
    r12 = Xi**2 + Ys**2
    W, dWx, dWy = _wave_part(Xi, Ys, nu)
    ni = nrm[:, None, None, :]
    # G and dG/dn_i, quadrature everywhere except the Rankine term of the own panel
    G = 0.5 * np.log(r2) - 0.5 * np.log(r12) + W
    dGdn = ((Xi * ni[..., 0] + Yi * ni[..., 1]) / r2
            - (Xi * ni[..., 0] + Ys * ni[..., 1]) / r12 + dWx * ni[..., 0] + dWy * ni[..., 1])
    own = np.arange(N)
    G[own, own, :] -= 0.5 * np.log(r2[own, own, :])
    dGdn[own, own, :] -= ((Xi * ni[..., 0] + Yi * ni[..., 1]) / r2)[own, own, :]
    Gint = np.einsum("ijq,jq->ij", G, w)
    Gint[own, own] += L * (np.log(0.5 * L) - 1.0)  # int ln|s| ds over the own panel
    Dint = np.einsum("ijq,jq->ij", dGdn, w)  # own-panel Rankine part: zero on a straight panel
    A = 0.5 * np.eye(N) + Dint / (2 * math.pi)
    sigma = np.linalg.solve(A.astype(complex), nrm[:, 0].astype(complex))
    phi = Gint @ sigma / (2 * math.pi)
    I = np.sum(phi * nrm[:, 0] * L)
    a22 = -rho * I.real
    b22 = -rho * omega * I.imag
    # radiated waves: phi -> -i e^{nu y} e^{+- i nu x} sum sigma_j int e^{nu eta -+ i nu xi}
    ex = np.exp(nu * q[..., 1])
    Ap = -1j * np.sum(sigma[:, None] * ex * np.exp(-1j * nu * q[..., 0]) * w)
    Am = -1j * np.sum(sigma[:, None] * ex * np.exp(1j * nu * q[..., 0]) * w)
    b_energy = rho * omega * (abs(Ap) ** 2 + abs(Am) ** 2) / 2.0
    s = math.sqrt(section.beam / (2 * g))
    return {"omega": omega, "omega_prime": omega * s, "a22": a22, "b22": b22,
            "a22_prime": a22 / (rho * section.area), "b22_prime": b22 / (rho * section.area) * s,
            "b22_prime_energy": b_energy / (rho * section.area) * s,
            "wave_ratio": omega**2 * 0.5 * (abs(Ap) + abs(Am)) / g,
            "irregular": near_irregular(section, nu),
            "panels": {"mid": mid, "normal": nrm, "length": L, "phi": phi, "sigma": sigma,
                       "points": q, "weights": w}}


def field_potential(res: dict, x, y, g: float = 9.81) -> np.ndarray:
    """phi at fluid points (x, y <= 0, body-centred axes) of a `solve` result, per unit sway
    velocity: phi = (1 / 2 pi) int sigma G ds (module docstring). With the body at
    x_b = A sin(omega t), p = rho A omega^2 (Re phi sin omega t - Im phi cos omega t) and the
    free-surface elevation eta = p(y = 0) / (rho g): what `scripts/sway_near_field.py` sets
    beside a run's pressures and surface."""
    P = res["panels"]
    nu = res["omega"] ** 2 / g
    x = np.atleast_1d(np.asarray(x, float))
    y = np.broadcast_to(np.asarray(y, float), x.shape)
    q = P["points"]
    X = x[:, None, None] - q[None, :, :, 0]
    Yd = y[:, None, None] - q[None, :, :, 1]
    Ys = y[:, None, None] + q[None, :, :, 1]
    W, _, _ = _wave_part(X, Ys, nu)
    G = 0.5 * np.log(X**2 + Yd**2) - 0.5 * np.log(X**2 + Ys**2) + W
    return np.einsum("ijq,jq,j->i", G, P["weights"], P["sigma"]) / (2 * math.pi)


def irregular_frequencies(section: Section, g: float = 9.81, count: int = 3) -> list[float]:
    """omega' of the first irregular frequencies of a rectangle (interior Dirichlet problem
    with the free-surface condition on its lid); empty for other sections."""
    if section.kind != "rectangle":
        return []
    B, T = section.beam, section.draft
    out = []
    for m in range(1, count + 1):
        k = m * math.pi / B
        nu = k / math.tanh(k * T)
        out.append(math.sqrt(nu * g) * math.sqrt(B / (2 * g)))
    return out


def near_irregular(section: Section, nu: float, g: float = 9.81, width: float = 0.05) -> bool:
    """Whether nu lies within `width` (in omega') of an irregular frequency."""
    wp = math.sqrt(nu * g) * math.sqrt(section.beam / (2 * g))
    return any(abs(wp - f) < width for f in irregular_frequencies(section, g))


def curve(section: Section, omega_prime, g: float = 9.81) -> list[dict]:
    """a22', b22' over omega' values."""
    s = math.sqrt(section.beam / (2 * g))
    return [solve(section, wp / s, g) for wp in np.atleast_1d(omega_prime)]
