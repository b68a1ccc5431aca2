"""Smoothing kernels with support 2h and their 2D normalisation.

- quartic: Liu & Liu (2003), the seed paper's kernel (used there with h = 1.3 dx),
  W = 15/(7 pi h^2) (2/3 - 9/8 R^2 + 19/24 R^3 - 5/32 R^4), R = r/h <= 2.
- wendland: Wendland C2 (Wendland 1995; Dehnen & Aly 2012),
  W = 7/(4 pi h^2) (1 - R/2)^4 (2R + 1), R <= 2.

Each kernel is a pair of scalar numba functions w(r, h) and dwdr(r, h). The interaction loops
call `kernel_w(r, h, K)` and `kernel_dwdr(r, h, K)` with the integer `K = kernel_id(name)`
frozen in their closure, so the branch folds away at compile time and the compiled loops can
be cached: numba's on-disk cache keys a closure by its captured values, and a captured
dispatcher (a function) pickles differently in every process (numba issue #6264), which made
each process compile every loop again and the cache grow without bound.
"""

import math

import numba as nb

SUPPORT = 2.0  # kernel support radius in units of h


@nb.njit(cache=True, inline="always")
def w_quartic(r, h):
    R = r / h
    if R >= 2.0:
        return 0.0
    return 15.0 / (7.0 * math.pi * h * h) * (2.0 / 3.0 - 9.0 / 8.0 * R * R + 19.0 / 24.0 * R**3
                                              - 5.0 / 32.0 * R**4)


@nb.njit(cache=True, inline="always")
def dwdr_quartic(r, h):
    R = r / h
    if R >= 2.0:
        return 0.0
    return 15.0 / (7.0 * math.pi * h**3) * (-9.0 / 4.0 * R + 19.0 / 8.0 * R * R - 5.0 / 8.0 * R**3)


@nb.njit(cache=True, inline="always")
def f_quartic(r, h):
    """dW/dr / r, as the pair loops use it (grad_i W_ij = x_ij W'(r) / r), without the
    division by r: finite at r = 0, where the gradient x_ij f is zero."""
    R = r / h
    if R >= 2.0:
        return 0.0
    return 15.0 / (7.0 * math.pi * h**4) * (-9.0 / 4.0 + 19.0 / 8.0 * R - 5.0 / 8.0 * R * R)


@nb.njit(cache=True, inline="always")
def w_wendland(r, h):
    R = r / h
    if R >= 2.0:
        return 0.0
    a = 1.0 - 0.5 * R
    return 7.0 / (4.0 * math.pi * h * h) * a**4 * (2.0 * R + 1.0)


@nb.njit(cache=True, inline="always")
def dwdr_wendland(r, h):
    R = r / h
    if R >= 2.0:
        return 0.0
    a = 1.0 - 0.5 * R
    return 7.0 / (4.0 * math.pi * h**3) * (-5.0 * R) * a**3


@nb.njit(cache=True, inline="always")
def f_wendland(r, h):
    """dW/dr / r (see f_quartic)."""
    R = r / h
    if R >= 2.0:
        return 0.0
    a = 1.0 - 0.5 * R
    return 7.0 / (4.0 * math.pi * h**4) * (-5.0) * a**3


KERNELS = {
    "quartic": (w_quartic, dwdr_quartic),
    "wendland": (w_wendland, dwdr_wendland),
}


KERNEL_IDS = {"quartic": 0, "wendland": 1}


@nb.njit(cache=True, inline="always")
def kernel_w(r, h, k):
    """W(r) of kernel number k (KERNEL_IDS)."""
    if k == 0:
        return w_quartic(r, h)
    return w_wendland(r, h)


@nb.njit(cache=True, inline="always")
def kernel_dwdr(r, h, k):
    """dW/dr of kernel number k (KERNEL_IDS)."""
    if k == 0:
        return dwdr_quartic(r, h)
    return dwdr_wendland(r, h)


@nb.njit(cache=True, inline="always")
def kernel_f(r, h, k):
    """dW/dr / r of kernel number k (KERNEL_IDS): one division fewer a pair than
    kernel_dwdr(r) / r, and 0 * finite instead of 0 / 0 for coincident particles."""
    if k == 0:
        return f_quartic(r, h)
    return f_wendland(r, h)


def kernel_id(name: str) -> int:
    """The integer that selects the named kernel in kernel_w / kernel_dwdr."""
    get_kernel(name)
    return KERNEL_IDS[name]


def get_kernel(name: str):
    """(w, dwdr) numba functions of the named kernel."""
    try:
        return KERNELS[name]
    except KeyError:
        raise ValueError(f"unknown kernel '{name}', expected one of {sorted(KERNELS)}") from None
