"""Tank sizing for forced sway (issue 5): from beam B, draft T and omega' = omega sqrt(B / 2g),
the tank, body, damping layers, dx and run length a sway case needs, so that each frequency of
a sweep pays only for what it needs (long waves need a long, deep tank; short ones do not).

Deep-water radiated waves have length L = 2 pi g / omega^2 and group speed c_g = g / (2 omega).
- depth d = max(depth_factor L, 3 T) unless `depth` gives it: at d = L / 2, tanh(k d) = 0.996, so the deep-water
  potential-flow reference (sphsim/potential.py) holds;
- each side: free water max(side_factor L, B) between the body and a damping layer of
  damping_factor L at each end (damping.ends = [left, right]);
- the body: the rectangle B x (T + freeboard T) centred in the tank, floating at draft T (a
  circle of diameter B: half-immersed, T = B / 2),
  moved by x(t) = A sin(omega t) with a ramp of ramp_periods periods; by default A is the
  smaller of the amplitude at the Keulegan-Carpenter number 2 pi A / B = keulegan_carpenter
  (0.08, B / 79) and the one whose radiated waves have the steepness k a = wave_steepness
  (0.05) by linear theory (`default_amplitude`);
- dx = T / draft_cells (10 by default), end time = ramp + (1 + cycles) periods;
- the window of postprocess (sphsim/post/coefficients.py) starts one period after the ramp and
  ends when waves reflected from the end walls could be back, 2 (side + layer) / c_g, which
  this sizing puts after the end of the run.
- ISPH (when the case picks it): the density-invariant source at weight 1 beside the
  divergence-free one (solver.isph.density_invariant), which holds the volume of the fluid
  next to the moving body: with the divergence-free source alone the mean lift fell from 0.98
  to 0.75 of the buoyancy over eight periods at dx = T / 10 (omega' = 1); with it, 0.976-0.985.
  And the surface guard at 3 dx (solver.isph.surface_guard): the arc method flagged, for one
  step, two fluid particles at the body's bottom corner where the flow separates (1.6-1.8 kPa,
  8 dx deep), and their Dirichlet p = 0 swung the lift from 785 N to 540, 1345 and 213 N on
  three steps; with the guard the burst is gone (a' -0.022 -> 0.011, b' 1.154 -> 1.122).
- ISPH at dx <= T / 20 (FINE_DRAFT_CELLS) also takes water's own viscosity
  (physics.viscosity.model = laminar) unless the case names a model: the artificial
  viscosity (Monaghan 1992) that WCSPH needs is alpha h c0 / 8,
  with c0 = 10 sqrt(g H) a number ISPH has no other use for, so its viscosity grew with the
  tank's depth (2e-4 m^2/s, 200 times water's, at the sized 0.63 m for omega' 1.0) and cost
  the added mass: at omega' 1.0, dx = T / 40, in 0.63 m of water a' read 0.132 with it
  (-14% of the reference at the tank's depth; nine runs: mean -9.4%) and 0.153 and 0.169
  without it (two runs, -0.7% and +9.5%); in 0.3 m 0.115 -> 0.117; b' within a point; at
  dx = T / 20 (omega' 0.5, 2.5 m of water) b' +10.7% -> +3.2%. Coarser runs keep the
  artificial term: at T / 5 (dx 0.04) water's viscosity alone left the force in the
  particles' noise (b' -12.8% over two cycles, against -5.6% with the term)
  (docs/validation/sway.md, session 31). The circle at T / 20 loses by it: b' 5-8% lower at
  omega' 0.6-0.8 than with the artificial term (session 32); the rectangle's 5% target is
  what the threshold serves.
Keys the case gives itself (domain, fluid, boundaries, damping, solver.dx, solver.end_time,
solver.isph.density_invariant, solver.isph.surface_guard, physics.viscosity.model) are kept
as given.
"""

from __future__ import annotations

import copy
import math
from functools import lru_cache


