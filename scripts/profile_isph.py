"""Per-phase cost of the ISPH step on a case: median over steps of each phase's wall time, in
ms per step and ns per particle, so that changes to one phase can be told from the machine's
noise (the loop total varies by 10-20% from run to run on a shared 2-core machine; the
per-step medians by a few per cent).

Usage: python scripts/profile_isph.py [--case cases/wave_tank.yaml] [--dx 0.01] [--steps 40]
       [--threads 2] [--set KEY=VALUE ...] [--resume RESULT.nc] [--amg KIND] [--rtol R]
       [--refresh on|off] [--blocks K]

The first steps of a run (still water, a fresh AMG hierarchy) are cheaper than those of a
developed flow; --resume RESULT.nc profiles from the checkpoint of an earlier run instead (the
case and --set overrides must describe the scene of that run; its solver options and the
version that wrote it may differ: the copy's resume key is set to this case's; the files are
copied, not changed);
--amg, --rtol, --refresh and --blocks switch the pressure solver's preconditioner, tolerance,
Galerkin refresh and smoother blocks (solver.isph.smoother_blocks) after the resume
(solver.isph options cannot change on a resume).
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))


def _rekey(src, dst, case):
    """Copy a checkpoint, its resume key set to this case's: the profile starts from the
    particle state whatever solver options (or schema version, whose new keys change the key)
    wrote it; the case and --set overrides must still describe the same scene."""
    from sphsim.simulation import _resume_key
    with np.load(src, allow_pickle=False) as z:
        data = {k: z[k] for k in z.files}
    data["meta_resume_key"] = np.asarray(_resume_key(case))
    with open(dst, "wb") as f:
        np.savez(f, **data)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--case", default=str(ROOT / "cases" / "wave_tank.yaml"))
    ap.add_argument("--dx", type=float, default=0.01)
    ap.add_argument("--steps", type=int, default=40)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--set", action="append", default=[])
    ap.add_argument("--resume", default=None, help="result file whose checkpoint to start from")
    ap.add_argument("--amg", default=None, choices=["smoothed_aggregation", "ruge_stuben", "none"])
    ap.add_argument("--rtol", type=float, default=None)
    ap.add_argument("--refresh", choices=["on", "off"], default=None)
    ap.add_argument("--blocks", type=int, default=None)
    a = ap.parse_args(argv)
    import shutil

    import numba

    from sphsim.config import load_case
    from sphsim.simulation import Simulation
    numba.set_num_threads(a.threads)
    with tempfile.TemporaryDirectory() as tmp:
        case = load_case(a.case, ["solver.scheme=isph", f"solver.dx={a.dx}",
                                  f"output.path={Path(tmp) / 'p.nc'}",
                                  "output.snapshot_interval=1e9", "output.series_interval=1e9",
                                  "solver.end_time=1e9"] + a.set)
        if a.resume:
            shutil.copy(a.resume, Path(tmp) / "p.nc")
            _rekey(a.resume + ".ckpt.npz", Path(tmp) / "p.nc.ckpt.npz", case)
            sim = Simulation(case, resume=True)
            st, so = sim.state, sim.solver
        else:
            sim = Simulation(case, overwrite=True)
            st, so = sim.state, sim.solver
            so.prepare(st)
            st.dt = so.stable_dt(st.particles, case.solver)
        if a.amg:
            so.pressure.kind, so.pressure.M = a.amg, None
        if a.rtol:
            so.pressure.rtol = a.rtol
        if a.refresh:
            so.pressure.refresh = a.refresh == "on"
        if a.blocks:
            so.pressure.blocks, so.pressure.M = a.blocks, None
        so.step(st, st.dt)
        rows = []
        t0_sim = st.t
        st0 = dict(so.pressure.stats)
        for _ in range(a.steps):
            before = dict(so.timers)
            t0 = time.perf_counter()
            dt = st.dt
            so.step(st, dt)
            st.dt = min(so.stable_dt(st.particles, case.solver), 1.1 * dt)
            total = time.perf_counter() - t0
            rows.append({**{k: so.timers[k] - before[k] for k in so.timers}, "step": total})
        n = st.particles.n
        st1 = so.pressure.stats
        solver_line = (f"  CG iterations {(st1['total_iterations'] - st0['total_iterations']) / a.steps:.1f}"
                       f" a step; {st1['rebuilds'] - st0['rebuilds']} AMG builds, "
                       f"{st1['refreshes'] - st0['refreshes']} refreshes")
    print(f"{Path(a.case).name} dx={a.dx} threads={a.threads} amg={so.pressure.kind} "
          f"rtol={so.pressure.rtol:g} refresh={so.pressure.refresh}: {n} "
          f"particles, {a.steps} steps "
          f"from t = {t0_sim:.3g} s; per step: median (mean, which counts the occasional AMG "
          f"rebuild)")
    for k in rows[0]:
        v = np.median([r[k] for r in rows])
        mu = np.mean([r[k] for r in rows])
        print(f"  {k:13s} {1e3 * v:8.2f} ms ({1e3 * mu:8.2f})  {1e9 * v / n:8.1f} ns/particle")
    print(solver_line)


if __name__ == "__main__":
    main()
