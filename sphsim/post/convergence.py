"""Resolution studies: observed order, Richardson extrapolation and the grid convergence index.

From one quantity computed at three resolutions with a constant refinement ratio r (dx, dx/r,
dx/r^2) this gives the order p the results show, the value extrapolated to dx -> 0 and the
fine result's numerical uncertainty, following the procedure of Celik et al. (2008, "Procedure
for estimation and reporting of uncertainty due to discretization in CFD applications", ASME
J. Fluids Eng. 130, 078001) after Roache (1998): with e21 = f2 - f1 and e32 = f3 - f2
(f1 the finest),

    p = |ln|e32 / e21|| / ln r,   f_ext = (r^p f1 - f2) / (r^p - 1),
    GCI_fine = 1.25 |f1 - f2| / (r^p - 1)   (absolute, in the quantity's units).

The GCI is given as an absolute band rather than Celik's relative one because the sway
coefficients pass through zero (a22' at high omega'), where a relative band means nothing.
When e32 / e21 < 0 the convergence is oscillatory, and when |e32| <= |e21| the differences
do not shrink with refinement ("diverging"): no extrapolation is made; when the
observed order falls outside [p_min, p_max] the three results are not in the asymptotic range
and the extrapolation is flagged (it is still returned, for the reader to judge).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

SAFETY = 1.25


@dataclass(frozen=True)
class Richardson:
    """The outcome of a three-resolution study of one quantity."""

    fine: float
    order: float
    extrapolated: float
    gci: float
    status: str  # monotone, oscillatory, diverging, converged (no change), outside [p_min, p_max]

    @property
    def usable(self) -> bool:
        return self.status in ("monotone", "converged")


def richardson(coarse: float, medium: float, fine: float, ratio: float = 2.0,
               p_min: float = 0.5, p_max: float = 4.0) -> Richardson:
    """Observed order, extrapolated value and GCI of f at dx (coarse), dx/r, dx/r^2 (fine)."""
    if ratio <= 1.0:
        raise ValueError(f"refinement ratio must exceed 1, got {ratio}")
    e21 = medium - fine
    e32 = coarse - medium
    if e21 == 0.0:
        return Richardson(fine, math.nan, fine, 0.0, "converged")
    if e32 / e21 < 0.0:
        return Richardson(fine, math.nan, math.nan, math.nan, "oscillatory")
    if abs(e32) <= abs(e21):
        return Richardson(fine, math.nan, math.nan, math.nan, "diverging")
    p = math.log(abs(e32 / e21)) / math.log(ratio)
    rp = ratio ** p
    ext = (rp * fine - medium) / (rp - 1.0)
    gci = SAFETY * abs(e21) / (rp - 1.0)
    status = "monotone" if p_min <= p <= p_max else f"outside [{p_min:g}, {p_max:g}]"
    return Richardson(fine, p, ext, gci, status)
