"""Case files: pydantic models of a case, YAML loading that keeps line numbers, --set overrides.

Every field carries its unit and a description; unknown keys are rejected. `load_case` is
the only entry point the rest of sphsim uses: it returns a validated, resolved `Case` or raises
`CaseError` naming the key path and the line of the file.
"""

from __future__ import annotations

import difflib
import math
import re
import typing
from pathlib import Path
from typing import Optional, Annotated, Any, Literal

import yaml
from pydantic import (BaseModel, BeforeValidator, ConfigDict, Field, ValidationError,
                      field_validator, model_validator)

from .errors import CaseError


def _not_bool(v: Any) -> Any:
    """YAML reads true/false/yes/no/on/off as booleans; pydantic would turn them into 1 and 0."""
    if isinstance(v, bool):
        raise ValueError("expected a number, not true/false")
    return v


def _old_floor(v: Any) -> Any:
    """Results written at commit 6bf7b2f carry physics.wall_pressure_floor as a number (0, in
    units of rho0 g dx): that was the clip at zero."""
    if not isinstance(v, bool) and isinstance(v, (int, float)) and v == 0:
        return "zero"
    return v


Float = Annotated[float, BeforeValidator(_not_bool)]
Int = Annotated[int, BeforeValidator(_not_bool)]
Pos = Annotated[Float, Field(gt=0)]
NonNeg = Annotated[Float, Field(ge=0)]
Range = tuple[Float, Float]

# limits that keep a case from exhausting memory or overflowing the estimates
MAX_PARTICLES = 5e7
MIN_BLOCK_CELLS = 4  # particle spacings across the thinnest fluid block
MAX_STEPS = 1e15
MAX_SNAPSHOTS = 1e9
MAX_VALUES = 100_000  # scalars and containers in a case, aliases expanded
DX_RANGE = (1e-9, 1e9)  # m: h**2 and 1/h**2 stay well inside float range


def _ordered_range(k: str, v: tuple[float, float]) -> tuple[float, float]:
    a, b = v
    if not b > a:
        raise ValueError(f"{k} must be [low, high] with high > low, got [{a}, {b}]")
    return v


def _f(default: Any, unit: str, description: str, **kw) -> Any:
    """A field with its unit written into both the description and the JSON schema."""
    desc = f"{description} [{unit}]" if unit else description
    return Field(default, description=desc, json_schema_extra={"units": unit or "1"}, **kw)


class _Model(BaseModel):
    # allow_inf_nan=False: .nan / .inf are rejected with "Input should be a finite number"
    model_config = ConfigDict(extra="forbid", validate_assignment=True, allow_inf_nan=False)


class Domain(_Model):
    """The tank: a rectangle [0, length] x [0, height] with solid walls on the sides named."""

    length: Pos = _f(..., "m", "tank length along x")
    height: Pos = _f(..., "m", "tank (wall) height along y; particles above it are lost")
    walls: list[Literal["left", "right", "bottom"]] = _f(
        ["left", "right", "bottom"], "", "sides of the tank closed by three layers of wall particles")


class FluidBlock(_Model):
    """A rectangle of fluid filled on a square lattice of spacing solver.dx."""

    name: str = _f("fluid", "", "name of the block")
    x: Range = _f(..., "m", "x range [x0, x1] of the block")
    y: Range = _f(..., "m", "y range [y0, y1] of the block")

    @field_validator("x", "y")
    @classmethod
    def _ordered(cls, v, info):
        return _ordered_range(info.field_name, v)


class Motion(_Model):
    """Prescribed rigid motion of a boundary: fixed, constant velocity, or sinusoidal."""

    type: Literal["fixed", "constant", "sinusoidal"] = _f("fixed", "", "kind of motion")
    velocity: Range = _f((0.0, 0.0), "m/s", "velocity (u, v) for type=constant")
    axis: Literal["x", "y", "roll"] = _f(
        "x", "", "direction of a sinusoidal motion: x (sway, surge), y (heave) or roll (rotation "
                 "about `centre`, counter-clockwise positive)")
    amplitude: NonNeg = _f(0.0, "m", "displacement amplitude A of x(t) = A sin(omega t) (rad "
                                     "for roll)")
    centre: Optional[Range] = _f(None, "m", "centre of roll and of the recorded moment "
                                            "(default: the centre of the boundary's rectangle)")
    omega: NonNeg = _f(0.0, "rad/s", "angular frequency of a sinusoidal motion")
    ramp: NonNeg = _f(0.0, "s", "duration of the smooth start-up ramp (0: none)")


class Boundary(_Model):
    """A solid rectangle or circle of boundary particles (an obstacle, a paddle, a floating
    section), optionally moving."""

    name: str = _f(..., "", "boundary tag; recorded with every particle of it")
    x: Range = _f(..., "m", "x range of the solid rectangle")
    y: Range = _f(..., "m", "y range of the solid rectangle")
    layers: Annotated[Int, Field(ge=1, le=1000)] = _f(
        3, "", "particle layers inside the outline (3 as in the seed paper; large fills it)")
    shape: Literal["rectangle", "circle"] = _f(
        "rectangle", "", "rectangle x by y, or the circle inscribed in the square x by y (its "
                         "layers are rings spaced dx)")
    motion: Motion = Field(default_factory=Motion, description="prescribed motion")

    @field_validator("x", "y")
    @classmethod
    def _ordered(cls, v, info):
        return _ordered_range(info.field_name, v)


class Viscosity(_Model):
    """Viscous term: Monaghan (1992) artificial viscosity or Morris et al. (1997) laminar."""

    model: Literal["artificial", "laminar", "none"] = _f("artificial", "", "viscosity model")
    alpha: NonNeg = _f(0.01, "", "artificial viscosity coefficient alpha (Monaghan 1992)")
    wall_factor: NonNeg = _f(1.0, "", "factor on alpha between fluid and wall particles "
                             "(DualSPHysics' ViscoBoundFactor); 0: walls free of the artificial "
                             "term, which otherwise acts as a no-slip viscosity alpha h c0 / 8")
    nu: NonNeg = _f(1.0e-6, "m^2/s", "kinematic viscosity for model=laminar")


class DensityDiffusion(_Model):
    """delta-SPH density diffusion (Molteni & Colagrossi 2009; Fourtakis et al. 2019 correction)."""

    enabled: bool = _f(True, "", "add the density diffusion term to continuity")
    delta: Annotated[Float, Field(ge=0, le=1)] = _f(0.1, "", "delta coefficient")
    hydrostatic_correction: bool = _f(
        True, "", "subtract the hydrostatic density difference (Fourtakis et al. 2019)")


