"""The WCSPH rates loop, which visits each pair once and gives both particles their parts
(solvers/wcsph.py make_rates), against a brute-force gather over all pairs written here from
the equations (seed eqs. 6-7, Monaghan 1992, Morris 1997, Molteni & Colagrossi 2009,
Fourtakis 2019, the hydrostatic split and the body force of terms/boundary_force.py)."""

import numba
import numpy as np
import pytest

from sphsim.kernels import get_kernel
from sphsim.neighbours import Grid, bin_particles, row_strips, strip_groups
from sphsim.particles import BOUNDARY, FLUID, LOST
from sphsim.solvers.wcsph import make_rates

DX = 0.01
H = 1.3 * DX
RHO0, C0, GAMMA = 1000.0, 20.0, 7.0
B = RHO0 * C0**2 / GAMMA
G = (0.3, -9.81)
LEVEL, ONSET = 0.2, 4 * H
RG = RHO0 * 9.81


def _scene(seed):
    """A jittered fluid block in three layers of wall particles below, right and above (so that
    the loop meets boundary particles both as the first and as the second of a pair), uneven
    masses, random fields, two particles LOST; sorted by cell as the solver keeps them."""
    rng = np.random.default_rng(seed)
    fx, fy = np.meshgrid(np.arange(0.5, 30) * DX, np.arange(0.5, 20) * DX)
    bx, by = np.meshgrid(np.arange(-2.5, 33) * DX, -np.arange(0.5, 3) * DX)
    rx, ry = np.meshgrid(np.arange(30.5, 33) * DX, np.arange(0.5, 23) * DX)  # right wall
    lx, ly = np.meshgrid(np.arange(0.5, 30) * DX, np.arange(20.5, 23) * DX)  # lid
    bx, by = np.concatenate([bx.ravel(), rx.ravel(), lx.ravel()]), np.concatenate(
        [by.ravel(), ry.ravel(), ly.ravel()])
    x = np.concatenate([fx.ravel() + 0.2 * DX * rng.uniform(-1, 1, fx.size), bx])
    y = np.concatenate([fy.ravel() + 0.2 * DX * rng.uniform(-1, 1, fx.size), by])
    kind = np.concatenate([np.full(fx.size, FLUID), np.full(bx.size, BOUNDARY)]).astype(np.int8)
    kind[[7, 311]] = LOST
    n = x.size
    g = Grid.around(-0.05, 0.35, -0.05, 0.25, 2 * H)
    perm, cs, cell, _ = bin_particles(x, y, kind != LOST, g.xmin, g.ymin, g.size, g.nx, g.ny)
    f = dict(x=x, y=y, kind=kind, u=rng.normal(0, 0.1, n), v=rng.normal(0, 0.1, n),
             rho=RHO0 * (1 + 0.01 * rng.uniform(-1, 1, n)), p=rng.uniform(-200, 2000, n),
             m=RHO0 * DX**2 * (1 + 0.1 * rng.uniform(-1, 1, n)))
    f = {k: np.ascontiguousarray(a[perm]) for k, a in f.items()}
    return f, g, cs, cell


def _p_ref(y):
    """The split's reference pressure and its depth derivative (terms/momentum.split_pressure)."""
    d = LEVEL - y
    pr = np.where(d >= ONSET, RG * (d - 0.5 * ONSET), RG * d**2 / (2 * ONSET))
    dpr = np.where(d >= ONSET, RG, RG * d / ONSET)
    return np.where(d > 0, pr, 0.0), np.where(d > 0, dpr, 0.0)


