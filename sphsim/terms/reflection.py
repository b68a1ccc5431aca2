"""Last-resort wall safeguard of ISPH: a fluid particle that ends a step inside a fixed solid
(the tank walls, fixed boxes) is put back a small margin inside the fluid across the face it
crossed least deeply, and its velocity into that face is removed; one behind the piston
wavemaker's face is put back in front of it and given at least the piston's velocity.

ISPH's wall particles take part in the pressure solve under a Neumann condition, so at an
impact the wall pressure is an average of its neighbours' and lower than the peak in the first
fluid row; in a tank corner that row can then be pushed into the wall (seen on the dam break
at dx = 0.02 m when the front hits the far wall). At the piston the same happens where a
steep crest runs up its face: the surface particles there carry p = 0, the face advancing into
them meets no pressure, and one that falls behind the face stays trapped among the piston's
particles (the ISPH steep-wave run of the stability suite, H/L = 0.06 at dx = 0.02 m: one
particle about a spacing behind the face from t = 9 s to the end; docs/validation/stability.md,
its notes). The particles put back are counted in the
time series (`particles_reflected`), so a run that leans on the safeguard shows it."""

import numba as nb

from ..particles import FLUID


@nb.njit(cache=True)
def reflect_out_of_solids(x, y, u, v, kind, boxes, margin):
    """boxes: (k, 4) array of (x0, x1, y0, y1), infinite extents allowed. Returns the count."""
    count = 0
    for i in range(x.size):
        if kind[i] != FLUID:
            continue
        for b in range(boxes.shape[0]):
            x0, x1, y0, y1 = boxes[b, 0], boxes[b, 1], boxes[b, 2], boxes[b, 3]
            if not (x[i] > x0 and x[i] < x1 and y[i] > y0 and y[i] < y1):
                continue
            d = (x[i] - x0, x1 - x[i], y[i] - y0, y1 - y[i])
            k = 0
            for q in range(1, 4):
                if d[q] < d[k]:
                    k = q
            if k == 0:
                x[i] = x0 - margin
                if u[i] > 0.0:
                    u[i] = 0.0
            elif k == 1:
                x[i] = x1 + margin
                if u[i] < 0.0:
                    u[i] = 0.0
            elif k == 2:
                y[i] = y0 - margin
                if v[i] > 0.0:
                    v[i] = 0.0
            else:
                y[i] = y1 + margin
                if v[i] < 0.0:
                    v[i] = 0.0
            count += 1
    return count


@nb.njit(cache=True)
def reflect_from_piston(x, u, kind, face, speed, margin):
    """Fluid particles behind the piston's face x = `face` (the half-plane x < face, moving at
    `speed`) put `margin` in front of it, their horizontal velocity raised to the piston's
    where it was lower. Returns the count."""
    count = 0
    for i in range(x.size):
        if kind[i] == FLUID and x[i] < face:
            x[i] = face + margin
            if u[i] < speed:
                u[i] = speed
            count += 1
    return count