class Physics(_Model):
    gravity: Range = _f((0.0, -9.81), "m/s^2", "gravitational acceleration (gx, gy)")
    rho0: Pos = _f(1000.0, "kg/m^3", "rest density of the fluid")
    sound_speed_factor: Pos = _f(
        10.0, "", "artificial speed of sound c0 as a multiple of sqrt(g H), H the deepest fluid")
    gamma: Pos = _f(7.0, "", "exponent of the Tait equation of state")
    viscosity: Viscosity = Field(default_factory=Viscosity, description="viscous term")
    hydrostatic_split: bool = _f(
        False, "", "WCSPH: take a reference hydrostatic pressure out of the pair terms and add "
                   "its gradient exactly, so the symmetric form's error where particles sit "
                   "unevenly (against a moving body) does not multiply the hydrostatic "
                   "background (solvers/wcsph.py make_rates); for water at rest under one still "
                   "level across the tank whose surface stays near it (sway, waves, still "
                   "water), not a dam break")
    split_onset: Optional[NonNeg] = _f(
        None, "m", "depth over which the split's reference pressure rises smoothly from zero "
                   "at the still level to rho0 |g| depth (default 4h)")
    density_diffusion: DensityDiffusion = Field(
        default_factory=DensityDiffusion, description="delta-SPH term")
    wall_pressure_floor: Annotated[Literal["mirror", "zero"], BeforeValidator(_old_floor)] = _f(
        "mirror", "", "WCSPH: lowest pressure of a wall particle extrapolated from the fluid "
                      "(terms/wall_adami2012.py): 'mirror', minus the mean pressure of its fluid "
                      "neighbours, so the dry wall rows above still water neither push nor pull "
                      "the surface particles beside them; 'zero', Adami et al.'s clip")


class Shifting(_Model):
    """Fickian particle shifting (Lind et al. 2012): dr = -A h^2 grad C, only tangential at and
    next to the free surface."""

    enabled: bool = _f(True, "", "shift particles toward uniform spacing after each step")
    coefficient: Annotated[Float, Field(ge=0, le=1)] = _f(
        0.05, "", "A in the diffusion coefficient D = A h^2 (per step)")
    max_fraction: Annotated[Float, Field(gt=0, le=0.5)] = _f(
        0.1, "", "largest shift in one step, as a fraction of dx")


class Collision(_Model):
    """Collision control (Xu et al. 2009): approaching pairs closer than `distance` dx exchange
    their normal velocity as an inelastic collision of equal masses."""

    enabled: bool = _f(True, "", "damp the approach of particles that come too close")
    distance: Annotated[Float, Field(gt=0, le=1)] = _f(
        0.8, "dx", "collision distance / dx (at 0.5 a dam-break front particle crept into the "
                   "tank corner at dx = 0.02 m)")
    pairs: Literal["all", "walls"] = _f(
        "all", "", "which pairs: fluid-fluid and fluid-wall (all), or fluid-wall only (walls: "
                   "keeps the fluid off the walls without damping the water's own motion)")


class ISPH(_Model):
    """Incompressible SPH: projection (Shao & Lo 2003; Cummins & Rudman 1999) with a pressure
    Poisson equation solved by CG preconditioned with an algebraic multigrid hierarchy."""

    cfl: Optional[Annotated[Float, Field(gt=0, le=1)]] = _f(
        None, "", "velocity CFL number of the ISPH step, dt <= cfl h / max|v| (default: "
                  "solver.cfl); lets a case file shared by both schemes give ISPH its own "
                  "(docs/validation/cfl_study.md)")
    cfl_force: Optional[Annotated[Float, Field(gt=0, le=1)]] = _f(
        None, "", "acceleration limit of the ISPH step, dt <= cfl_force sqrt(h / max(|a|, |g|)) "
                  "(default: solver.cfl_force); twice the default step moved the sway "
                  "rectangle's a' by 24% at dx 0.0025 m and not at 0.005 "
                  "(docs/validation/sway.md, session 27)")
    density_invariant: NonNeg = _f(
        0.0, "", "weight of the density-invariant source (Shao & Lo 2003) added to the "
                 "divergence-free one (0: divergence-free only)")
    amg: Literal["smoothed_aggregation", "ruge_stuben", "none"] = _f(
        "ruge_stuben", "", "pyamg preconditioner of CG (none: Jacobi)")
    rtol: Annotated[Float, Field(gt=0, lt=1)] = _f(1e-6, "", "CG relative residual tolerance")
    smoother_blocks: Annotated[Int, Field(ge=1, le=256)] = _f(
        2, "", "row blocks of the V-cycle's Gauss-Seidel sweeps on levels of 4,000 rows or more, "
               "swept at once on the threads (hybrid Gauss-Seidel: Jacobi between blocks; the "
               "CG solve 12-18% shorter on two threads, docs/validation/amg.md); 1: plain "
               "Gauss-Seidel, pyamg's cycle to the bit")
    sparsify: Annotated[Float, Field(ge=0, lt=1)] = _f(
        0.02, "", "build the AMG hierarchy on (and smooth with) the system with each coupling "
                  "below this fraction of sqrt(a_ii a_jj) lumped onto its row's diagonal; CG "
                  "still solves the system itself to rtol (0: the system as it is; 0.02 cut "
                  "AMG set-up plus CG by 12-18% on the dam break and the wave tank, 0.03 "
                  "slowed the wave tank: docs/validation/amg.md, session 37)")
    max_iterations: Annotated[Int, Field(ge=1, le=100000)] = _f(
        500, "", "CG iterations before the solve counts as failed")
    rebuild: Literal["cost", "iterations"] = _f(
        "iterations", "", "when to rebuild the AMG hierarchy: cost (once the time spent on the "
                    "iterations above the count right after the last rebuild exceeds that "
                    "rebuild's set-up time) or iterations (past rebuild_factor times that count)")
    rebuild_factor: Annotated[Float, Field(ge=1)] = _f(
        1.3, "", "with rebuild: iterations, rebuild the AMG hierarchy when the iterations exceed "
                 "this factor times the count right after the last rebuild")
    rebuild_every: Annotated[Int, Field(ge=1)] = _f(
        50, "steps", "rebuild the AMG hierarchy at least this often")
    refresh: bool = _f(
        True, "", "between rebuilds, recompute the hierarchy's coarse matrices from each new "
                  "system with its interpolation kept (Galerkin refresh, a quarter to a half of "
                  "a rebuild's cost), once a solve has taken more CG iterations than the one "
                  "after the last rebuild (still water never does), whenever the CG time that "
                  "the stale hierarchy has cost since the last refresh (or would cost in one "
                  "solve) reaches the refresh's time; off: the hierarchy is used as it is")
    fine_update: bool = _f(
        True, "", "before a solve that neither rebuilds nor refreshes the AMG hierarchy, put the "
                  "new system in its finest level (smoothing and residual on the system being "
                  "solved, coarse levels kept; no Galerkin product); off: the kept hierarchy "
                  "is used as it is")
    free_surface: Literal["arc", "divergence", "density"] = _f(
        "arc", "", "free-surface detection (Dirichlet pressure there): arc method (Dilts 2000), divergence "
                   "of position < 1.5, or kernel sum < 0.9")
    arc_radius: Annotated[Float, Field(gt=0.5, le=2)] = _f(1.0, "dx", "arc-method radius / dx")
    surface_offset: bool = _f(
        True, "", "free-surface particles carry the pressure of the half spacing between their "
                  "centres and the surface, rho g.n dx/2, instead of p = 0")
    surface_guard: NonNeg = _f(
        0.0, "dx", "a fluid particle whose pressure in the last step was above rho |g| times "
                   "this depth is not taken as free surface, whatever the detection says "
                   "(0: off; the sway block sets 3)")
    dry_walls: bool = _f(
        False, "", "wall particles above the water line (touching a free-surface particle and "
                   "higher than every fluid particle they touch by dx / 2) take p = 0 instead of "
                   "the wall condition's extension of the fluid's pressure, a suction")
    shifting: Shifting = Field(default_factory=Shifting, description="particle shifting")
    collision: Collision = Field(default_factory=Collision, description="collision control")