FINE_DRAFT_CELLS = 20.0
"""Draft cells (T / dx) from which an ISPH sway case takes water's viscosity (module docstring)."""


def sizing(sw, g: float = 9.81, dx: float | None = None) -> dict:
    """Derived sizes of a Sway block (config.Sway) in SI units. Depth, sides and layers are
    whole multiples of dx, so that the body's faces lie on the fluid lattice's lines: a body
    bottom between two lattice rows leaves a gap of up to 1.5 dx under it, and the body then
    feels 20-30% less than its buoyancy (measured at dx = T / 10)."""
    omega = sw.omega_prime * math.sqrt(2.0 * g / sw.beam)
    period = 2.0 * math.pi / omega
    L = 2.0 * math.pi * g / omega**2
    dx = dx or sw.draft / sw.draft_cells

    def snap(v):
        return max(1, round(v / dx)) * dx

    depth = snap(sw.depth if sw.depth is not None else max(sw.depth_factor * L, 3.0 * sw.draft))
    side = snap(max(sw.side_factor * L, sw.beam))
    layer = snap(sw.damping_factor * L)
    length = 2.0 * (side + layer) + sw.beam
    freeboard = sw.draft
    amplitude = sw.amplitude if sw.amplitude is not None else default_amplitude(sw, omega, g)
    ramp = sw.ramp_periods * period
    return {"omega": omega, "period": period, "wavelength": L, "group_speed": g / (2 * omega),
            "depth": depth, "kd": 2 * math.pi * depth / L, "side": side, "layer": layer,
            "length": length, "height": depth + freeboard + 2.0 * sw.draft,
            "body_x": (0.5 * (length - sw.beam), 0.5 * (length + sw.beam)),
            "body_y": (depth - sw.draft, depth + freeboard), "amplitude": amplitude,
            "ramp": ramp, "end_time": ramp + (1.0 + sw.cycles) * period,
            "dx": dx}


@lru_cache(maxsize=256)
def _wave_ratio(section: str, beam: float, draft: float, omega: float, g: float) -> float:
    from . import potential as pt
    return pt.solve(pt.section(section, beam, draft), omega, g)["wave_ratio"]


def default_amplitude(sw, omega: float, g: float = 9.81) -> float:
    """Sway amplitude A = min(KC B / 2 pi, s / (k R)): KC = sw.keulegan_carpenter, R the
    radiated wave's amplitude per unit sway amplitude of the section in deep water
    (sphsim/potential.py), k = omega^2 / g, s = sw.wave_steepness. The reference is linear, so
    the flow must be. The radiated waves: at a fixed A = B / 20 the rectangle's waves reach
    k a = 0.13 at omega' = 1 and 0.40 at omega' = 1.5, near breaking, and there ISPH's b' fell
    25% below the potential flow; with A = B / 40, B / 80, B / 160 (k a = 0.20, 0.10, 0.05) it
    read -5.0%, +6.6%, +5.6% (dx = 0.02 m; docs/validation/sway.md, session 10). The body's
    excursion: at omega' = 0.7, where the waves are small, ISPH's a' fell 19, 10 and 4% below
    the potential flow at A = B / 20, B / 40 and B / 80 (KC 0.31, 0.16, 0.08; dx = 0.01 m,
    session 24), a deficit in proportion to KC; the default KC 0.08 is B / 79."""
    k = omega * omega / g
    R = _wave_ratio(sw.section, float(sw.beam), float(sw.draft), float(omega), float(g))
    cap = sw.keulegan_carpenter * sw.beam / (2.0 * math.pi)
    return min(cap, sw.wave_steepness / (k * R)) if R > 0 else cap


def _gravity(data) -> float:
    try:
        gx, gy = data.get("physics", {}).get("gravity", (0.0, -9.81))
        return math.hypot(float(gx), float(gy)) or 9.81
    except (TypeError, ValueError, AttributeError):
        return 9.81


