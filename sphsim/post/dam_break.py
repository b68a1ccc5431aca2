"""Dam-break surge front against Martin & Moyce (1952).

Z = x_front / a against T = t sqrt(2 g / a) (n^2 = 2: column height 2a). The simulated front
(the foremost fluid particle, recorded during the run) is interpolated at each experimental T;
the table gives the relative error there, both as is and with the experimental time shifted by
GATE_SHIFT: the experiment's gate took a finite time to open, so an instantly released column
runs ahead of it; the shift of T by about +0.175 is the one commonly applied (noted with the
reference data, after the PySPH and DualSPHysics validations).
"""

from __future__ import annotations

import numpy as np

from .reference import martin_moyce_front

GATE_SHIFT = 0.175


def front_comparison(res, t_max_nondim: float | None = None) -> dict:
    case = res.case
    a = case.reference.column_width
    if a is None:
        a = max(b.x[1] for b in case.fluid) - min(b.x[0] for b in case.fluid)
    if "front_x" not in res.series:
        raise ValueError("the result has no surge front series (set probes.surge_front: true)")
    g = case.g
    t = res.series["time"].values
    xf = res.series["front_x"].values
    ok = np.isfinite(xf)
    t, xf = t[ok], xf[ok]
    T_sim = t * np.sqrt(2 * g / a)
    Z_sim = xf / a
    T_ref, Z_ref, source = martin_moyce_front()
    use = (T_ref <= T_sim.max() + 1e-9) & (Z_ref < case.domain.length / a)  # front not past the wall
    if t_max_nondim is not None:
        use &= T_ref <= t_max_nondim + 1e-9
    T_ref, Z_ref = T_ref[use], Z_ref[use]
    Z_at = np.interp(T_ref, T_sim, Z_sim)
    rel = (Z_at - Z_ref) / Z_ref
    Z_shift = np.interp(T_ref - GATE_SHIFT, T_sim, Z_sim)
    rel_shift = (Z_shift - Z_ref) / Z_ref
    return {
        "case": case.name, "dx": case.solver.dx, "column_width": a, "reference": source,
        "T": T_ref.tolist(), "Z_reference": Z_ref.tolist(), "Z_sim": Z_at.tolist(),
        "relative_error": rel.tolist(),
        "max_abs_relative_error": float(np.max(np.abs(rel))) if rel.size else float("nan"),
        "mean_abs_relative_error": float(np.mean(np.abs(rel))) if rel.size else float("nan"),
        "gate_shift": GATE_SHIFT, "Z_sim_gate_shifted": Z_shift.tolist(),
        "relative_error_gate_shifted": rel_shift.tolist(),
        "max_abs_relative_error_gate_shifted": float(np.max(np.abs(rel_shift))) if rel.size
        else float("nan"),
        "T_max": float(T_ref.max()) if T_ref.size else float("nan"),
        "sim_T": T_sim.tolist(), "sim_Z": Z_sim.tolist(),
    }


def plot_front(cmp: dict, path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(cmp["sim_T"], cmp["sim_Z"], "-", label=f"sphsim (dx = {cmp['dx']:g} m)")
    ax.plot(np.asarray(cmp["sim_T"]) + cmp["gate_shift"], cmp["sim_Z"], "--", alpha=0.7,
            label=f"sphsim, T + {cmp['gate_shift']} (gate opening)")
    ax.plot(cmp["T"], cmp["Z_reference"], "o", mfc="none", label="Martin & Moyce (1952)")
    ax.set_xlabel(r"$T = t\sqrt{2g/a}$")
    ax.set_ylabel(r"$Z = x_{front}/a$")
    ax.set_title(f"{cmp['case']}: surge front (max error {100 * cmp['max_abs_relative_error']:.1f}%)")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