class Solver(_Model):
    scheme: Literal["wcsph", "isph"] = _f("wcsph", "", "solver: weakly compressible or incompressible")
    dx: Pos = _f(..., "m", "initial particle spacing")
    kernel: Literal["quartic", "wendland"] = _f(
        "quartic", "", "smoothing kernel: Liu & Liu quartic (seed) or Wendland C2; support 2h")
    h_factor: Annotated[Float, Field(ge=1.0, le=2.0)] = _f(1.3, "", "smoothing length h / dx")
    cfl: Annotated[Float, Field(gt=0, le=1)] = _f(
        0.2, "", "CFL number: dt <= cfl h / (c0 + max|v|) (wcsph), cfl h / max|v| (isph, "
                 "unless solver.isph.cfl is given)")
    cfl_force: Annotated[Float, Field(gt=0, le=1)] = _f(
        0.25, "", "force limit: dt <= cfl_force sqrt(h / max|a|)")
    cfl_viscous: Annotated[Float, Field(gt=0, le=1)] = _f(
        0.125, "", "viscous limit: dt <= cfl_viscous h^2 / nu")
    steps_per_period: Pos | None = _f(
        None, "", "accuracy limit for forced motions: dt <= P / steps_per_period, P the "
                  "shortest period of the prescribed motions (bodies, wavemaker; its highest "
                  "harmonic); unset: no such limit")
    dt: Pos | None = _f(None, "s", "fixed time step instead of the adaptive one (checked against the limits)")
    end_time: Pos = _f(..., "s", "simulated time to run")
    settle_time: NonNeg = _f(
        0.0, "s", "damped pre-run before t = 0 in which the particles settle from the initial "
                  "lattice (sphsim/settle.py); 0: none")
    check_every: Annotated[Int, Field(ge=1)] = _f(10, "steps", "blow-up checks every this many steps")
    density_range: Range = _f(
        (0.8, 1.25), "", "allowed fluid density / rho0; outside it the run stops")
    max_lost_fraction: Annotated[Float, Field(ge=0, le=1)] = _f(
        0.01, "", "fraction of fluid particles allowed to leave the domain before the run stops")
    dt_floor_fraction: Annotated[Float, Field(gt=0, lt=1)] = _f(
        1e-3, "", "the run stops when dt falls below this fraction of the initial dt")

    isph: ISPH = Field(default_factory=ISPH, description="options of scheme=isph")

    @property
    def velocity_cfl(self) -> float:
        """The CFL number of the scheme in use: solver.isph.cfl for ISPH when given."""
        if self.scheme == "isph" and self.isph.cfl is not None:
            return self.isph.cfl
        return self.cfl

    @property
    def force_cfl(self) -> float:
        """The acceleration-limit number of the scheme in use: solver.isph.cfl_force for ISPH
        when given."""
        if self.scheme == "isph" and self.isph.cfl_force is not None:
            return self.isph.cfl_force
        return self.cfl_force

    @field_validator("density_range")
    @classmethod
    def _density_range(cls, v):
        lo, hi = v
        if not (0 < lo < 1 < hi):
            raise ValueError(f"density_range must satisfy 0 < low < 1 < high, got [{lo}, {hi}]")
        return v


class Wavemaker(_Model):
    """Piston wavemaker at the upstream end (replaces the left wall): three particle layers
    moving as X(t) = (S/2) r(t) sin(omega t), r a half-cosine ramp over `ramp_periods`."""

    type: Literal["piston"] = _f("piston", "", "kind of wavemaker")
    wave_height: Optional[Pos] = _f(None, "m", "target wave height H; the stroke follows from Biesel")
    period: Optional[Pos] = _f(None, "s", "wave period T")
    kh: Optional[Pos] = _f(None, "", "relative depth k h, instead of the period")
    stroke: Optional[Pos] = _f(None, "m", "full stroke S, instead of the wave height")
    ramp_periods: NonNeg = _f(2.0, "periods", "length of the smooth start-up ramp")
    second_order: bool = _f(False, "", "add Madsen's (1971) second-order stroke correction")
    x: Optional[Float] = _f(None, "m", "rest position of the paddle face (default: S/2 + 3 dx, "
                                       "on the lattice)")

    @model_validator(mode="after")
    def _enough(self):
        if (self.wave_height is None) == (self.stroke is None):
            raise ValueError("give exactly one of wave_height and stroke")
        if (self.period is None) == (self.kh is None):
            raise ValueError("give exactly one of period and kh")
        return self


class Damping(_Model):
    """Sponge layer at the downstream end, and optionally a mirror one at the upstream end
    (DualSPHysics' quadratic profile)."""

    x0: Optional[Float] = _f(None, "m", "start of the layer (default: one wave length before "
                                        "the end of the tank)")
    length: Optional[Pos] = _f(None, "m", "length of the layer (default: to the end of the tank)")
    r_max: Pos = _f(10.0, "1/s", "relaxation rate at the end of the layer")
    ends: list[Literal["left", "right"]] = _f(
        ["right"], "", "tank ends with a layer; the left one mirrors the right one (same "
                       "length from x = 0), for bodies radiating waves both ways")


