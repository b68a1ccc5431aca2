"""Settling: a damped pre-run before t = 0 that lets the particles leave the initial lattice for
the discrete equilibrium of the SPH operators (dynamic relaxation).

A lattice filled with the hydrostatic density is not at rest in SPH: where the kernel is
truncated (the free surface, and most of all the corners where it meets a wall) the pressure
gradient and gravity do not balance particle by particle, and WCSPH's still water starts with a
transient (0.75% of sqrt(g d) at the top corners of cases/hydrostatic.yaml at dx = 0.025 m, t =
0.12 s, 1.45% at the coarsest dx = 0.125 m; `docs/validation/stability.md`). With
`solver.settle_time: T` the solver runs for T with every fluid velocity multiplied by exp(-dt /
tau) after each step (tau = T / 5), the boundaries held at their t = 0 positions; then the
velocities are set to zero, the clock to t = 0, and the run starts from the settled positions
and densities. Outputs start at t = 0; nothing of the pre-run is written. Relaxation before the
run is how SPHinXsys prepares its particles (particle relaxation) and how DualSPHysics users
start still-water cases; it changes the initial state, not the equations, so results with and
without it are comparable only after the transient.
"""

from __future__ import annotations

import math

import numpy as np

from .health import Diagnosis
from .particles import FLUID
from .solvers.isph import SolverDiverged

DAMPING_FRACTION = 5.0  # tau = settle_time / DAMPING_FRACTION


def settle(state, solver, case) -> int:
    """Run the damped pre-run in place; returns the number of steps it took. Raises
    SolverDiverged with a diagnosis when the state stops being finite."""
    so = case.solver
    T = so.settle_time
    if T <= 0:
        return 0
    parts = state.particles
    motions = getattr(solver, "motions", None)
    solver.attach_motions(None)
    tau = T / DAMPING_FRACTION
    t_start, step_start = state.t, state.step
    dt = solver.stable_dt(parts, so)
    steps = 0
    fluid = parts.kind == FLUID
    while state.t - t_start < T - 1e-12:
        solver.step(state, dt)
        steps += 1
        fluid = parts.kind == FLUID
        f = math.exp(-dt / tau)
        for a in (parts.u, parts.v, parts.u1, parts.v1):
            a[fluid] *= f
        if steps % so.check_every == 0 and not (np.all(np.isfinite(parts.x[fluid]))
                                                and np.all(np.isfinite(parts.u[fluid]))):
            raise SolverDiverged(Diagnosis(
                "the state became non-finite while settling (solver.settle_time)", state.t,
                state.step, [], "lower solver.cfl or shorten solver.settle_time"))
        dt = min(solver.stable_dt(parts, so), 1.1 * dt)
    for a in (parts.u, parts.v, parts.u1, parts.v1, parts.ax, parts.ay):
        a[fluid] = 0.0
    state.t, state.step = t_start, step_start
    solver.attach_motions(motions)
    solver.after_settle(state)
    return steps
