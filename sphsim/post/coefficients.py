"""Added mass and damping from the force on a body in forced oscillation (issue 5).

With the motion x = A sin(omega t) and the hydrodynamic force fitted as
F = F0 + Fs sin(omega t) + Fc cos(omega t) + higher harmonics, F = -a x'' - b x' gives
a = Fs / (A omega^2) and b = -Fc / (A omega). Reported also as Vugts (1968) does:
a' = a / (rho A0), b' = b / (rho A0) sqrt(B / 2g), omega' = omega sqrt(B / 2g), A0 the
immersed area; the cycle-to-cycle scatter (one fit per whole period in the window) is the
uncertainty estimate.
"""

from __future__ import annotations

import math

import numpy as np

from .waves import harmonic_fit


def radiation_coefficients(t, force, amplitude, omega, window=None, rho=1000.0, area=None,
                           beam=None, g=9.81, harmonics=3) -> dict:
    t = np.asarray(t, float)
    force = np.asarray(force, float)
    t0, t1 = window if window is not None else (t[0], t[-1])
    m = (t >= t0) & (t <= t1)
    T = 2 * math.pi / omega
    if m.sum() < 8 or (t1 - t0) < T:
        raise ValueError(f"the window [{t0:g}, {t1:g}] s holds less than one period ({T:g} s)")
    F0, c, s, rms = harmonic_fit(t[m], force[m], omega, harmonics)
    out = {"omega": omega, "amplitude": amplitude, "window": [float(t0), float(t1)],
           "F0": float(F0), "Fs": float(s[0]), "Fc": float(c[0]), "fit_rms": rms,
           "a": float(s[0] / (amplitude * omega**2)), "b": float(-c[0] / (amplitude * omega))}
    per_a, per_b = [], []
    k = 0
    while t0 + (k + 1) * T <= t1 + 1e-12:
        mk = (t >= t0 + k * T) & (t <= t0 + (k + 1) * T)
        if mk.sum() >= 8:
            _, ck, sk, _ = harmonic_fit(t[mk], force[mk], omega, harmonics)
            per_a.append(sk[0] / (amplitude * omega**2))
            per_b.append(-ck[0] / (amplitude * omega))
        k += 1
    out["cycles"] = len(per_a)
    out["a_scatter"] = float(np.std(per_a, ddof=1)) if len(per_a) > 1 else float("nan")
    out["b_scatter"] = float(np.std(per_b, ddof=1)) if len(per_b) > 1 else float("nan")
    if area is not None and beam is not None:
        sc = math.sqrt(beam / (2 * g))
        out["omega_prime"] = omega * sc
        out["a_prime"] = out["a"] / (rho * area)
        out["b_prime"] = out["b"] / (rho * area) * sc
        out["a_prime_scatter"] = out["a_scatter"] / (rho * area)
        out["b_prime_scatter"] = out["b_scatter"] / (rho * area) * sc
    return out


def section_of(boundary, draft: float, panels: int | None = None):
    """The potential-flow section of a boundary floating at `draft`."""
    from .. import potential as pt
    return pt.section(boundary.shape, boundary.x[1] - boundary.x[0], draft,
                      panels or pt.REFERENCE_PANELS)


def reflection_time(gap: float, omega: float, g: float = 9.81) -> float:
    """When the first waves reflected from an end wall `gap` away from the body's side are back
    at it, at the deep-water group speed g / 2 omega."""
    return 2 * gap / (g / (2 * omega))


def default_window(ramp: float, omega: float, t_last: float, t_back: float) -> tuple:
    """The fit window of a sway run: from one period after the ramp (the start-up transient
    then moves a linear potential-flow fit of the rectangle by at most 0.5%; over the first
    period after the ramp by up to 18% in a': finite_depth.rectangle_sway_transient,
    docs/validation/sway_window.md) to the end of the run or the reflections' return,
    whichever is first."""
    return (ramp + 2 * math.pi / omega, min(t_last, t_back))


def sway_force(series, body: str):
    """(t, F, part): the x force on `body` that the sway fit uses, the dynamic pressure part
    (the pressure part where a result predates the dynamic columns) plus the viscous part, at
    the times it belongs to (`force_time` where the solver records it, ISPH)."""
    part = "dynamic" if f"force_dynamic_x_{body}" in series else "pressure"
    F = series[f"force_{part}_x_{body}"].values + series[f"force_viscous_x_{body}"].values
    t = series["force_time"].values if "force_time" in series else series["time"].values
    return t, F, part