class Probes(_Model):
    gauges: list[Float] = _f([], "m", "x positions of wave gauges (free-surface elevation)")
    points: list[Range] = _f([], "m", "(x, y) points recording velocity and pressure")
    surge_front: bool = _f(False, "", "record the x of the foremost fluid particle (dam-break front)")
    boundary_forces: bool = _f(
        False, "", "record the force per unit length of the fluid on each boundary tag")
    load_bands: bool = _f(
        False, "", "also record each moving body's x and y load (dynamic pressure plus viscous "
        "part) in horizontal bands of dx by height below the still level, every row: the load's "
        "distribution over the hull (needs boundary_forces)")


class Output(_Model):
    path: str = _f("result.nc", "", "NetCDF result file (relative to the working directory)")
    snapshot_interval: Pos = _f(0.05, "s", "simulated time between particle snapshots")
    series_interval: NonNeg = _f(0.0, "s", "simulated time between time-series rows (0: every step)")
    checkpoint_interval: Pos | None = _f(
        None, "s", "simulated time between checkpoints (default: the snapshot interval)")
    precision: Literal["float32", "float64"] = _f("float32", "", "precision of snapshot fields")
    wall_loads: bool = _f(
        False, "", "also write with every snapshot each boundary particle's x and y force from "
        "the fluid (dynamic pressure plus viscous part, as in the recorded loads) and the time "
        "that force belongs to: hull load distributions (needs probes.boundary_forces)")
    flush_seconds: Pos = _f(5.0, "s (wall)", "time-series rows are flushed to disk at least this often")


class Reference(_Model):
    """What postprocess compares the run with."""

    kind: Literal["none", "hydrostatic", "martin_moyce"] = _f("none", "", "reference solution")
    column_width: Pos | None = _f(None, "m", "dam-break column width a (Martin & Moyce)")
    column_height: Pos | None = _f(None, "m", "dam-break column height (2a for n^2 = 2)")


class Sway(_Model):
    """Forced sway of a floating section, sized from its frequency (sphsim/sway.py): the tank
    (deep enough for the deep-water reference, damping layers at both ends), the body, dx and
    the run length follow from beam, draft and omega'. Any of those keys given in the case
    itself wins over the sizing."""

    section: Literal["rectangle", "circle"] = _f(
        "rectangle", "", "shape of the section (circle: half-immersed, diameter B)")
    beam: Pos = _f(..., "m", "beam B")
    draft: Pos | None = _f(None, "m", "draft T (rectangle; a circle's is B / 2)")
    omega_prime: Pos = _f(..., "", "omega sqrt(B / 2 g)")
    amplitude: Pos | None = _f(None, "m", "sway amplitude A (default: the smaller of the "
                                          "amplitude at Keulegan-Carpenter number "
                                          "keulegan_carpenter and the one whose radiated "
                                          "waves have the steepness wave_steepness)")
    wave_steepness: Annotated[Float, Field(gt=0, le=0.3)] = _f(
        0.05, "", "k a of the radiated waves (linear theory) that sets the default amplitude")
    keulegan_carpenter: Annotated[Float, Field(gt=0, le=2)] = _f(
        0.08, "", "KC = 2 pi A / B that caps the default amplitude: the added mass at low "
                  "omega' falls in proportion to KC (docs/validation/sway.md, session 24)")
    ramp_periods: NonNeg = _f(2.0, "periods", "smooth start-up of the motion")
    cycles: Annotated[Float, Field(ge=1)] = _f(
        5.0, "periods", "steady cycles simulated after the ramp and one settling period")
    depth_factor: Annotated[Float, Field(gt=0, le=5)] = _f(
        0.5, "wave lengths", "water depth (at least 3 T): 0.5 L gives tanh(kd) = 0.996, deep "
                             "water for the reference")
    depth: Pos | None = _f(
        None, "m", "water depth, given outright (default: depth_factor L, at least 3 T); "
                   "must exceed the draft: a shallow tank is how the finite-depth reference "
                   "is checked (docs/validation/sway.md, session 28)")
    side_factor: Annotated[Float, Field(gt=0, le=10)] = _f(
        1.0, "wave lengths", "free water between the body and each damping layer (at least B)")
    damping_factor: Annotated[Float, Field(gt=0, le=10)] = _f(
        1.0, "wave lengths", "length of each damping layer")
    draft_cells: Annotated[Float, Field(ge=2, le=1000)] = _f(
        10.0, "", "proposed dx = T / draft_cells (when solver.dx is not given)")

    @model_validator(mode="after")
    def _draft(self):
        if self.section == "circle":
            if self.draft is not None and abs(self.draft - 0.5 * self.beam) > 1e-9 * self.beam:
                raise ValueError("a circle's draft is half its beam (half-immersed); leave "
                                 "draft out")
            self.__dict__["draft"] = 0.5 * self.beam  # no re-validation
        elif self.draft is None:
            raise ValueError("a rectangle needs its draft")
        if self.depth is not None and self.depth <= self.draft:
            raise ValueError(f"depth {self.depth:g} m must exceed the draft {self.draft:g} m")
        return self


class Case(_Model):
    """A complete sphsim case."""

    name: str = _f("case", "", "case name")
    description: str = _f("", "", "what the case shows")
    domain: Domain
    fluid: list[FluidBlock] = Field(..., min_length=1, description="fluid blocks")
    boundaries: list[Boundary] = Field(default_factory=list, description="extra solid boundaries")
    physics: Physics = Field(default_factory=Physics)
    solver: Solver
    wavemaker: Optional[Wavemaker] = Field(None, description="piston wavemaker")
    damping: Optional[Damping] = Field(None, description="damping layers at the tank ends")
    probes: Probes = Field(default_factory=Probes)
    output: Output = Field(default_factory=Output)
    reference: Reference = Field(default_factory=Reference)
    sway: Optional[Sway] = Field(None, description="forced-sway set-up that sizes the tank, "
                                                   "body and run from omega' (optional)")

    # derived quantities, one place each
    @property
    def h(self) -> float:
        return self.solver.h_factor * self.solver.dx

    @property
    def g(self) -> float:
        return math.hypot(*self.physics.gravity)

    @property
    def fluid_depth(self) -> float:
        return self.still_level - min(b.y[0] for b in self.fluid)

    @property
    def still_level(self) -> float:
        """Highest top of the fluid blocks: the still-water level of a tank at rest."""
        return max(b.y[1] for b in self.fluid)

    @property
    def c0(self) -> float:
        return self.physics.sound_speed_factor * math.sqrt(max(self.g, 1e-12) * self.fluid_depth)

    @property
    def split_onset(self) -> float:
        """Onset depth of the WCSPH hydrostatic split (physics.split_onset, default 4h)."""
        d = self.physics.split_onset
        return 4.0 * self.h if d is None else d

    @property
    def checkpoint_interval(self) -> float:
        return self.output.checkpoint_interval or self.output.snapshot_interval


