"""Case files: pydantic models of a case, YAML loading that keeps line numbers, --set overrides.

Every field carries its unit and a description; unknown keys are rejected. `load_case` is
the only entry point the rest of sphsim uses: it returns a validated, resolved `Case` or raises
`CaseError` naming the key path and the line of the file.
"""

from __future__ import annotations

import difflib
import math
import typing
from pathlib import Path
from typing import Annotated, Any, Literal

import yaml
from pydantic import (BaseModel, BeforeValidator, ConfigDict, Field, ValidationError,
                      field_validator, model_validator)

from .errors import CaseError


def _not_bool(v: Any) -> Any:
    """YAML reads true/false/yes/no/on/off as booleans; pydantic would turn them into 1 and 0."""
    if isinstance(v, bool):
        raise ValueError("expected a number, not true/false")
    return v


Float = Annotated[float, BeforeValidator(_not_bool)]
Int = Annotated[int, BeforeValidator(_not_bool)]
Pos = Annotated[Float, Field(gt=0)]
NonNeg = Annotated[Float, Field(ge=0)]
Range = tuple[Float, Float]

# limits that keep a case from exhausting memory or overflowing the estimates
MAX_PARTICLES = 5e7
MAX_STEPS = 1e15
MAX_SNAPSHOTS = 1e9
MAX_VALUES = 100_000  # scalars and containers in a case, aliases expanded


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
    axis: Literal["x", "y"] = _f("x", "", "direction of a sinusoidal motion")
    amplitude: NonNeg = _f(0.0, "m", "displacement amplitude A of x(t) = A sin(omega t)")
    omega: NonNeg = _f(0.0, "rad/s", "angular frequency of a sinusoidal motion")
    ramp: NonNeg = _f(0.0, "s", "duration of the smooth start-up ramp (0: none)")


class Boundary(_Model):
    """A solid rectangle of boundary particles (an obstacle, a paddle), optionally moving."""

    name: str = _f(..., "", "boundary tag; recorded with every particle of it")
    x: Range = _f(..., "m", "x range of the solid rectangle")
    y: Range = _f(..., "m", "y range of the solid rectangle")
    layers: Annotated[Int, Field(ge=1, le=1000)] = _f(
        3, "", "particle layers inside the outline (3 as in the seed paper; large fills it)")
    motion: Motion = Field(default_factory=Motion, description="prescribed motion")

    @field_validator("x", "y")
    @classmethod
    def _ordered(cls, v, info):
        return _ordered_range(info.field_name, v)


class Viscosity(_Model):
    """Viscous term: Monaghan (1992) artificial viscosity or Morris et al. (1997) laminar."""

    model: Literal["artificial", "laminar", "none"] = _f("artificial", "", "viscosity model")
    alpha: NonNeg = _f(0.01, "", "artificial viscosity coefficient alpha (Monaghan 1992)")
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
    density_diffusion: DensityDiffusion = Field(
        default_factory=DensityDiffusion, description="delta-SPH term")


class Solver(_Model):
    scheme: Literal["wcsph", "isph"] = _f("wcsph", "", "solver: weakly compressible or incompressible")
    dx: Pos = _f(..., "m", "initial particle spacing")
    kernel: Literal["quartic", "wendland"] = _f(
        "quartic", "", "smoothing kernel: Liu & Liu quartic (seed) or Wendland C2; support 2h")
    h_factor: Annotated[Float, Field(ge=1.0, le=2.0)] = _f(1.3, "", "smoothing length h / dx")
    cfl: Annotated[Float, Field(gt=0, le=1)] = _f(
        0.2, "", "acoustic CFL number: dt <= cfl h / (c0 + max|v|)")
    cfl_force: Annotated[Float, Field(gt=0, le=1)] = _f(
        0.25, "", "force limit: dt <= cfl_force sqrt(h / max|a|)")
    cfl_viscous: Annotated[Float, Field(gt=0, le=1)] = _f(
        0.125, "", "viscous limit: dt <= cfl_viscous h^2 / nu")
    dt: Pos | None = _f(None, "s", "fixed time step instead of the adaptive one (checked against the limits)")
    end_time: Pos = _f(..., "s", "simulated time to run")
    check_every: Annotated[Int, Field(ge=1)] = _f(10, "steps", "blow-up checks every this many steps")
    density_range: Range = _f(
        (0.8, 1.25), "", "allowed fluid density / rho0; outside it the run stops")
    max_lost_fraction: Annotated[Float, Field(ge=0, le=1)] = _f(
        0.01, "", "fraction of fluid particles allowed to leave the domain before the run stops")
    dt_floor_fraction: Annotated[Float, Field(gt=0, lt=1)] = _f(
        1e-3, "", "the run stops when dt falls below this fraction of the initial dt")

    @field_validator("density_range")
    @classmethod
    def _density_range(cls, v):
        lo, hi = v
        if not (0 < lo < 1 < hi):
            raise ValueError(f"density_range must satisfy 0 < low < 1 < high, got [{lo}, {hi}]")
        return v


