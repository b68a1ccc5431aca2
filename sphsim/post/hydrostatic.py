"""Still water: pressure against p = rho0 g (H - y), at the last snapshot.

The bottom pressure is the mean over the fluid particles of the lowest lattice row (y < dx),
compared with rho0 g (H - y) at their mean height, H the initial fluid depth.
"""

from __future__ import annotations

import numpy as np


def hydrostatic_comparison(res) -> dict:
    case = res.case
    s = res.snapshots.isel(time=-1)
    kind = s["kind"].values
    fluid = kind == 0
    y = s["y"].values[fluid].astype(float)
    p = s["p"].values[fluid].astype(float)
    H = max(b.y[1] for b in case.fluid)
    rho0, g, dx = case.physics.rho0, case.g, case.solver.dx
    theory = rho0 * g * (H - y)
    bottom = y < dx
    pb = float(p[bottom].mean())
    pb_th = float(rho0 * g * (H - y[bottom].mean()))
    deep = y < 0.9 * H
    rms = float(np.sqrt(np.mean((p[deep] - theory[deep]) ** 2)) / (rho0 * g * H))
    u = s["u"].values[fluid].astype(float)
    v = s["v"].values[fluid].astype(float)
    vmax = float(np.sqrt(u**2 + v**2).max())
    return {
        "case": case.name, "dx": dx, "time": float(s["time"].values),
        "bottom_pressure": pb, "bottom_pressure_theory": pb_th,
        "bottom_relative_error": (pb - pb_th) / pb_th,
        "rms_pressure_error_over_rho_g_H": rms,
        "max_velocity": vmax, "max_velocity_over_sqrt_gH": vmax / np.sqrt(g * H),
        "y_min": float(y.min()),
    }
