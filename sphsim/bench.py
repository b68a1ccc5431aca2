"""`sphsim bench`: steps/s and particle-steps/s of the solver step on a case, JIT time apart.

The output schedule is switched off (one snapshot at the start and the end) so the figure is
the cost of the step itself: neighbour binning, wall pressure, rates, integration.
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

import numba


def run_bench(case_path, steps: int, threads: list[int], overrides: list[str]) -> list[str]:
    from .config import load_case
    from .simulation import Simulation

    out = []
    with tempfile.TemporaryDirectory() as tmp:
        for n in threads:
            if n > numba.config.NUMBA_NUM_THREADS:
                out.append(f"threads={n}: skipped, only {numba.config.NUMBA_NUM_THREADS} available")
                continue
            numba.set_num_threads(n)
            case = load_case(case_path, list(overrides) + [
                f"output.path={Path(tmp) / f'bench{n}.nc'}", "output.snapshot_interval=1e9",
                "output.series_interval=1e9", "solver.end_time=1e9"])
            sim = Simulation(case, overwrite=True)
            st = sim.state
            t0 = time.perf_counter()
            sim.solver.prepare(st)
            st.dt = sim.solver.stable_dt(st.particles, case.solver)
            sim.solver.step(st, st.dt)
            jit = time.perf_counter() - t0
            for k in sim.solver.timers:
                sim.solver.timers[k] = 0.0
            t0 = time.perf_counter()
            for _ in range(steps):
                dt = st.dt
                sim.solver.step(st, dt)
                st.dt = min(sim.solver.stable_dt(st.particles, case.solver), 1.1 * dt)
            wall = time.perf_counter() - t0
            npart = st.particles.n
            fe = sim.solver.force_evaluations_per_step
            phases = ", ".join(f"{k} {100 * v / wall:.0f}%" for k, v in sim.solver.timers.items())
            out.append(f"threads={n}: {npart} particles, {steps} steps in {wall:.2f} s: "
                       f"{steps / wall:.1f} steps/s, {npart * steps / wall:.3g} particle-steps/s, "
                       f"{fe} force evaluation(s)/step ({fe * steps / wall:.1f} evaluations/s); "
                       f"JIT + first step {jit:.1f} s; t reached {st.t:.4g} s; phases: {phases}")
    return out