def force_step(series) -> float:
    """The median time step of a run's force record: time - force_time where the solver
    records when its loads belong (ISPH), else the spacing of the rows."""
    t = series["time"].values
    if "force_time" in series:
        d = t - series["force_time"].values
    else:
        d = np.diff(t)
    d = d[d > 0]
    return float(np.median(d)) if d.size else 0.0


def sway_analysis(res, window=None) -> list[dict]:
    """Coefficients of every boundary in sinusoidal sway (motion.axis = x) whose force was
    recorded, against the deep-water potential-flow reference of its section (rectangle, or half-immersed circle)
    (sphsim/potential.py). The window starts one period after the ramp and ends when the first
    waves reflected from the nearer end wall come back (deep-water group speed g / 2 omega),
    or at the end of the run. The force fitted is the dynamic pressure part plus the viscous
    part (the pressure part where a result predates the dynamic columns): see
    terms/boundary_force.py for why the plain pair sum is not used. ISPH's forces are fitted at
    the times they belong to (`force_time`, the start of their step): taken at the end of the
    step, a pure inertia force would read as a damping of a omega^2 dt (measured on a submerged
    circle at dx = 0.02 m: b 224 -> 71 kg m-1 s-1 of an added mass of 118 kg m-1).
    A rectangle also gets the reference at the tank's own depth (sphsim/finite_depth.py:
    a_prime_finite_depth, b_prime_finite_depth), the one its tank actually holds.

    a_prime_half_step_earlier, b_prime_half_step_earlier: the same fit with the force read
    half a step (`step`) earlier. Which of the two times the force belongs to is not settled
    (docs/validation/sway.md, session 34: on the submerged circle, where b = 0, the earlier
    time takes the damping to zero at three steps; on the floating rectangle the recorded time
    gives a' that agrees across two steps, the earlier one does not). The difference, about
    b' omega dt / (2 omega') in a' and a' omega' omega dt / 2 in b', is the time step's share
    of the uncertainty beside the cycle scatter."""
    from .. import potential as pt
    from ..finite_depth import rectangle_sway
    case, ser = res.case, res.series
    g = case.g
    rho = case.physics.rho0
    level = max(b.y[1] for b in case.fluid)
    bottom = min(b.y[0] for b in case.fluid)
    t = ser["time"].values
    out = []
    for b in case.boundaries:
        mo = b.motion
        if mo.type != "sinusoidal" or mo.axis != "x" or f"force_pressure_x_{b.name}" not in ser:
            continue
        beam = b.x[1] - b.x[0]
        draft = level - b.y[0]
        circle = b.shape == "circle"
        area = (0.5 * math.pi * (0.5 * beam) ** 2 if abs(draft - 0.5 * beam) < 1e-9 * beam
                else float("nan")) if circle else beam * draft
        gap = min(b.x[0], case.domain.length - b.x[1])
        t_back = reflection_time(gap, mo.omega, g)
        win = window or default_window(mo.ramp, mo.omega, float(t[-1]), t_back)
        tf, F, part = sway_force(ser, b.name)
        if not math.isfinite(area):
            continue  # a circle not floating half-immersed: no reference here
        r = radiation_coefficients(tf, F, mo.amplitude, mo.omega, win, rho, area, beam, g)
        dt = force_step(ser)
        early = radiation_coefficients(tf - 0.5 * dt, F, mo.amplitude, mo.omega, win, rho, area,
                                       beam, g)
        r.update({"step": dt, "a_prime_half_step_earlier": early["a_prime"],
                  "b_prime_half_step_earlier": early["b_prime"]})
        ref = pt.solve(section_of(b, draft), mo.omega, g)
        r.update({"body": b.name, "force": part, "beam": beam, "draft": draft, "section": b.shape,
                  "reflection_returns_at": t_back,
                  "a_prime_potential": ref["a22_prime"], "b_prime_potential": ref["b22_prime"],
                  "irregular": ref["irregular"],
                  "a_prime_error": r["a_prime"] - ref["a22_prime"],
                  "b_prime_error": r["b_prime"] - ref["b22_prime"]})
        depth = level - bottom
        r["depth"] = depth
        if not circle and depth > draft:
            fd = rectangle_sway(beam, draft, depth, mo.omega, g)
            r.update({"a_prime_finite_depth": fd["a22_prime"],
                      "b_prime_finite_depth": fd["b22_prime"], "kh": fd["kh"]})
        out.append(r)
    return out
