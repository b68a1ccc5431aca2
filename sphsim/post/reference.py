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
