"""Storage for the large arrays a solver makes afresh at every step, handed out again once
nothing refers to them any more.

Fresh pages cost far more than the writes into them: the kernel faults and zeroes each one
on first touch, and on a virtual machine that hands freed memory back to its host (as this
project's does) the host faults them again. At 10^6 particles the ISPH pressure matrix (37
million entries, 450 MB) took 1.8 s a step to fill in fresh arrays and 0.11-0.15 s in arrays
filled before (docs/validation/scaling.md, session 20). `neighbours.PairBuffer` does the same
for the pair lists, whose life is one build; a pressure matrix lives on in the AMG hierarchy
for one or more steps, so this pool reuses an array only once no matrix, view or hierarchy
holds it."""
from __future__ import annotations

import sys

import numpy as np

KEEP = 4
"""Arrays kept per name; past that (every kept one still in use) an array is made and not kept."""


class ArrayPool:
    """`take(name, size, dtype)`: an array of `size` elements (a view of a kept one, contents
    undefined) that stays valid while anything refers to it. Each name (a matrix's "indices",
    its "data") has arrays of its own, so that a small request does not tie up a large
    array."""

    def __init__(self):
        self.kept: dict[str, list[np.ndarray]] = {}

    @staticmethod
    def _free(kept: list, k: int) -> bool:
        # every view made from a kept array, and every object holding one, refers to it
        # (numpy views keep the array that owns the memory as their base); with nothing else
        # the count is the pool's list and getrefcount's own argument
        return sys.getrefcount(kept[k]) <= 2

    def take(self, name: str, size: int, dtype) -> np.ndarray:
        dtype = np.dtype(dtype)
        kept = self.kept.setdefault(name, [])
        for k in range(len(kept)):
            if kept[k].dtype == dtype and kept[k].size >= size and self._free(kept, k):
                return kept[k][:size]
        for k in range(len(kept)):  # a free array too small (or of another type): let it go
            if self._free(kept, k):
                del kept[k]
                break
        fresh = np.empty(size + size // 8 + 64, dtype)
        if len(kept) < KEEP:
            kept.append(fresh)
        return fresh[:size]
