"""Still water against p = rho0 g (H - y).

Two measures, both averaged over the second half of the run (after settling):
- wall loads (needs probes.boundary_forces): the mean bottom pressure |F_y(bottom)| / L and the
  force on each side wall against rho0 g H^2 / 2;
- particle pressure of the lowest fluid row (y < dx) against rho0 g (H - y) at its height.
  This one carries the lattice error of the SPH gradient: on a square lattice with h = 1.3 dx
  the quartic kernel's moment sum_j V_j x_ji (dW/dx)_ij is 0.9775, not 1, so the pressure that
  holds the fluid up is a few per cent above rho0 g (H - y).
"""

from __future__ import annotations

import numpy as np


def hydrostatic_comparison(res) -> dict:
    case = res.case
    rho0, g, dx = case.physics.rho0, case.g, case.solver.dx
    H = max(b.y[1] for b in case.fluid)
    L = case.domain.length
    snaps = res.snapshots
    nt = snaps.sizes["time"]
    ratios, vmax = [], 0.0
    for k in range(nt // 2, nt):
        s = snaps.isel(time=k)
        fluid = s["kind"].values == 0
        y = s["y"].values[fluid].astype(float)
        p = s["p"].values[fluid].astype(float)
        bottom = y < dx
        ratios.append(p[bottom].mean() / (rho0 * g * (H - y[bottom].mean())))
        u = s["u"].values[fluid].astype(float)
        v = s["v"].values[fluid].astype(float)
        vmax = max(vmax, float(np.sqrt(u**2 + v**2).max()))
    out = {
        "case": case.name, "dx": dx, "window": [float(snaps["time"][nt // 2]),
                                                float(snaps["time"][-1])],
        "particle_bottom_pressure_ratio": float(np.mean(ratios)),
        "particle_bottom_pressure_ratio_std": float(np.std(ratios)),
        "max_velocity_over_sqrt_gH": vmax / np.sqrt(g * H),
    }
    ser = res.series
    n = ser.sizes["row"]
    half = slice(n // 2, n)
    if "force_pressure_y_bottom" in ser:
        fy = ser["force_pressure_y_bottom"].values[half] + ser["force_viscous_y_bottom"].values[half]
        out["wall_bottom_pressure_ratio"] = float(-fy.mean() / L / (rho0 * g * H))
        out["wall_bottom_pressure_ratio_std"] = float(fy.std() / L / (rho0 * g * H))
    for side, sign in (("left", -1.0), ("right", 1.0)):
        key = f"force_pressure_x_{side}"
        if key in ser:
            fx = ser[key].values[half]
            out[f"wall_{side}_force_ratio"] = float(sign * fx.mean() / (0.5 * rho0 * g * H**2))
    return out