# ---------------------------------------------------------------- YAML with line numbers

_STR_TAG = "tag:yaml.org,2002:str"
_NO_KEY = object()  # a sequence or mapping used as a key


def _key_value(node) -> Any:
    """The Python value of a mapping key node, as yaml.safe_load makes it (1 -> int, 'a' -> str)."""
    if isinstance(node, yaml.ScalarNode):
        if node.tag == _STR_TAG:
            return node.value
        try:
            value = yaml.constructor.SafeConstructor().construct_object(node)
            hash(value)
            return value
        except Exception:
            return node.value
    return _NO_KEY  # safe_load already refused it ("found unhashable key")


def _scan(text: str) -> tuple[dict[tuple, int], tuple | None]:
    """Key path -> 1-based line, and the first duplicated key as (path, line, first line).

    A node reached again through an alias is not walked again: recursive aliases would never
    end and nested ones ("billion laughs") would take exponential time. Paths inside an
    aliased copy fall back to the line of the key holding the alias.
    """
    lines: dict[tuple, int] = {}
    dup = None
    try:
        root = yaml.compose(text, Loader=yaml.SafeLoader)
    except Exception:  # malformed YAML is reported by the loader, with its own line
        return lines, None
    if root is None:
        return lines, None
    seen: set[int] = set()

    def walk(node, path):
        nonlocal dup
        if id(node) in seen:
            return
        seen.add(id(node))
        lines.setdefault(path, node.start_mark.line + 1)
        if isinstance(node, yaml.MappingNode):
            first: dict = {}
            for k, v in node.value:
                key = _key_value(k)
                line = k.start_mark.line + 1
                if key is _NO_KEY:
                    continue
                if k.tag != "tag:yaml.org,2002:merge":
                    if key in first and dup is None:
                        dup = (path + (str(key),), line, first[key])  # str: a key, not an index
                    first.setdefault(key, line)
                walk(v, path + (key,))
                lines[path + (key,)] = line
        elif isinstance(node, yaml.SequenceNode):
            for i, v in enumerate(node.value):
                walk(v, path + (i,))

    try:
        walk(root, ())
    except RecursionError:
        pass
    return lines, dup


def _line_map(text: str) -> dict[tuple, int]:
    """Map each key path (tuple of keys / indices) of a YAML document to its 1-based line."""
    return _scan(text)[0]


def _line_of(lines: dict, loc: tuple) -> int | None:
    """Line of the key path, or of its nearest ancestor in the file."""
    for n in range(len(loc), -1, -1):
        try:
            if loc[:n] in lines:
                return lines[loc[:n]]
        except TypeError:  # an unhashable part
            continue
    return None


def _path_str(loc) -> str:
    out = ""
    for p in loc:
        if isinstance(p, int) and not isinstance(p, bool):
            out += f"[{p}]"
        else:
            p = str(p)
            if len(p) > 40:
                p = p[:37] + "..."
            out += ("." if out else "") + p
    return out


def _from_override(loc: tuple, overridden: set, lines: dict) -> bool:
    """Whether the value at `loc` was set (or created) by --set rather than read from the file."""
    for o in overridden:
        if loc[: len(o)] == o:
            return True
        if loc and o[: len(loc)] == loc and loc not in lines:
            return True
    return False


def _parse_override(item: str) -> tuple[list, Any]:
    if "=" not in item:
        raise CaseError(f"override '{item}' must look like key.path=value", source="--set")
    key, raw = item.split("=", 1)
    key = key.strip()
    if not key:
        raise CaseError(f"override '{item}' has an empty key", source="--set")
    try:
        value = yaml.safe_load(raw)
    except Exception:  # not YAML (or an impossible date): take the text as it is
        value = raw
    path: list = []
    for part in key.split("."):
        while "[" in part:
            head, rest = part.split("[", 1)
            if head:
                path.append(head)
            if "]" not in rest:
                raise CaseError(f"missing ']' in override '{item}'", source="--set")
            idx, part = rest.split("]", 1)
            try:
                path.append(int(idx))
            except ValueError:
                raise CaseError(f"bad index '[{idx}]' in override '{item}'", source="--set")
            if path[-1] < 0:
                raise CaseError(f"bad index '[{idx}]' in override '{item}' (indices count from 0)",
                                source="--set")
        if part:
            path.append(part)
    if not path:
        raise CaseError(f"override '{item}' has an empty key", source="--set")
    return path, value


def apply_overrides(data: dict, overrides: list[str]) -> set[tuple]:
    """Set `key.path=value` items into the raw case mapping; returns the paths overridden."""
    done = set()
    for item in overrides or []:
        path, value = _parse_override(item)
        node = data
        for p in path[:-1]:
            if isinstance(p, int):
                if not isinstance(node, list) or p >= len(node):
                    raise CaseError(f"override '{item}': no item [{p}]", source="--set")
                node = node[p]
            else:
                if not isinstance(node, dict):
                    raise CaseError(f"override '{item}': '{p}' is not a mapping", source="--set")
                node = node.setdefault(p, {})
        last = path[-1]
        if isinstance(last, int):
            if not isinstance(node, list) or last >= len(node):
                raise CaseError(f"override '{item}': no item [{last}]", source="--set")
        elif not isinstance(node, dict):
            raise CaseError(f"override '{item}': parent is not a mapping", source="--set")
        node[last] = value
        done.add(tuple(path))
    return done


def _model_at(loc: tuple) -> type[BaseModel] | None:
    """The schema model that validates the mapping at key path `loc` (None: not a model)."""
    t: Any = Case
    for p in loc:
        if isinstance(t, type) and issubclass(t, BaseModel) and isinstance(p, str):
            field = t.model_fields.get(p)
            if field is None:
                return None
            t = field.annotation
        elif isinstance(p, int) and typing.get_origin(t) is list:
            t = typing.get_args(t)[0]
        else:
            return None
    return t if isinstance(t, type) and issubclass(t, BaseModel) else None