def _brute(f, visc, diff, hydro, split, alpha, alpha_w, nu, delta):
    x, y, u, v, rho, p, m, kind = (f[k] for k in ("x", "y", "u", "v", "rho", "p", "m", "kind"))
    w, dwdr = get_kernel("quartic")
    act = kind != LOST
    dx = x[:, None] - x[None, :]
    dy = y[:, None] - y[None, :]
    r2 = dx**2 + dy**2
    near = (r2 < 4 * H * H) & act[:, None] & act[None, :]
    np.fill_diagonal(near, False)
    r = np.sqrt(r2)
    F = np.where(near, np.vectorize(lambda s: dwdr(s, H) / s if s > 0 else 0.0)(r), 0.0)
    gwx, gwy = dx * F, dy * F
    uij = u[:, None] - u[None, :]
    vij = v[:, None] - v[None, :]
    fl = kind == FLUID
    both = fl[:, None] & fl[None, :]
    pq = p - _p_ref(y)[0] if split else p
    pr = pq / rho**2
    eta2 = 0.01 * H * H
    s = -(pr[:, None] + pr[None, :])
    if visc == "artificial":
        vr = uij * dx + vij * dy
        a = np.where(both, alpha, alpha_w)
        rho_bar = 0.5 * (rho[:, None] + rho[None, :])
        s_v = np.where(vr < 0, a * C0 * H * vr / (r2 + eta2) / rho_bar, 0.0)
    else:
        s_v = np.zeros_like(s)
    mj = m[None, :]
    ax = G[0] + np.sum(near * mj * (s + s_v) * gwx, axis=1)
    ay = G[1] + np.sum(near * mj * (s + s_v) * gwy, axis=1)
    if visc == "laminar":
        q = 4 * nu * r2 * F / ((rho[:, None] + rho[None, :]) * (r2 + eta2))
        ax += np.sum(near * mj * q * uij, axis=1)
        ay += np.sum(near * mj * q * vij, axis=1)
    if split:
        ay += _p_ref(y)[1] / rho
    vol = m / rho
    drho = rho * np.sum(near * vol[None, :] * (uij * gwx + vij * gwy), axis=1)
    if diff:
        dh = -RHO0**2 / (GAMMA * B) * (G[0] * dx + G[1] * dy) if hydro else 0.0
        psi = 2 * (rho[None, :] - rho[:, None] - dh) * (-r2 * F) / (r2 + eta2)
        drho += delta * H * C0 * np.sum(near * both * psi * vol[None, :], axis=1)
    out = dict(ax=np.where(fl, ax, 0.0), ay=np.where(fl, ay, 0.0), drho=np.where(fl, drho, 0.0))
    bw = (kind == BOUNDARY)[:, None] & fl[None, :] & near
    pb = p / rho**2
    pd = (p - RG * np.maximum(LEVEL - y, 0.0)) / rho**2
    mm = m[:, None] * m[None, :] * bw
    sb = -(pb[:, None] + pb[None, :])
    sd = -(pd[:, None] + pd[None, :])
    out.update(px=np.sum(mm * sb * gwx, 1), py=np.sum(mm * sb * gwy, 1),
               dx=np.sum(mm * sd * gwx, 1), dy=np.sum(mm * sd * gwy, 1),
               vx=np.sum(mm * s_v * gwx, 1), vy=np.sum(mm * s_v * gwy, 1))
    if visc == "laminar":
        out["vx"] = out["vx"] + np.sum(mm * q * uij, 1)
        out["vy"] = out["vy"] + np.sum(mm * q * vij, 1)
    return out


def _loop(f, g, cs, cell, visc, diff, hydro, split, alpha, alpha_w, nu, delta):
    n = f["x"].size
    rates = make_rates("quartic", visc, diff, hydro, True, split)
    pq = f["p"] - _p_ref(f["y"])[0] if split else f["p"]
    o = {k: np.full(n, np.nan) for k in ("ax", "ay", "drho", "px", "py", "vx", "vy", "dx", "dy")}
    rates(f["x"], f["y"], f["u"], f["v"], f["rho"], f["p"], pq, f["m"], f["kind"], cell, cs, g.nx,
          g.ny, H, C0, alpha, alpha_w, nu, delta, G[0], G[1], RHO0, B, GAMMA, LEVEL, RG, ONSET,
          o["ax"], o["ay"], o["drho"], o["px"], o["py"], o["vx"], o["vy"], o["dx"], o["dy"],
          np.empty(n), np.empty(n), np.empty(n), np.empty(n), numba.get_num_threads())
    return o