def _given_dx(data) -> float | None:
    try:
        dx = float(data.get("solver", {}).get("dx"))
        return dx if dx > 0 and math.isfinite(dx) else None
    except (TypeError, ValueError, AttributeError):
        return None


def expand_sway(data: dict) -> dict:
    """The raw case mapping with the sizes of its `sway` block filled in where the case is
    silent. Raises pydantic's ValidationError (located under `sway`) for a bad block."""
    from pydantic import BaseModel, ConfigDict

    from .config import Sway

    class _Only(BaseModel):
        model_config = ConfigDict(extra="ignore")
        sway: Sway

    sw = _Only.model_validate({"sway": data["sway"]}).sway
    s = sizing(sw, _gravity(data), _given_dx(data))
    out = copy.deepcopy(data)
    out.setdefault("name", f"sway_{sw.section}_w{sw.omega_prime:g}")
    out.setdefault("domain", {"length": s["length"], "height": s["height"],
                              "walls": ["left", "right", "bottom"]})
    out.setdefault("fluid", [{"name": "water", "x": [0.0, s["length"]],
                              "y": [0.0, s["depth"]]}])
    out.setdefault("boundaries", [{
        "name": "body", "x": list(s["body_x"]), "y": list(s["body_y"]), "shape": sw.section,
        "motion": {"type": "sinusoidal", "axis": "x", "amplitude": s["amplitude"],
                   "omega": s["omega"], "ramp": s["ramp"]}}])
    damping = out.setdefault("damping", {})
    if isinstance(damping, dict):  # a case that sets only r_max keeps the sized layers
        damping.setdefault("length", s["layer"])
        damping.setdefault("ends", ["left", "right"])
    solver = out.setdefault("solver", {})
    if isinstance(solver, dict):
        solver.setdefault("dx", s["dx"])
        solver.setdefault("end_time", s["end_time"])
        isph = solver.setdefault("isph", {})
        if isinstance(isph, dict):
            isph.setdefault("density_invariant", 1.0)
            isph.setdefault("surface_guard", 3.0)
        dx = solver.get("dx")
        fine = isinstance(dx, (int, float)) and dx > 0 and sw.draft / dx >= FINE_DRAFT_CELLS - 1e-9
        if solver.get("scheme") == "isph" and fine:
            physics = out.setdefault("physics", {})
            visc = physics.setdefault("viscosity", {}) if isinstance(physics, dict) else None
            if isinstance(visc, dict):
                visc.setdefault("model", "laminar")
    probes = out.setdefault("probes", {})
    if isinstance(probes, dict):
        probes.setdefault("boundary_forces", True)
    output = out.setdefault("output", {})
    if isinstance(output, dict):
        output.setdefault("series_interval", s["period"] / 100.0)
        output.setdefault("snapshot_interval", s["period"] / 2.0)
    return out


def describe(sw, g: float = 9.81, dx: float | None = None) -> str:
    """One line for `sphsim check`."""
    s = sizing(sw, g, dx)
    return (f"sway sizing: omega' = {sw.omega_prime:g} -> omega = {s['omega']:.4g} rad/s, "
            f"T = {s['period']:.4g} s, L = {s['wavelength']:.4g} m; depth {s['depth']:.4g} m "
            f"(kd = {s['kd']:.3g}), tank {s['length']:.4g} m = 2 x ({s['side']:.4g} m water + "
            f"{s['layer']:.4g} m damping) + B (depth, sides, layers in whole dx), dx "
            f"{s['dx']:.4g} m (proposed: T / {sw.draft_cells:g}), amplitude "
            f"{s['amplitude']:.4g} m (B / {sw.beam / s['amplitude']:.3g}, {s['amplitude'] / s['dx']:.2g} dx), "
            f"end time {s['end_time']:.4g} s")