def _shown(inp: Any) -> str:
    if isinstance(inp, dict):
        return "a mapping"
    if isinstance(inp, (list, tuple)):
        return f"a list of {len(inp)} item(s)"
    try:
        shown = repr(inp)
    except Exception:
        shown = f"a {type(inp).__name__}"
    return shown if len(shown) <= 60 else shown[:57] + "..."


def _describe_error(err: dict) -> str:
    """One pydantic error as a sentence saying what was expected and what was found."""
    typ = err.get("type", "")
    msg = err.get("msg", "invalid value")
    loc = tuple(err.get("loc", ()))
    inp = err.get("input")
    if typ == "extra_forbidden":
        model = _model_at(loc[:-1])
        text = "unknown key"
        if model is not None:
            names = list(model.model_fields)
            close = difflib.get_close_matches(str(loc[-1]) if loc else "", names, n=1)
            if close:
                text += f" (did you mean '{close[0]}'?)"
            text += "; expected one of: " + ", ".join(names)
        else:
            text += " (not part of the case schema; see `sphsim schema`)"
        return text
    if typ == "missing":
        model = _model_at(loc[:-1])
        field = model.model_fields.get(loc[-1]) if model is not None and loc else None
        desc = f" ({field.description})" if field is not None and field.description else ""
        return "required key is missing" + desc
    if typ in ("model_type", "model_attributes_type", "dict_type"):
        return f"expected a mapping of keys (got {_shown(inp)})"
    if typ.startswith("value_error") or msg.startswith("Value error, "):
        msg = msg.removeprefix("Value error, ")
        if isinstance(inp, (dict, list, tuple)):
            return msg
    text = f"{msg} (got {_shown(inp)})"
    if typ == "string_type" and not isinstance(inp, (dict, list, tuple)):
        text += "; put the value in quotes to make it text"
    return text


def _check_structure(data: Any, *, source: str, lines: dict) -> None:
    """Reject what pydantic handles badly: non-text keys, recursive aliases, huge expansions."""
    sizes: dict[int, int] = {}  # id of a container -> its size with aliases expanded
    active: set[int] = set()
    # iterative post-order walk: nesting depth is not limited by Python's recursion limit, and
    # a container reached again through an alias is counted from `sizes`, not walked again
    stack: list = [(data, (), False)]
    while stack:
        value, path, done = stack.pop()
        i = id(value)
        items = list(value.items()) if isinstance(value, dict) else list(enumerate(value))
        if done:
            active.discard(i)
            n = 1 + sum(sizes[id(v)] if isinstance(v, (dict, list)) else 1 for _, v in items)
            sizes[i] = n
            if n > MAX_VALUES:
                raise CaseError(f"the case holds more than {MAX_VALUES} values (YAML aliases "
                                "expanded); a case needs a few dozen",
                                path=_path_str(path) or None, line=_line_of(lines, path),
                                source=source)
            continue
        if i in sizes:
            continue
        if i in active:
            raise CaseError("a YAML alias refers to the value that contains it (endless recursion)",
                            path=_path_str(path) or None, line=_line_of(lines, path), source=source)
        active.add(i)
        stack.append((value, path, True))
        for k, v in reversed(items):
            if isinstance(value, dict) and not isinstance(k, str):
                raise CaseError(f"a key must be text, got {type(k).__name__} {_shown(k)}; "
                                "put it in quotes if it is meant as a key",
                                path=_path_str(path + (str(k),)),
                                line=_line_of(lines, path + (k,)), source=source)
            if isinstance(v, (dict, list)) and id(v) not in sizes:
                stack.append((v, path + (k,), False))


def _ordered_errors(errs: list, lines: dict) -> list:
    """Unknown keys first (a misspelt key is also reported as the key it meant, missing),
    then in the order of the file's lines."""
    def key(err):
        line = _line_of(lines, tuple(err["loc"]))
        return (err["type"] != "extra_forbidden", line if line is not None else 1 << 30)
    return sorted(errs, key=key)


def _also(rest: list, lines: dict, overridden: set, shown: int = 3) -> str:
    """The other problems, named by key and line (none for a top-level key that is missing or
    a value from --set), so that one message lists what to fix."""
    if not rest:
        return ""
    parts = []
    for err in rest[:shown]:
        loc = tuple(err["loc"])
        top_missing = err["type"] == "missing" and len(loc) == 1
        no_line = top_missing or _from_override(loc, overridden, lines)
        line = None if no_line else _line_of(lines, loc)
        where = f"'{_path_str(loc)}'" + (f" (line {line})" if line else "")
        parts.append(f"{where} {_describe_error(err)}")
    tail = f" and {len(rest) - shown} more" if len(rest) > shown else ""
    return f"; also {len(rest)} more problem(s): " + "; ".join(parts) + tail


def case_from_dict(data: Any, *, source: str = "<case>", lines: dict | None = None,
                   overridden: set | None = None) -> Case:
    """Validate a raw mapping into a Case, translating errors into one CaseError."""
    lines = lines or {}
    overridden = overridden or set()
    if not isinstance(data, dict):
        raise CaseError(f"a case file must be a YAML mapping of keys, got {type(data).__name__}",
                        source=source, line=1)
    _check_structure(data, source=source, lines=lines)
    try:
        if isinstance(data.get("sway"), dict):
            from .sway import expand_sway
            data = expand_sway(data)
        case = Case.model_validate(data)
    except ValidationError as e:
        errs = _ordered_errors(e.errors(), lines)
        first = errs[0]
        loc = tuple(first["loc"])
        src = "--set" if _from_override(loc, overridden, lines) else source
        raise CaseError(_describe_error(first) + _also(errs[1:], lines, overridden),
                        path=_path_str(loc) or None,
                        line=_line_of(lines, loc) if src == source else None, source=src) from None
    except RecursionError:
        raise CaseError("the case is nested too deeply", source=source) from None
    check_geometry(case, source=source, lines=lines, overridden=overridden)
    return case


def _wall_particles(L: float, H: float, dx: float, walls) -> float:
    t = 3 * dx
    n = 0.0
    side = (H + (t if "bottom" in walls else 0.0)) * t / dx / dx
    n += side * (("left" in walls) + ("right" in walls))
    if "bottom" in walls:
        n += L * t / dx / dx
    return n


