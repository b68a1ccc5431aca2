"""Published reference data shipped in sphsim/data (copied from the shared reference set)."""

from __future__ import annotations

from importlib import resources

import numpy as np


def _read(name):
    text = resources.files("sphsim").joinpath("data", name).read_text()
    lines = [l for l in text.splitlines() if l and not l.startswith("#")]
    header = lines[0].split(",")
    rows = [l.split(",") for l in lines[1:]]
    source = text.splitlines()[0].lstrip("# ")
    return header, rows, source


def martin_moyce_front():
    """Martin & Moyce (1952) surge front for n^2 = 2 (column height 2a): (T, Z, source),
    T = t sqrt(2 g / a), Z = x_front / a (Table 2 series)."""
    header, rows, source = _read("martin_moyce1952_front_and_height.csv")
    T = np.array([float(r[1]) for r in rows if r[0] == "MM_n2=2_front_T_Z"])
    Z = np.array([float(r[2]) for r in rows if r[0] == "MM_n2=2_front_T_Z"])
    return T, Z, source


def vugts_circle(quantity: str, kind: str = "experimental"):
    """Vugts (1968), half-immersed circle: (w', value, source) of `quantity` ('axx' sway added
    mass a', 'bxx' sway damping b', ...) for kind 'experimental' or 'analytical'."""
    header, rows, source = _read("vugts1968_circle_experimental_and_theory.csv")
    import csv
    sel = [r for r in csv.reader([",".join(r) for r in rows]) if r[0] == quantity and r[2] == kind]
    return (np.array([float(r[3]) for r in sel]), np.array([float(r[4]) for r in sel]), source)
