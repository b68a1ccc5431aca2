"""Free-surface detection, three criteria on the same neighbour loop (seed §2; issue 4):

- arc method (Dilts 2000; Haque & Dilts 2007): each particle i carries a circle of radius R;
  a neighbour j at distance d < 2R covers the arc of that circle inside j's own circle,
  centred on the direction to j with half-width acos(d / 2R). A particle whose circle is not
  fully covered by the arcs of its neighbours (fluid and wall alike) is on the free surface.
- divergence of position: div r_i = -sum_j V_j x_ij . grad_i W_ij, 2 in full support in 2D;
  surface where it falls below `div_threshold` (1.5, Lee et al. 2008).
- density (kernel sum): sum_j V_j W_ij (self included) below `sum_threshold` (0.9).
The arc method finds a gap of any width, so it flags exactly the particles with open space
next to them; the two integral criteria depend on thresholds. The arc radius R is the particle
spacing dx: on the test shapes (tests/test_free_surface.py) R = dx keeps precision 100% and
recall >= 99% with the particles jittered by up to 0.2 dx, while R = 1.2 dx lets neighbours
close gaps above surface particles (recall down to 96%).

A cheap test runs first: it marks the 64 equal sectors of the circle that the arcs cover for
certain (angles from polynomial approximations, each arc narrowed by more than their error);
only where a sector is left open does the exact interval test decide, so the flags are those
of the exact test.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numba as nb
import numpy as np

from ..kernels import kernel_id, kernel_w
from ..neighbours import pair_list
from ..particles import BOUNDARY, FLUID

MAX_ARCS = 256


@nb.njit(cache=True)
def _arcs_cover(starts, ends, n, eps):
    """Whether the arcs [starts[k], ends[k]] (radians, any range, width < 2 pi) cover the circle."""
    if n == 0:
        return False
    two_pi = 2.0 * math.pi
    s = np.empty(2 * n)
    e = np.empty(2 * n)
    m = 0
    for k in range(n):
        a = starts[k] % two_pi
        b = a + (ends[k] - starts[k])
        if b > two_pi:
            s[m] = a; e[m] = two_pi; m += 1
            s[m] = 0.0; e[m] = b - two_pi; m += 1
        else:
            s[m] = a; e[m] = b; m += 1
    order = np.argsort(s[:m])
    reach = 0.0
    for k in range(m):
        i = order[k]
        if s[i] > reach + eps:
            return False
        if e[i] > reach:
            reach = e[i]
    return reach >= two_pi - eps


NBINS = 64
FULL_MASK = np.uint64(0xFFFFFFFFFFFFFFFF)


@nb.njit(cache=True, inline="always")
def _bins_inside(a, b):
    """Bit mask of the NBINS equal sectors of the circle that lie wholly inside the arc [a, b]
    (radians, width < 2 pi): a cheap, conservative cover test. When the arcs' sectors fill the
    mask the circle is covered for certain; otherwise the exact test decides. The sectors
    k0 .. k1 - 1 form a run of set bits rotated to k0, built without a loop."""
    two_pi = 2.0 * math.pi
    per_rad = NBINS / two_pi
    # a lies in (-2 pi, 2 pi) (theta - half, |theta| <= pi, 0 < half < pi / 2): one add
    # instead of a % two_pi, whose fmod cost more than the rest of this test together. Products
    # where the exact test would divide: this mask only has to be conservative, and a rounding
    # of 1e-16 is far inside the margins (1e-12 here, ARC_MARGIN on each arc)
    am = a + two_pi if a < 0.0 else a
    k0 = int(math.ceil(am * per_rad - 1e-12))
    k1 = int(math.floor((am + (b - a)) * per_rad + 1e-12))
    count = k1 - k0
    if count <= 0:
        return np.uint64(0)
    if count >= NBINS:
        return FULL_MASK
    run = (np.uint64(1) << np.uint64(count)) - np.uint64(1)
    s = k0 % NBINS
    if s == 0:
        return run
    return (run << np.uint64(s)) | (run >> np.uint64(NBINS - s))


ARC_MARGIN = 0.01  # radians; above the error bounds of _fast_atan2 (0.0039) + _fast_acos (7e-5)


@nb.njit(cache=True, inline="always")
def _fast_atan2(y, x):
    """atan2 to within 0.0039 rad, without a libm call: atan z ~ z pi/4 + 0.273 z (1 - z) on
    [0, 1] (Rajan et al. 2006), then the octant."""
    ax = abs(x)
    ay = abs(y)
    if ax == 0.0 and ay == 0.0:
        return 0.0
    if ax >= ay:
        z = ay / ax
        a = z * (0.25 * math.pi + 0.273 * (1.0 - z))
    else:
        z = ax / ay
        a = 0.5 * math.pi - z * (0.25 * math.pi + 0.273 * (1.0 - z))
    if x < 0.0:
        a = math.pi - a
    if y < 0.0:
        a = -a
    return a


@nb.njit(cache=True, inline="always")
def _fast_acos(t):
    """acos t for 0 <= t <= 1 to within 7e-5 rad (Abramowitz & Stegun 4.4.45)."""
    return math.sqrt(1.0 - t) * (1.5707288 + t * (-0.2121144 + t * (0.0742610 - 0.0187293 * t)))


@nb.njit(cache=True)
def _exact_arc_test(i, x, y, start, jj, reach2, radius):
    """1 when the arcs of i's neighbours leave part of its circle uncovered (free surface)."""
    starts = np.empty(MAX_ARCS)
    ends = np.empty(MAX_ARCS)
    na = 0
    for k in range(start[i], start[i + 1]):
        j = jj[k]
        dx = x[i] - x[j]
        dy = y[i] - y[j]
        r2 = dx * dx + dy * dy
        if r2 >= reach2 or na >= MAX_ARCS:
            continue
        r = r2 ** 0.5
        if r == 0.0:
            return 0
        theta = math.atan2(-dy, -dx)
        half = math.acos(r / (2.0 * radius))
        starts[na] = theta - half
        ends[na] = theta + half
        na += 1
    return 0 if _arcs_cover(starts, ends, na, 1e-9) else 1