def _check_still_level(case: Case, fail) -> None:
    """The hydrostatic split's reference is the hydrostatic pressure under one still level
    across the tank: refuse it where the fluid starts elsewhere (a dam-break column), since its
    free surface would then fall far from the level and the missing neighbours above it would
    count as p_r, not 0 (solvers/wcsph.py make_rates)."""
    tops = [b.y[1] for b in case.fluid]
    level = case.still_level
    dx, L = case.solver.dx, case.domain.length
    spans = sorted((b.x[0], b.x[1]) for b in case.fluid if b.y[1] > level - 0.5 * dx)
    reach = 0.0
    for a, b in spans:
        if a > reach + dx:
            break
        reach = max(reach, b)
    if min(tops) < level - 0.5 * dx or reach < L - dx:
        fail(("physics", "hydrostatic_split"), "hydrostatic_split needs the fluid to start at "
             f"rest under one still level across the tank; here the fluid at y = {level:g} m "
             f"spans x = 0 to {reach:g} m of the tank's {L:g} m, so its surface would fall far "
             "from that level (a dam break), where the split's reference pressure is wrong")


def check_geometry(case: Case, *, source: str = "<case>", lines: dict | None = None,
                   overridden: set | None = None) -> None:
    """Cross-field checks: fluid and boundaries inside the tank, enough particles per block,
    a particle count, derived quantities and step counts that fit in memory and in floats."""
    lines = lines or {}
    overridden = overridden or set()
    L, H, dx = case.domain.length, case.domain.height, case.solver.dx

    def fail(loc, msg):
        # a cross-field check on a block: --set is to blame if it changed anything inside it
        if _from_override(loc, overridden, {}):
            raise CaseError(msg, path=_path_str(loc), source="--set")
        raise CaseError(msg, path=_path_str(loc), line=_line_of(lines, loc), source=source)

    for i, b in enumerate(case.fluid):
        if b.x[0] < -1e-12 or b.x[1] > L + 1e-12 or b.y[0] < -1e-12 or b.y[1] > H + 1e-12:
            fail(("fluid", i), f"fluid block {b.name!r} x={list(b.x)} y={list(b.y)} lies outside "
                 f"the tank [0, {L}] x [0, {H}]")
    for i, b in enumerate(case.boundaries):
        if b.x[0] < -3 * dx or b.x[1] > L + 3 * dx or b.y[0] < -3 * dx or b.y[1] > H:
            fail(("boundaries", i), f"boundary {b.name!r} x={list(b.x)} y={list(b.y)} lies outside "
                 f"the tank [0, {L}] x [0, {H}]")
        wx, wy = b.x[1] - b.x[0], b.y[1] - b.y[0]
        if b.shape == "circle" and abs(wx - wy) > 1e-9 * max(wx, wy):
            fail(("boundaries", i, "shape"), f"circle {b.name!r} needs a square x by y (got "
                 f"{wx:g} by {wy:g})")
    if not DX_RANGE[0] <= dx <= DX_RANGE[1]:  # h**2, 1/h**2 in the kernels must stay floats
        fail(("solver", "dx"), f"dx={dx} m is outside the range sphsim handles "
             f"[{DX_RANGE[0]:g}, {DX_RANGE[1]:g}] m")
    if dx > min(L, H) / 4:
        fail(("solver", "dx"), f"dx={dx} is too coarse for a {L} x {H} tank (need dx <= {min(L, H) / 4})")
    for i, b in enumerate(case.fluid):
        if min(b.x[1] - b.x[0], b.y[1] - b.y[0]) < MIN_BLOCK_CELLS * dx - 1e-9 * dx:
            fail(("fluid", i), f"fluid block {b.name!r} is {min(b.x[1] - b.x[0], b.y[1] - b.y[0]):g} m "
                 f"thin: fewer than {MIN_BLOCK_CELLS} particle spacings dx={dx} (a kernel "
                 "support of 2h = 2.6 dx would not fit inside it); refine dx")
    # divisions, not dx**2: a tiny dx squared underflows to 0 (division by zero), a huge one
    # overflows (OverflowError); quotients just become inf
    n_est = sum((b.x[1] - b.x[0]) * (b.y[1] - b.y[0]) for b in case.fluid) / dx / dx
    if n_est > MAX_PARTICLES:
        fail(("solver", "dx"), f"dx={dx} gives about {n_est:.3g} fluid particles (limit {MAX_PARTICLES:.0e})")
    # walls and solid boxes are filled on the lattice too (a box in full before its outline is cut)
    n_all = n_est + _wall_particles(L, H, dx, case.domain.walls) + sum(
        (b.x[1] - b.x[0]) * (b.y[1] - b.y[0]) / dx / dx for b in case.boundaries)
    if n_all > MAX_PARTICLES:
        fail(("solver", "dx"), f"dx={dx} gives about {n_all:.3g} particles with the walls and "
             f"boundaries of a {L} x {H} tank (limit {MAX_PARTICLES:.0e})")
    so, ph = case.solver, case.physics
    if so.dt is not None and so.dt > so.end_time:
        fail(("solver", "dt"), f"dt={so.dt} is longer than end_time={so.end_time}")
    if ph.viscosity.model == "laminar" and not ph.viscosity.nu > 0:
        fail(("physics", "viscosity", "nu"), "nu must be > 0 for model=laminar")
    # derived scales must be finite floats (c0**2 in the solvers overflows above ~1e154)
    c0 = case.c0
    c2 = c0 * c0
    B = ph.rho0 * c2 / ph.gamma
    p_max = ph.rho0 * case.g * case.fluid_depth
    if not (0 < c0 and math.isfinite(c2) and 0 < B < math.inf and math.isfinite(p_max)):
        fail(("physics",), f"gravity, rho0, sound_speed_factor and gamma give a sound speed "
             f"c0 = {c0:.3g} m/s, pressure scale rho0 c0^2 / gamma = {B:.3g} Pa and hydrostatic "
             f"pressure {p_max:.3g} Pa that are out of floating-point range")
    h = case.h
    dt = so.dt if so.dt is not None else so.cfl * h / c0
    if ph.viscosity.model == "laminar":
        dt = min(dt, so.cfl_viscous * h * h / ph.viscosity.nu)
    steps = so.end_time / dt if dt > 0 else math.inf
    if not steps <= MAX_STEPS:
        fail(("solver", "end_time"), f"end_time={so.end_time} s needs about {steps:.3g} time steps "
             f"of dt = {dt:.3g} s (limit {MAX_STEPS:.0e})")
    wm = case.wavemaker
    if wm is not None:
        if "left" in case.domain.walls:
            fail(("domain", "walls"), "the piston wavemaker replaces the left wall: remove 'left' "
                 "from domain.walls")
        if wm.kh is not None and not 1e-3 <= wm.kh <= 50:
            fail(("wavemaker", "kh"), f"kh={wm.kh} is outside [0.001, 50]")
        if wm.period is not None and not wm.period * math.sqrt(case.g / case.fluid_depth) > 0.05:
            fail(("wavemaker", "period"), f"period={wm.period} s is too short for the depth")
        if wm.wave_height is not None and wm.wave_height < dx:
            fail(("wavemaker", "wave_height"), f"wave height H={wm.wave_height} m is below one "
                 f"particle spacing dx={dx} m: the wave cannot be resolved (refine dx to H/10 "
                 "for 3% accuracy)")
        if wm.x is not None and not 0 < wm.x < L / 2:
            fail(("wavemaker", "x"), f"paddle position x={wm.x} must lie in (0, {L / 2})")
    if case.physics.hydrostatic_split:
        _check_still_level(case, fail)
    for i, xg in enumerate(case.probes.gauges):
        if not 0 <= xg <= L:
            fail(("probes", "gauges", i), f"gauge x={xg} lies outside the tank [0, {L}]")
    for i, (xp, yp) in enumerate(case.probes.points):
        if not (0 <= xp <= L and 0 <= yp <= H):
            fail(("probes", "points", i), f"probe ({xp}, {yp}) lies outside the tank")
    d = case.damping
    if d is not None:
        if d.x0 is not None and not 0 < d.x0 < L:
            fail(("damping", "x0"), f"damping x0={d.x0} must lie inside the tank (0, {L})")
        if d.length is not None and d.length > L:
            fail(("damping", "length"), f"damping length {d.length} is longer than the tank {L}")
        if d.x0 is None and d.length is None and wm is None:
            fail(("damping",), "give damping.x0 or damping.length (the default, one wave length, "
                 "needs a wavemaker)")
    if case.probes.load_bands and not case.probes.boundary_forces:
        fail(("probes", "load_bands"), "probes.load_bands needs probes.boundary_forces: true "
             "(the bands split the recorded loads)")
    if case.output.wall_loads and not case.probes.boundary_forces:
        fail(("output", "wall_loads"), "output.wall_loads needs probes.boundary_forces: true "
             "(the loads it writes are the recorded ones)")
    snaps = so.end_time / case.output.snapshot_interval
    if not snaps <= MAX_SNAPSHOTS:
        fail(("output", "snapshot_interval"), f"snapshot_interval={case.output.snapshot_interval} s "
             f"gives {snaps:.3g} snapshots up to end_time={so.end_time} s (limit {MAX_SNAPSHOTS:.0e})")