class Probes(_Model):
    surge_front: bool = _f(False, "", "record the x of the foremost fluid particle (dam-break front)")
    boundary_forces: bool = _f(
        False, "", "record the force per unit length of the fluid on each boundary tag")


class Output(_Model):
    path: str = _f("result.nc", "", "NetCDF result file (relative to the working directory)")
    snapshot_interval: Pos = _f(0.05, "s", "simulated time between particle snapshots")
    series_interval: NonNeg = _f(0.0, "s", "simulated time between time-series rows (0: every step)")
    checkpoint_interval: Pos | None = _f(
        None, "s", "simulated time between checkpoints (default: the snapshot interval)")
    precision: Literal["float32", "float64"] = _f("float32", "", "precision of snapshot fields")
    flush_seconds: Pos = _f(5.0, "s (wall)", "time-series rows are flushed to disk at least this often")


class Reference(_Model):
    """What postprocess compares the run with."""

    kind: Literal["none", "hydrostatic", "martin_moyce"] = _f("none", "", "reference solution")
    column_width: Pos | None = _f(None, "m", "dam-break column width a (Martin & Moyce)")
    column_height: Pos | None = _f(None, "m", "dam-break column height (2a for n^2 = 2)")


class Case(_Model):
    """A complete sphsim case."""

    name: str = _f("case", "", "case name")
    description: str = _f("", "", "what the case shows")
    domain: Domain
    fluid: list[FluidBlock] = Field(..., min_length=1, description="fluid blocks")
    boundaries: list[Boundary] = Field(default_factory=list, description="extra solid boundaries")
    physics: Physics = Field(default_factory=Physics)
    solver: Solver
    probes: Probes = Field(default_factory=Probes)
    output: Output = Field(default_factory=Output)
    reference: Reference = Field(default_factory=Reference)

    # derived quantities, one place each
    @property
    def h(self) -> float:
        return self.solver.h_factor * self.solver.dx

    @property
    def g(self) -> float:
        return math.hypot(*self.physics.gravity)

    @property
    def fluid_depth(self) -> float:
        return max(b.y[1] for b in self.fluid) - min(b.y[0] for b in self.fluid)

    @property
    def c0(self) -> float:
        return self.physics.sound_speed_factor * math.sqrt(max(self.g, 1e-12) * self.fluid_depth)

    @property
    def checkpoint_interval(self) -> float:
        return self.output.checkpoint_interval or self.output.snapshot_interval


# ---------------------------------------------------------------- YAML with line numbers

def _line_map(text: str) -> dict[tuple, int]:
    """Map each key path (tuple of keys / indices) of a YAML document to its 1-based line."""
    lines: dict[tuple, int] = {}
    try:
        root = yaml.compose(text, Loader=yaml.SafeLoader)
    except yaml.YAMLError:
        return lines

    def walk(node, path):
        lines[path] = node.start_mark.line + 1
        if isinstance(node, yaml.MappingNode):
            for k, v in node.value:
                key = k.value
                lines[path + (key,)] = k.start_mark.line + 1
                walk(v, path + (key,))
                lines[path + (key,)] = k.start_mark.line + 1
        elif isinstance(node, yaml.SequenceNode):
            for i, v in enumerate(node.value):
                walk(v, path + (i,))

    if root is not None:
        walk(root, ())
    return lines


def _path_str(loc) -> str:
    out = ""
    for p in loc:
        if isinstance(p, int):
            out += f"[{p}]"
        else:
            out += ("." if out else "") + str(p)
    return out


def _parse_override(item: str) -> tuple[list, Any]:
    if "=" not in item:
        raise CaseError(f"override '{item}' must look like key.path=value", source="--set")
    key, raw = item.split("=", 1)
    key = key.strip()
    if not key:
        raise CaseError(f"override '{item}' has an empty key", source="--set")
    try:
        value = yaml.safe_load(raw)
    except yaml.YAMLError:
        value = raw
    path: list = []
    for part in key.split("."):
        while "[" in part:
            head, rest = part.split("[", 1)
            if head:
                path.append(head)
            idx, part = rest.split("]", 1)
            try:
                path.append(int(idx))
            except ValueError:
                raise CaseError(f"bad index '[{idx}]' in override '{item}'", source="--set")
        if part:
            path.append(part)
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


def _describe_error(err: dict) -> str:
    typ = err.get("type", "")
    msg = err.get("msg", "invalid value")
    if typ == "extra_forbidden":
        return "unknown key (not part of the case schema; see `sphsim schema`)"
    if typ == "missing":
        return "required key is missing"
    inp = err.get("input")
    shown = repr(inp)
    if len(shown) > 60:
        shown = shown[:57] + "..."
    if isinstance(inp, (dict, list)) and typ not in ("value_error",):
        return f"{msg}"
    return f"{msg} (got {shown})"