# each viscosity model, diffusion with and without its hydrostatic part, split on and off
OPTIONS = [("artificial", True, True, False), ("laminar", True, False, True),
           ("none", False, False, False)]


@pytest.mark.parametrize("visc, diff, hydro, split", OPTIONS)
def test_pair_once_loop_matches_a_brute_force_gather(visc, diff, hydro, split):
    """Accelerations, density rates and the three parts of the body force agree with the
    brute-force sums to 1e-12 of each field's scale, for every option set that changes the
    pair terms (LOST particles and uneven masses included)."""
    f, g, cs, cell = _scene(3)
    args = (visc, diff, hydro, split, 0.05, 0.3, 1e-3, 0.1)
    got, ref = _loop(f, g, cs, cell, *args), _brute(f, *args)
    for k in ref:
        scale = np.abs(ref[k]).max()
        assert scale > 0 or k in ("vx", "vy")
        np.testing.assert_allclose(got[k], ref[k], rtol=0, atol=1e-12 * max(scale, 1.0), err_msg=k)


def test_pair_once_loop_is_the_same_on_one_and_two_threads():
    """The strips depend on the particles, not the thread count: the same bits on 1 and 2."""
    f, g, cs, cell = _scene(5)
    args = ("artificial", True, True, False, 0.05, 0.3, 0.0, 0.1)
    saved = numba.get_num_threads()
    try:
        numba.set_num_threads(1)
        one = _loop(f, g, cs, cell, *args)
        numba.set_num_threads(min(2, numba.config.NUMBA_NUM_THREADS))
        two = _loop(f, g, cs, cell, *args)
    finally:
        numba.set_num_threads(saved)
    for k in one:
        assert np.array_equal(one[k], two[k]), k


@pytest.mark.parametrize("nstrip", [1, 2, 7, 32, 500])
def test_row_strips_cover_the_rows_once_with_balanced_counts(nstrip):
    """Strips are consecutive runs of at least one interior row covering rows 1 .. ny - 2, and
    none holds more than a fair share plus one row's particles."""
    f, g, cs, cell = _scene(1)
    b = row_strips(cs, g.nx, g.ny, nstrip)
    assert b[0] == 1 and b[-1] == g.ny - 1 and np.all(np.diff(b) >= 1)
    assert b.size - 1 <= nstrip
    counts = np.array([cs[b[s + 1] * g.nx] - cs[b[s] * g.nx] for s in range(b.size - 1)])
    rows = np.diff(cs[np.arange(1, g.ny) * g.nx])
    assert counts.sum() == cs[(g.ny - 1) * g.nx] - cs[g.nx]
    assert counts.max() <= counts.sum() / nstrip + rows.max() + 1


@pytest.mark.parametrize("ngroup", [1, 2, 3, 8])
def test_strip_groups_split_each_colour_into_balanced_runs(ngroup):
    """Each colour's strips are cut into ngroup consecutive runs that cover them once, none
    holding more than its share plus one strip."""
    f, g, cs, cell = _scene(1)
    b = row_strips(cs, g.nx, g.ny, 16)
    for colour in range(2):
        ks = np.arange(colour, b.size - 1, 2)
        cnt = np.array([cs[b[s + 1] * g.nx] - cs[b[s] * g.nx] for s in ks])
        gr = strip_groups(b, cs, g.nx, colour, ngroup)
        assert gr.size == ngroup + 1 and gr[0] == 0 and gr[-1] == ks.size
        assert np.all(np.diff(gr) >= 0)
        per = np.array([cnt[gr[i]:gr[i + 1]].sum() for i in range(ngroup)])
        assert per.sum() == cnt.sum()
        assert per.max() <= cnt.sum() / ngroup + cnt.max()