def _decode(raw: bytes, source: str) -> str:
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as e:
        raise CaseError(f"not a UTF-8 text file ({e.reason} at byte {e.start})", source=source,
                        line=raw.count(b"\n", 0, e.start) + 1) from None
    return text.removeprefix("\ufeff")  # a byte-order mark some editors write


def load_case(path: str | Path, overrides: list[str] | None = None) -> Case:
    """Read a YAML case file, apply --set overrides and validate. Raises CaseError."""
    path = Path(path)
    src = str(path)
    try:
        exists, is_dir = path.exists(), path.is_dir()
    except (OSError, ValueError) as e:
        raise CaseError(f"cannot read case file {path}: {e}") from None
    if not exists:
        raise CaseError(f"case file not found: {path}")
    if is_dir:
        raise CaseError(f"{path} is a directory, not a case file")
    try:
        raw = path.read_bytes()
    except OSError as e:
        raise CaseError(f"cannot read case file: {e.strerror}", source=src) from None
    return case_from_text(_decode(raw, src), source=src, overrides=overrides)


_YAML_BREAK = re.compile("\r\n|[\r\n\x85\u2028\u2029]")  # line breaks as yaml counts them


def _yaml_line(text: str, pos: int) -> int:
    """1-based line of character `pos`, counted the way yaml's marks count lines."""
    return len(_YAML_BREAK.findall(text, 0, pos)) + 1


def _bad_scalar_line(text: str) -> int | None:
    """Line of the first scalar that yaml cannot turn into a value (e.g. the date 2024-13-45)."""
    try:
        root = yaml.compose(text, Loader=yaml.SafeLoader)
    except Exception:
        return None
    todo, seen = [root], set()
    while todo:
        node = todo.pop()
        if node is None or id(node) in seen:
            continue
        seen.add(id(node))
        if isinstance(node, yaml.ScalarNode):
            try:
                yaml.constructor.SafeConstructor().construct_object(node)
            except Exception:
                return node.start_mark.line + 1
        elif isinstance(node, yaml.MappingNode):
            for k, v in reversed(node.value):
                todo += [v, k]
        elif isinstance(node, yaml.SequenceNode):
            todo += reversed(node.value)
    return None


def case_from_text(text: str | bytes, *, source: str = "<case>",
                   overrides: list[str] | None = None) -> Case:
    """Parse YAML text (or UTF-8 bytes), apply --set overrides and validate. Raises CaseError."""
    if isinstance(text, (bytes, bytearray)):
        text = _decode(bytes(text), source)
    try:
        data = yaml.safe_load(text)
    except yaml.reader.ReaderError as e:  # a control character, no line mark of its own
        raise CaseError(f"malformed YAML: {str(e).splitlines()[0]}", source=source,
                        line=_yaml_line(text, e.position)) from None
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None) or getattr(e, "context_mark", None)
        problem = getattr(e, "problem", None) or (str(e).splitlines() or ["unreadable"])[0]
        context, cmark = getattr(e, "context", None), getattr(e, "context_mark", None)
        if context and cmark is not None and mark is not None and cmark.line != mark.line:
            problem += f" ({context} at line {cmark.line + 1})"
        raise CaseError(f"malformed YAML: {problem}", source=source,
                        line=mark.line + 1 if mark else None) from None
    except RecursionError:
        raise CaseError("malformed YAML: nested too deeply", source=source) from None
    except Exception as e:  # a scalar yaml resolves but cannot build, e.g. the date 2024-13-45
        raise CaseError(f"malformed YAML: {type(e).__name__}: {e}", source=source,
                        line=_bad_scalar_line(text)) from None
    if data is None:
        raise CaseError("the case file is empty", source=source, line=1)
    lines, dup = _scan(text)
    if dup is not None:
        path, line, first = dup
        raise CaseError(f"duplicate key (first given at line {first})", path=_path_str(path),
                        line=line, source=source)
    overridden = apply_overrides(data, overrides) if overrides else set()
    return case_from_dict(data, source=source, lines=lines, overridden=overridden)


def case_to_yaml(case: Case) -> str:
    """The resolved case (every default filled in) as YAML."""
    return yaml.safe_dump(case.model_dump(mode="json"), sort_keys=False)