def case_from_dict(data: Any, *, source: str = "<case>", lines: dict | None = None,
                   overridden: set | None = None) -> Case:
    """Validate a raw mapping into a Case, translating errors into one CaseError."""
    lines = lines or {}
    overridden = overridden or set()
    if not isinstance(data, dict):
        raise CaseError(f"a case file must be a YAML mapping of keys, got {type(data).__name__}",
                        source=source, line=1)
    try:
        case = Case.model_validate(data)
    except ValidationError as e:
        errs = e.errors()
        first = errs[0]
        loc = tuple(first["loc"])
        line = None
        for n in range(len(loc), -1, -1):
            if loc[:n] in lines:
                line = lines[loc[:n]]
                break
        src = "--set" if any(loc[: len(o)] == o for o in overridden) else source
        more = f" (and {len(errs) - 1} more problem(s))" if len(errs) > 1 else ""
        raise CaseError(_describe_error(first) + more, path=_path_str(loc) or None,
                        line=line if src == source else None, source=src) from None
    check_geometry(case, source=source, lines=lines)
    return case


def check_geometry(case: Case, *, source: str = "<case>", lines: dict | None = None) -> None:
    """Cross-field checks: fluid and boundaries inside the tank, enough particles per block."""
    lines = lines or {}
    L, H, dx = case.domain.length, case.domain.height, case.solver.dx

    def fail(loc, msg):
        raise CaseError(msg, path=_path_str(loc), line=lines.get(loc), source=source)

    for i, b in enumerate(case.fluid):
        if b.x[0] < -1e-12 or b.x[1] > L + 1e-12 or b.y[0] < -1e-12 or b.y[1] > H + 1e-12:
            fail(("fluid", i), f"fluid block '{b.name}' x={list(b.x)} y={list(b.y)} lies outside "
                 f"the tank [0, {L}] x [0, {H}]")
        if min(b.x[1] - b.x[0], b.y[1] - b.y[0]) < dx:
            fail(("fluid", i), f"fluid block '{b.name}' is thinner than one particle spacing dx={dx}")
    for i, b in enumerate(case.boundaries):
        if b.x[0] < -3 * dx or b.x[1] > L + 3 * dx or b.y[0] < -3 * dx or b.y[1] > H:
            fail(("boundaries", i), f"boundary '{b.name}' x={list(b.x)} y={list(b.y)} lies outside "
                 f"the tank [0, {L}] x [0, {H}]")
    if dx > min(L, H) / 4:
        fail(("solver", "dx"), f"dx={dx} is too coarse for a {L} x {H} tank (need dx <= {min(L, H) / 4})")
    n_est = sum((b.x[1] - b.x[0]) * (b.y[1] - b.y[0]) for b in case.fluid) / dx**2
    if n_est > 5e7:
        fail(("solver", "dx"), f"dx={dx} gives about {n_est:.3g} fluid particles (limit 5e7)")
    if case.solver.dt is not None and case.solver.dt > case.solver.end_time:
        fail(("solver", "dt"), f"dt={case.solver.dt} is longer than end_time={case.solver.end_time}")


def load_case(path: str | Path, overrides: list[str] | None = None) -> Case:
    """Read a YAML case file, apply --set overrides and validate. Raises CaseError."""
    path = Path(path)
    src = str(path)
    if not path.exists():
        raise CaseError(f"case file not found: {path}")
    if path.is_dir():
        raise CaseError(f"{path} is a directory, not a case file")
    try:
        raw = path.read_bytes()
        text = raw.decode("utf-8")
    except UnicodeDecodeError as e:
        raise CaseError(f"not a UTF-8 text file ({e.reason} at byte {e.start})", source=src) from None
    except OSError as e:
        raise CaseError(f"cannot read case file: {e.strerror}", source=src) from None
    return case_from_text(text, source=src, overrides=overrides)


def case_from_text(text: str, *, source: str = "<case>", overrides: list[str] | None = None) -> Case:
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        problem = getattr(e, "problem", None) or str(e).splitlines()[0]
        raise CaseError(f"malformed YAML: {problem}", source=source,
                        line=mark.line + 1 if mark else None) from None
    except (ValueError, RecursionError) as e:  # pragma: no cover - exotic scalars
        raise CaseError(f"malformed YAML: {e}", source=source) from None
    if data is None:
        raise CaseError("the case file is empty", source=source, line=1)
    lines = _line_map(text)
    overridden = apply_overrides(data, overrides) if overrides else set()
    return case_from_dict(data, source=source, lines=lines, overridden=overridden)


def case_to_yaml(case: Case) -> str:
    """The resolved case (every default filled in) as YAML."""
    return yaml.safe_dump(case.model_dump(mode="json"), sort_keys=False)
