"""Kernel and smoothing length against wave decay: a short wave tank (cases/wave_tank.yaml
cut to 4.5 m, dx = 0.02, H/dx = 2.5, t = 5 s) run with each kernel set-up; the table gives the
first-harmonic wave height over 3.5 s <= t <= 5 s at the gauges x = 1.0, 1.5, 2.0 m (the
paddle face is at x = 0.04 m), against the target H = 0.05 m. About 6 minutes on two cores
(seven variants, three of them with the hydrostatic split).

    python scripts/kernel_waves.py [--post-only] [--only K ...]

`--only` re-runs the variants numbered K (0-based, in table order) and reads the others' results.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import xarray as xr

ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / "out" / "kernel_waves"
BASE = ["solver.dx=0.02", "solver.end_time=5", "domain.length=4.5", "fluid[0].x=[0,4.5]",
        "damping.length=1.5", "probes.gauges=[0.5,1.0,1.5,2.0]", "probes.points=[]"]
VARIANTS = {
    "quartic, h = 1.3 dx (seed)": ["solver.kernel=quartic", "solver.h_factor=1.3"],
    "quartic, h = 1.7 dx": ["solver.kernel=quartic", "solver.h_factor=1.7"],
    "wendland, h = 1.3 dx": ["solver.kernel=wendland", "solver.h_factor=1.3"],
    "wendland, h = 1.7 dx": ["solver.kernel=wendland", "solver.h_factor=1.7"],
    "quartic, h = 1.3 dx, hydrostatic split": ["solver.kernel=quartic", "solver.h_factor=1.3",
                                               "physics.hydrostatic_split=true"],
    "wendland, h = 1.3 dx, hydrostatic split": ["solver.kernel=wendland", "solver.h_factor=1.3",
                                                "physics.hydrostatic_split=true"],
    "wendland, h = 1.7 dx, hydrostatic split": ["solver.kernel=wendland", "solver.h_factor=1.7",
                                                "physics.hydrostatic_split=true"],
}


def main():
    sys.path.insert(0, str(ROOT))
    from sphsim.post.waves import harmonic_fit
    OUT.mkdir(parents=True, exist_ok=True)
    lines = ["| kernel | H(1.0 m) / H | H(1.5 m) / H | H(2.0 m) / H | wall time [s] |",
             "|---|---|---|---|---|"]
    only = None
    if "--only" in sys.argv:
        only = {int(a) for a in sys.argv[sys.argv.index("--only") + 1:] if a.isdigit()}
    for k, (name, extra) in enumerate(VARIANTS.items()):
        nc = OUT / f"v{k}.nc"
        if "--post-only" not in sys.argv and (only is None or k in only):
            args = [sys.executable, "-m", "sphsim.cli", "run", str(ROOT / "cases/wave_tank.yaml"),
                    "--overwrite", "--quiet", "--set", f"output.path={nc}"]
            for o in BASE + extra:
                args += ["--set", o]
            subprocess.run(args, check=True, capture_output=True)
        s = xr.open_dataset(nc, group="series")
        t = s["time"].values
        m = t >= 3.5
        hs = []
        for j in range(1, 4):
            _, a, b, _ = harmonic_fit(t[m], s[f"eta_{j}"].values[m], 2 * np.pi)
            hs.append(2 * np.hypot(a[0], b[0]) / 0.05)
        lines.append(f"| {name} | " + " | ".join(f"{h:.3f}" for h in hs)
                     + f" | {s['wall_time'].values[-1]:.0f} |")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
