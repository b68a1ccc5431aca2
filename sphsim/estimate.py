"""Cost estimate of a case before running it (`sphsim check`)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .motion import period_dt
from .particles import KIND_NAMES
from .scene import build_scene

# Particle-steps per second on the project's 2-core machine, 2 threads, from the whole runs of
# docs/validation/speed_vs_error.md (sessions 16-17, 2026-12-14: dam break at dx 0.01 m,
# quartic kernel h = 1.3 dx, WCSPH 2.2e6, ISPH 2.4e5 with its pressure solve; the wave tank at
# h = 1.7 dx: WCSPH 1.4e6, ISPH 2.2e5). The machine's speed drifts between sessions (1.7x
# faster the day of docs/validation/bench.txt), so the figures are those of a slow day. ISPH
# slows somewhat with size: 1.8e5 at 306,000 particles (the kh = 1.6 wave tank at dx 0.005,
# docs/validation/wave_sweep.md), so its estimate is short by a third there.
PARTICLE_STEPS_PER_SECOND = 2.2e6
ISPH_PARTICLE_STEPS_PER_SECOND = 2.4e5
BYTES_PER_PARTICLE = 17 * 8 + 3 * 8 + 64  # arrays + neighbour bins + sort scratch
# ISPH at h = 1.3 dx: two pair lists a step (20 bytes a pair), the matrix and the AMG
# hierarchy; 2,000-2,800 bytes a particle at the margin (docs/validation/scaling.md), growing
# with the neighbour count (1,580 MB resident at 306,000 particles, h = 1.7 dx, wave tank);
# since session 26 also the candidates both lists come from (12 bytes a pair, 22 a particle)
ISPH_BYTES_PER_PARTICLE = 3100
BASE_MEMORY = 250e6  # Python, numba, netCDF libraries


@dataclass
class Estimate:
    counts: dict
    by_tag: dict
    dt_rest: float
    dt_moving: float
    steps: int
    memory: float
    seconds: float
    rate: float
    c0: float
    h: float
    snapshots: int
    output_bytes: float
    notes: list
    rate_note: str = ""

    def format(self) -> str:
        lines = ["# estimate"]
        lines.append("particles: " + ", ".join(f"{k} {v}" for k, v in self.counts.items()))
        lines.append("by tag: " + ", ".join(f"{k} {v}" for k, v in self.by_tag.items()))
        lines.append(f"h = {self.h:.4g} m, c0 = {self.c0:.4g} m/s")
        lines += self.notes
        lines.append(f"dt: {self.dt_rest:.3g} s at rest, {self.dt_moving:.3g} s at the free-fall "
                     f"speed sqrt(2 g H)")
        lines.append(f"steps: about {self.steps}")
        lines.append(f"memory: about {self.memory / 1e6:.0f} MB")
        lines.append(f"output: {self.snapshots} snapshots, about {self.output_bytes / 1e6:.1f} MB")
        lines.append(f"run time: about {_hms(self.seconds)} on 2 cores (at "
                     f"{self.rate:.2g} particle-steps/s{self.rate_note})")
        return "\n".join(lines)


def _hms(s: float) -> str:
    if s < 120:
        return f"{s:.0f} s"
    if s < 7200:
        return f"{s / 60:.1f} min"
    return f"{s / 3600:.1f} h"


def estimate(case, with_notes: bool = True) -> Estimate:
    scene = build_scene(case)
    p = scene.particles
    counts = {KIND_NAMES[k]: int(np.count_nonzero(p.kind == k)) for k in (0, 1)}
    by_tag = {name: int(np.count_nonzero(p.tag == i)) for i, name in enumerate(p.tags)}
    so = case.solver
    vff = math.sqrt(2 * case.g * case.fluid_depth)
    if so.scheme == "isph":  # dt from the velocity and gravity, no sound speed
        dt_rest = so.force_cfl * math.sqrt(case.h / max(case.g, 1e-12))
        dt_moving = min(dt_rest, so.velocity_cfl * case.h / max(vff, 1e-12))
    else:
        dt_rest = so.cfl * case.h / case.c0
        dt_moving = so.cfl * case.h / (case.c0 + vff)
    if case.physics.viscosity.model == "laminar":
        lim = so.cfl_viscous * case.h**2 / case.physics.viscosity.nu
        dt_rest, dt_moving = min(dt_rest, lim), min(dt_moving, lim)
    if so.dt is not None:
        dt = so.dt
    elif so.scheme == "isph":
        # ISPH's step follows the flow speed: a wave tank moves at its orbital speed and a
        # swaying body's tank at the body's speed, well under the free-fall speed that sets
        # the step of a dam break
        v = vff
        still = any(b.x[0] <= 0.0 and b.x[1] >= case.domain.length for b in case.fluid)
        if still:  # water at rest across the tank: the flow moves at what drives it
            v = max([m.amplitude * m.omega for m in (b.motion for b in case.boundaries)
                     if m.type == "sinusoidal"] + [abs(c) for b in case.boundaries
                                                   if b.motion.type == "constant"
                                                   for c in b.motion.velocity] + [0.0])
        if scene.wavemaker is not None:
            wm = scene.wavemaker
            v = max(v, 0.5 * wm.omega * wm.H / math.tanh(wm.k * case.fluid_depth))
        dt = min(dt_rest, so.velocity_cfl * case.h / max(v, 1e-12))
    else:
        dt = 0.5 * (dt_rest + dt_moving)
    limit = period_dt(scene.motions.values(), so.steps_per_period)
    if so.dt is None:
        dt = min(dt, limit)
    steps = int(math.ceil((so.end_time + so.settle_time) / dt))  # settling steps too
    n = p.n
    snaps = int(so.end_time / case.output.snapshot_interval) + 2
    per = 4 if case.output.precision == "float32" else 8
    notes = _notes(case, scene, so, limit) if with_notes else []
    # WCSPH's pair loops grow with the neighbour count, (h / dx)^2; ISPH's step did not (2.4e5
    # at h = 1.3 dx on the dam break, 2.2e5 at 1.7 dx on the wave tank, where CG took 7
    # iterations against 12)
    if so.scheme == "isph":
        base = rate = ISPH_PARTICLE_STEPS_PER_SECOND
        per_particle = ISPH_BYTES_PER_PARTICLE * (so.h_factor / 1.3) ** 2
    else:
        base = PARTICLE_STEPS_PER_SECOND
        per_particle = BYTES_PER_PARTICLE
        rate = base * (1.3 / so.h_factor) ** 2
    return Estimate(counts, by_tag, dt_rest, dt_moving, steps,
                    BASE_MEMORY + per_particle * n, n * steps / rate, base,
                    case.c0, case.h, snaps, snaps * n * (6 * per + 1), notes,
                    "" if so.scheme == "isph" else " for h = 1.3 dx, scaled by (1.3 dx / h)^2")


def _notes(case, scene, so, limit) -> list:
    """The lines `sphsim check` prints under the estimate: what the case's sizing, wave
    maker, damping layers and time-step limits come to."""
    notes = []
    if scene.wavemaker is not None:
        wm = scene.wavemaker
        notes.append(wm.describe())
        notes.append(f"H/dx = {wm.H / case.solver.dx:.3g}, group speed {wm.cg:.4g} m/s")
        visc = case.physics.viscosity
        if visc.model == "artificial" and visc.wall_factor > 0:
            from .theory import bottom_layer_attenuation
            nu = visc.wall_factor * visc.alpha * case.h * case.c0 / 8.0
            ki = bottom_layer_attenuation(wm.omega, wm.depth, nu, wm.g)
            notes.append(f"artificial viscosity on the walls: no-slip nu = {nu:.2g} m^2/s "
                         f"nominally, a bottom layer that takes up to "
                         f"{1.0 - math.exp(-ki * wm.wavelength):.1%} of the height a "
                         f"wave length (Hunt 1952); physics.viscosity.wall_factor=0 removes it")
    if case.sway is not None:
        from .sway import describe, reference_note
        notes.append(describe(case.sway, case.g, so.dx))
        notes.append(reference_note(case.sway, case.g, so.dx))
    if math.isfinite(limit):
        notes.append(f"solver.steps_per_period = {so.steps_per_period:g}: dt <= {limit:.3g} s "
                     f"(the motion's period {limit * so.steps_per_period:.4g} s)")
    if case.physics.hydrostatic_split and so.scheme == "wcsph":
        notes.append(f"hydrostatic split: reference pressure rising to rho0 |g| depth over "
                     f"{case.split_onset:.3g} m below the still level")
    waves = []  # (label, omega) at which a layer's reflection is worth knowing
    if scene.wavemaker is not None:
        waves.append(("the wavemaker's omega", scene.wavemaker.omega))
    if case.sway is not None:
        from .sway import sizing, transient_low_omega
        w = sizing(case.sway, case.g, so.dx)["omega"]
        low = transient_low_omega(w, case.sway.ramp_periods)
        waves += [("omega", w), (f"the ramp's {low / w:.2g} omega", low)]
    for x0, length, r, direction in scene.damping or ():
        x1 = x0 + direction * length
        line = (f"damping layer: x from {min(x0, x1):.4g} to {max(x0, x1):.4g} m, "
                f"r_max = {r:g} 1/s")
        if waves and r > 0:
            from .damping import layer_reflection
            line += "; it returns about " + ", ".join(
                _returned(layer_reflection(w, length, r, case.fluid_depth, case.g), label)
                for label, w in waves) + " (mild-slope estimate)"
        notes.append(line)
    return notes


def _returned(share: float, label: str) -> str:
    """A layer's estimated reflection in words; above 1 the estimate has left its model
    (damping.layer_reflection) and says only that most of such a wave comes back."""
    if share > 1.0:
        return (f"most of a wave at {label} (the estimate, {share:.0%}, is past its model: "
                "a layer short against that wave in water this shallow)")
    return f"{share:.1%} of a wave at {label}"