@lru_cache(maxsize=None)
def make_free_surface(kernel: str):
    K = kernel_id(kernel)

    @nb.njit(cache=True, parallel=True)
    def free_surface(x, y, vol, kind, start, jj, pw, pf, h, radius, arc, div, ksum, gcx,
                     gcy):
        """Per fluid particle, over the pairs (start, jj, pw, pf) of neighbours.pair_list:
        arc[i] (1 on the surface), div[i] (div r), ksum[i] (sum V W) and its gradient
        (gcx[i], gcy[i]), which points into the fluid at the surface; vol = m / rho."""
        n = x.size
        reach2 = min(4.0 * radius * radius, 4.0 * h * h)
        w_self = kernel_w(0.0, h, K)
        inv_2r = 0.5 / radius  # the mask's own tolerance covers the rounding (_bins_inside)
        for i in nb.prange(n):
            arc[i] = 0
            div[i] = 0.0
            ksum[i] = 0.0
            gcx[i] = 0.0
            gcy[i] = 0.0
            if kind[i] != FLUID:
                continue
            mask = np.uint64(0)
            dv = 0.0
            gx = 0.0
            gy = 0.0
            ks = vol[i] * w_self
            for k in range(start[i], start[i + 1]):
                j = jj[k]
                dx = x[i] - x[j]
                dy = y[i] - y[j]
                r2 = dx * dx + dy * dy
                vj = vol[j]
                F = pf[k]
                dv -= vj * r2 * F
                gx += vj * F * dx
                gy += vj * F * dy
                ks += vj * pw[k]
                if r2 < reach2:
                    if r2 == 0.0:
                        mask = FULL_MASK
                    else:
                        theta = _fast_atan2(-dy, -dx)
                        half = _fast_acos(r2 ** 0.5 * inv_2r) - ARC_MARGIN
                        if half > 0.0:
                            mask |= _bins_inside(theta - half, theta + half)
            if mask != FULL_MASK:
                arc[i] = _exact_arc_test(i, x, y, start, jj, reach2, radius)
            div[i] = dv
            ksum[i] = ks
            gcx[i] = gx
            gcy[i] = gy

    return free_surface


def detect(parts, cell, cell_start, grid, h, kernel, radius, div_threshold=1.5,
           sum_threshold=0.9):
    """Boolean surface flags of the three criteria for the (cell-sorted) particles; `radius`
    is the arc radius R (the particle spacing dx)."""
    n = parts.n
    arc = np.zeros(n, np.int8)
    div = np.zeros(n)
    ksum = np.zeros(n)
    pr = pair_list(parts.x, parts.y, cell, cell_start, grid, h, kernel)
    make_free_surface(kernel)(parts.x, parts.y, parts.m / parts.rho, parts.kind, *pr, h, radius,
                              arc, div, ksum, np.zeros(n), np.zeros(n))
    fluid = parts.kind == FLUID
    return {"arc": fluid & (arc == 1), "divergence": fluid & (div < div_threshold),
            "density": fluid & (ksum < sum_threshold)}


@nb.njit(cache=True, parallel=True)
def near_surface(x, y, kind, surface, start, jj, out):
    """out[i] = 1 for fluid particles within 2h of a free-surface particle (or on it), over
    the pairs (start, jj) of neighbours.pair_list."""
    for i in nb.prange(x.size):
        out[i] = 0
        if kind[i] != FLUID:
            continue
        if surface[i]:
            out[i] = 1
            continue
        for k in range(start[i], start[i + 1]):
            if surface[jj[k]]:
                out[i] = 1
                break


@nb.njit(cache=True, parallel=True)
def dry_walls(x, y, kind, surface, start, jj, ux, uy, margin, out):
    """out[i] = 1 for boundary particles above the water line: touching a free-surface
    particle and higher (along the unit vector (ux, uy) against gravity) than every fluid
    particle within 2h (the pairs (start, jj) of neighbours.pair_list) by more than `margin`.
    The pressure that the wall model extends into
    such a particle from the fluid below is rho g (y_f - y_w) < 0: a suction that holds the
    contact line to the wall and pulls on the body; air is there, so it takes p = 0. A
    downward-facing wall (a body's bottom) has fluid only below it but no free surface
    within 2h, and a wall beside the water line is level with the surface particle it
    touches: both stay wet."""
    for i in nb.prange(x.size):
        out[i] = 0
        if kind[i] != BOUNDARY:
            continue
        hi = x[i] * ux + y[i] * uy
        top = -1e300
        wet_surface = False
        for k in range(start[i], start[i + 1]):
            j = jj[k]
            if kind[j] != FLUID:
                continue
            hj = x[j] * ux + y[j] * uy
            if hj > top:
                top = hj
            if surface[j]:
                wet_surface = True
        if wet_surface and hi > top + margin:
            out[i] = 1
