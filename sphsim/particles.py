"""Particle arrays: one float64 array per field, kept apart from the algorithms that use them."""

from __future__ import annotations

from dataclasses import dataclass, field

import numba as nb
import numpy as np

FLUID = 0
BOUNDARY = 1
LOST = 2  # left the domain: excluded from every interaction, still counted in the mass
KIND_NAMES = {FLUID: "fluid", BOUNDARY: "boundary", LOST: "lost"}


@dataclass
class Particles:
    """Structure of arrays for all particles (fluid and boundary).

    Positions x, y [m], velocities u, v [m/s], density rho [kg/m^3], pressure p [Pa], mass m [kg],
    the rates ax, ay [m/s^2] and drho [kg/m^3/s] of the last force evaluation, the previous
    time level u1, v1, rho1 (for multi-level integrators), the reference
    position x0, y0 of boundary particles (their prescribed motion is a displacement from it),
    the boundary acceleration bax, bay, the kind (FLUID, BOUNDARY, LOST), the tag (index into
    `tags`) and the original index `id`, so that reordered arrays can be mapped back.
    """

    x: np.ndarray
    y: np.ndarray
    u: np.ndarray
    v: np.ndarray
    rho: np.ndarray
    p: np.ndarray
    m: np.ndarray
    ax: np.ndarray
    ay: np.ndarray
    drho: np.ndarray
    u1: np.ndarray
    v1: np.ndarray
    rho1: np.ndarray
    x0: np.ndarray
    y0: np.ndarray
    bax: np.ndarray
    bay: np.ndarray
    kind: np.ndarray
    tag: np.ndarray
    id: np.ndarray
    tags: list[str] = field(default_factory=list)

    ARRAYS = ("x", "y", "u", "v", "rho", "p", "m", "ax", "ay", "drho", "u1", "v1", "rho1", "x0", "y0", "bax", "bay",
              "kind", "tag", "id")

    @classmethod
    def create(cls, x, y, kind, tag, m, rho, tags):
        n = len(x)
        z = lambda: np.zeros(n)
        x = np.ascontiguousarray(x, dtype=np.float64)
        y = np.ascontiguousarray(y, dtype=np.float64)
        return cls(x=x, y=y, u=z(), v=z(), rho=np.asarray(rho, dtype=np.float64).copy(), p=z(),
                   m=np.asarray(m, dtype=np.float64).copy(), ax=z(), ay=z(), drho=z(),
                   u1=z(), v1=z(), rho1=np.asarray(rho, dtype=np.float64).copy(),
                   x0=x.copy(), y0=y.copy(), bax=z(), bay=z(),
                   kind=np.asarray(kind, dtype=np.int8).copy(),
                   tag=np.asarray(tag, dtype=np.int16).copy(),
                   id=np.arange(n, dtype=np.int64), tags=list(tags))

    @property
    def n(self) -> int:
        return self.x.size

    def count(self, kind: int) -> int:
        return int(np.count_nonzero(self.kind == kind))

    def reorder(self, perm: np.ndarray) -> None:
        """Permute every array by `perm` (new[i] = old[perm[i]]), into fresh arrays."""
        for name in self.ARRAYS:
            a = getattr(self, name)
            out = np.empty_like(a)
            _take_into(a, perm, out)
            setattr(self, name, out)

    def state(self) -> dict[str, np.ndarray]:
        """Every array, for checkpoints (float64 where the array is float)."""
        return {name: getattr(self, name) for name in self.ARRAYS}

    @classmethod
    def from_state(cls, arrays: dict, tags: list[str]) -> "Particles":
        return cls(**{name: np.array(arrays[name]) for name in cls.ARRAYS}, tags=list(tags))

    def by_id(self) -> np.ndarray:
        """Permutation that puts the arrays back in original (id) order."""
        return np.argsort(self.id, kind="stable")


@nb.njit(cache=True, parallel=True)
def _take_into(a, perm, out):
    """out[i] = a[perm[i]] on all threads (numpy's take runs on one: the 20 arrays of the
    dam break's 23,018 particles took 0.73 ms a step on one or two threads)."""
    for i in nb.prange(perm.size):
        out[i] = a[perm[i]]
