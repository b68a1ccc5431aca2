"""The simulation loop: motions -> solver.step -> observers -> writers, with health checks.

dt is never clipped to land on an output or end time (outputs are taken at the first step at
or after their scheduled time, with the actual time recorded), so the trajectory does not
depend on the output schedule, and a run resumed from a checkpoint follows exactly the steps of
a run that never stopped.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from .config import Case, case_to_yaml
from .errors import CaseError
from .health import Diagnosis, HealthCheck
from .motion import Motions
from .output import ResultWriter, checkpoint_path, read_checkpoint, write_checkpoint
from .particles import BOUNDARY, Particles
from .probes import Observers
from .scene import build_scene
from .settle import settle
from .solvers import make_solver
from .solvers.isph import SolverDiverged

DT_GROWTH = 1.1  # dt may grow by at most this factor per step


@dataclass
class State:
    particles: Particles
    t: float = 0.0
    step: int = 0
    dt: float = 0.0


@dataclass
class RunResult:
    status: str  # finished | failed | interrupted
    path: str
    steps: int
    t: float
    wall: float
    startup: float
    n_particles: int
    n_fluid: int
    diagnosis: Diagnosis | None = None
    timers: dict = field(default_factory=dict)

    @property
    def steps_per_second(self) -> float:
        return self.steps / self.wall if self.wall > 0 else float("nan")


SOLVE_SETTINGS = ("amg", "smoother_blocks", "max_iterations", "rebuild", "rebuild_factor",
                  "rebuild_every", "refresh", "fine_update")
"""solver.isph keys that set how the pressure system is solved, not the system or its
tolerance: a run may be resumed with other values (another preconditioner after a failed
solve, as the diagnosis suggests; a setting that a newer sphsim adds)."""


def _resume_key(case: Case, solve_settings: bool = False) -> str:
    """What must match between a run and its resumption: all but the end time, the output
    schedule and the pressure solver's settings (SOLVE_SETTINGS). With `solve_settings`, the
    key of the checkpoints written before 081b3be, which kept those settings in."""
    d = case.model_dump(mode="json")
    d["solver"].pop("end_time")
    if not solve_settings:
        for k in SOLVE_SETTINGS:
            d["solver"]["isph"].pop(k, None)
    d.pop("output")
    return repr(d)


def initial_dt(case: Case, solver, parts) -> float:
    stable = solver.stable_dt(parts, case.solver)
    if case.solver.dt is None:
        return stable
    return case.solver.dt


def acoustic_dt_limit(case: Case) -> float:
    """The acoustic limit cfl h / c0 of a fluid at rest: the largest dt a case may fix."""
    return case.solver.cfl * case.h / case.c0


class Simulation:
    def __init__(self, case: Case, *, overwrite=False, resume=False, progress=None, log=None):
        self.case = case
        self.progress = progress
        self.log = log or (lambda msg: None)
        so = case.solver
        if so.scheme == "wcsph" and so.dt is not None and so.dt > 2.0 * acoustic_dt_limit(case):
            raise CaseError(f"solver.dt = {so.dt:g} s is more than twice the acoustic limit "
                            f"cfl h / c0 = {acoustic_dt_limit(case):.3g} s; the explicit scheme "
                            "would be unstable (remove solver.dt to use the adaptive step)",
                            path="solver.dt")
        self.scene = build_scene(case)
        self.solver = make_solver(case, self.scene)
        self.motions = Motions(self.scene.motions)
        self.solver.attach_motions(self.motions)
        self.observers = Observers(case, self.scene)
        self.ckpt_path = checkpoint_path(case.output.path)
        self.resumed = resume
        if resume:
            arrays, tags, meta = read_checkpoint(self.ckpt_path)
            if meta.get("resume_key") not in (_resume_key(case),
                                              _resume_key(case, solve_settings=True)):
                raise CaseError(f"cannot resume: checkpoint {self.ckpt_path} was written for a "
                                "different case (only solver.end_time, output.* and the pressure "
                                "solver's settings solver.isph."
                                f"{{{','.join(SOLVE_SETTINGS)}}} may change)")
            parts = Particles.from_state(arrays, tags)
            self.state = State(parts, float(meta["t"]), int(meta["step"]), float(meta["dt"]))
            self.next = {k: float(meta[f"next_{k}"]) for k in ("snapshot", "series", "checkpoint")}
            self.sched = {k: int(meta[f"sched_{k}"]) for k in ("frames", "rows")}
            self.wall0 = float(meta.get("wall", 0.0))
            self.writer = ResultWriter(case.output.path, case, parts, self.observers.fields,
                                       resume_at=(self.sched["frames"], self.sched["rows"]))
        else:
            self.state = State(self.scene.particles)
            self.writer = ResultWriter(case.output.path, case, self.scene.particles,
                                       self.observers.fields, overwrite=overwrite)
            self.next = {"snapshot": 0.0, "series": 0.0, "checkpoint": case.checkpoint_interval}
            self.sched = {"frames": 0, "rows": 0}
            self.wall0 = 0.0
        self.last = {"snapshot": None, "series": None}
        self.health = None

    # ---------------------------------------------------------------- outputs
    def _outputs(self, dt: float, force=False) -> None:
        """Write what the schedules say is due; `force` (end of a run) also writes the current
        state once, off schedule. Only scheduled writes count in `self.sched`, which the
        checkpoint keeps, so a resumed run overwrites an off-schedule final frame and its
        file ends identical to one of a run that never stopped."""
        st, o = self.state, self.case.output
        t = st.t
        eps = 1e-12
        w = self.writer
        if t >= self.next["series"] - eps:
            self._row(dt)
            I = o.series_interval
            self.next["series"] = (math.floor(t / I + eps) + 1) * I if I > 0 else t
            self.sched["rows"] = w.row + len(w.rows)
        elif force and self.last["series"] != t:
            self._row(dt)
        if t >= self.next["snapshot"] - eps:
            w.write_snapshot(t, st.particles, self._loads())
            self.last["snapshot"] = t
            I = o.snapshot_interval
            self.next["snapshot"] = (math.floor(t / I + eps) + 1) * I
            self.sched["frames"] = w.frame
        elif force and self.last["snapshot"] != t:
            w.write_snapshot(t, st.particles, self._loads())
            self.last["snapshot"] = t
        if force or t >= self.next["checkpoint"] - eps:
            if t >= self.next["checkpoint"] - eps:
                I = self.case.checkpoint_interval
                self.next["checkpoint"] = (math.floor(t / I + eps) + 1) * I
            self.checkpoint()

    def _loads(self):
        """Each boundary particle's recorded load for the snapshot (output.wall_loads, which
        the case check ties to probes.boundary_forces, so the solver keeps one per particle)."""
        if not self.case.output.wall_loads:
            return None
        s = self.solver
        f = s.boundary_force
        on = self.state.particles.kind == BOUNDARY
        return {"wall_force_x": np.where(on, f["dx"] + f["vx"], 0.0),
                "wall_force_y": np.where(on, f["dy"] + f["vy"], 0.0),
                "force_time": float(getattr(s, "force_time", self.state.t))}

    def _row(self, dt):
        row = self.observers.measure(self.state, dt, self.solver)
        row["wall_time"] = self.wall0 + time.perf_counter() - self.t_start
        self.writer.add_row(row)
        self.last["series"] = self.state.t

    def checkpoint(self) -> None:
        extra = {"resume_key": _resume_key(self.case), "case_yaml": case_to_yaml(self.case),
                 **{f"next_{k}": v for k, v in self.next.items()},
                 **{f"sched_{k}": v for k, v in self.sched.items()},
                 "wall": self.wall0 + time.perf_counter() - self.t_start}
        write_checkpoint(self.ckpt_path, self.state, extra)

    # ---------------------------------------------------------------- loop
    def run(self) -> RunResult:
        case, st, so = self.case, self.state, self.case.solver
        parts = st.particles
        self.t_start = time.perf_counter()
        fixed = so.dt
        settle_failed = None
        if not self.resumed:
            self.solver.prepare(st)
            if so.settle_time > 0:
                try:
                    n = settle(st, self.solver, case)
                    self.log(f"settled for {so.settle_time:g} s ({n} damped steps) before t = 0")
                except SolverDiverged as e:
                    settle_failed = e.diagnosis
            st.dt = initial_dt(case, self.solver, parts)
            self._outputs(st.dt)
        self.health = HealthCheck(case, self.scene, self.solver.stable_dt(parts, so))
        t_ready = time.perf_counter()
        startup = t_ready - self.t_start
        steps0 = st.step
        t_warm = None
        status, diag = "finished", None
        end = so.end_time
        if settle_failed is not None:
            status, diag, end = "failed", settle_failed, st.t
        last_report = time.perf_counter()
        # outside the solver's own phases: the health check, and the output (the gauges,
        # probes and forces measured for the series, snapshots, checkpoints)
        spent = {"health": 0.0, "output": 0.0}
        base = {}
        try:
            while st.t < end - 1e-12:
                dt = st.dt
                self.solver.step(st, dt)
                if t_warm is None:
                    t_warm = time.perf_counter()
                    startup += t_warm - t_ready
                    base = dict(self.solver.timers)  # the first step (JIT) is start-up
                stable = self.solver.stable_dt(parts, so)
                if fixed is None:
                    st.dt = min(stable, DT_GROWTH * dt)
                else:
                    st.dt = fixed
                t_h = time.perf_counter()
                if st.step % so.check_every == 0 or st.t >= end - 1e-12:
                    diag = self.health.check(st, st.dt)
                    if diag is None and fixed is not None and fixed > 2.0 * stable:
                        diag = Diagnosis(f"the fixed solver.dt = {fixed:.3g} s is more than twice "
                                         f"the stable step {stable:.3g} s", st.t, st.step, [],
                                         "dt too large for the flow: lower solver.dt or remove it")
                    if diag is not None:
                        status = "failed"
                        break
                t_o = time.perf_counter()
                self._outputs(dt)
                now = time.perf_counter()
                spent["health"] += t_o - t_h
                spent["output"] += now - t_o
                if self.progress is not None:
                    self.progress(st, now - self.t_start)
                elif now - last_report > 10.0:
                    last_report = now
                    rate = (st.step - steps0) / max(now - t_ready, 1e-9)
                    self.log(f"t = {st.t:.4g} / {end:g} s, step {st.step}, {rate:.1f} steps/s")
        except KeyboardInterrupt:
            status = "interrupted"
        except SolverDiverged as e:
            status, diag = "failed", e.diagnosis
        wall = time.perf_counter() - self.t_start
        if status == "failed":
            self.writer.write_snapshot(st.t, parts, self._loads())
            self.writer.add_row({**self.observers.measure(st, st.dt, self.solver),
                                 "wall_time": self.wall0 + wall})
            self.writer.set_status("failed: " + diag.what)
        else:
            self._outputs(st.dt, force=True)
            self.writer.set_status("finished" if status == "finished" else
                                   "interrupted (resume with --resume)")
        t_loop = t_warm if t_warm is not None else t_ready
        n_steps = st.step - steps0 - (1 if t_warm is not None else 0)
        return RunResult(status, str(case.output.path), n_steps, st.t,
                         time.perf_counter() - t_loop, startup, parts.n,
                         int(np.count_nonzero(parts.kind != 1)), diag,
                         {**{k: v - base.get(k, 0.0) for k, v in self.solver.timers.items()},
                          **spent})