def reference_note(sw, g: float = 9.81, dx: float | None = None) -> str:
    """Lines for `sphsim check`: the potential-flow reference in deep water (Frank panels,
    sphsim/potential.py) and, for a rectangle, at the tank's own depth (sphsim/finite_depth.py),
    so that the depth's effect is seen before the run; and when the end walls' reflections
    are back at the body at the group speed of that depth (the run's window, postprocess,
    assumes deep water: in a shallow tank the waves travel faster)."""
    from . import potential as pt
    from .theory import group_speed
    s = sizing(sw, g, dx)
    ref = pt.solve(pt.section(sw.section, sw.beam, sw.draft, pt.REFERENCE_PANELS), s["omega"], g)
    line = (f"reference: a' {ref['a22_prime']:.4g}, b' {ref['b22_prime']:.4g} in deep water "
            f"(Frank, {pt.REFERENCE_PANELS} panels{', irregular frequency near' if ref['irregular'] else ''})")
    if sw.section == "rectangle":
        from .finite_depth import rectangle_sway
        fd = rectangle_sway(sw.beam, sw.draft, s["depth"], s["omega"], g)
        line += (f"; at the tank's depth {s['depth']:.4g} m a' {fd['a22_prime']:.4g} "
                 f"({fd['a22_prime'] / ref['a22_prime'] - 1:+.1%}), b' {fd['b22_prime']:.4g} "
                 f"({fd['b22_prime'] / ref['b22_prime'] - 1:+.1%}) (eigenfunctions)")
    path = 2.0 * (s["side"] + s["layer"])  # body to end wall and back
    back = path / float(group_speed(s["omega"], s["depth"], g))
    line += (f"\nreflections from the end walls back at the body at t = {back:.4g} s (group "
             f"speed at this depth), the run ends at {s['end_time']:.4g} s")
    if back < s["end_time"] - 0.5 * s["period"]:  # deep water puts them at the end
        need = math.ceil(100.0 * side_factor_for(sw, g, dx)) / 100.0
        line += (f": the last {s['end_time'] - back:.3g} s may hold them; sway.side_factor "
                 f"{need:g} or postprocess --window keeps them out")
    low = transient_low_omega(s["omega"], sw.ramp_periods)
    fast = path / float(group_speed(low, s["depth"], g))
    line += (f"\nthe start-up transient of the {sw.ramp_periods:g}-period ramp reaches down to "
             f"about {low / s['omega']:.2g} omega, whose waves are back from the end walls at "
             f"t = {fast:.4g} s (the window starts at {s['ramp'] + s['period']:.4g} s); a longer "
             f"sway.ramp_periods, sway.side_factor or sway.damping_factor delays or weakens them")
    return line


def side_factor_for(sw, g: float = 9.81, dx: float | None = None) -> float:
    """The side factor whose free water keeps the end walls' reflections, at the group speed
    of the tank's depth, out of the run: 2 (side + layer) / c_g(d) = end time. In deep water
    that is 1 for the default ramp, layer and cycles; in shallower water the waves are faster
    (at k d 1.7, a quarter wave length deep, 1.3; docs/validation/sway.md, session 33)."""
    from .theory import group_speed
    s = sizing(sw, g, dx)
    side = 0.5 * float(group_speed(s["omega"], s["depth"], g)) * s["end_time"] - s["layer"]
    return max(side, sw.beam) / s["wavelength"]


def transient_low_omega(omega: float, ramp_periods: float) -> float:
    """The low edge, omega (1 - 1 / n), of the band the n-period half-cosine ramp spreads the
    start of the motion over (floored at omega / 4). In deep water the waves of that edge
    travel at g / (2 omega (1 - 1 / n)), twice the group speed at omega for n = 2, and a
    layer one wave length (at omega) long returns 10-60% of that band
    (damping.layer_reflection). At omega' 1.0 the runs of session 29 did not show it in a'
    beyond the cycle scatter (docs/validation/sway.md)."""
    return omega * max(1.0 - 1.0 / ramp_periods, 0.25) if ramp_periods > 0 else 0.25 * omega
