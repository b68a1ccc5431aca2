"""Fuzzing the case loader: every input is either a valid run set-up or one clear CaseError.

Starting from cases/dam_break.yaml, hypothesis deletes keys at any depth, adds unknown keys,
puts values of other types or absurd numbers in, moves sections around, and also feeds random
bytes, random text and truncated or spliced YAML. Any exception other than CaseError, or a
CaseError whose message is not one non-empty line, fails. A case that validates must also
build its particle scene and cost estimate (what `sphsim check` does) when it is small.
"""

import copy
import datetime
import math
import re

import numpy as np
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from sphsim.config import Case, case_from_text, case_to_yaml, load_case
from sphsim.errors import CaseError
from sphsim.estimate import estimate
from sphsim.scene import build_scene
from tests.conftest import CASES

FUZZ = settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
MAX_BUILD = 20_000  # particles: build the scene only below this (fast)

TEXT = (CASES / "dam_break.yaml").read_text()
COARSE_TEXT = TEXT.replace("dx: 0.01", "dx: 0.05")  # same file, quick to build
assert COARSE_TEXT != TEXT
DAM_BREAK = yaml.safe_load(TEXT)
COARSE = copy.deepcopy(DAM_BREAK)
COARSE["solver"]["dx"] = 0.05  # 800 fluid particles: small enough that most valid cases build
WITH_BOX = copy.deepcopy(COARSE)
WITH_BOX["boundaries"] = [{"name": "paddle", "x": [3.0, 3.2], "y": [0.0, 1.0], "layers": 2,
                           "motion": {"type": "sinusoidal", "amplitude": 0.05, "omega": 3.0}}]
BASES = [DAM_BREAK, COARSE, WITH_BOX]

SCHEMA_KEYS = ["name", "domain", "fluid", "solver", "dx", "x", "y", "length", "walls",
               "physics", "gravity", "motion", "type", "dxx", "Solver", "", " ", "<<"]
SPECIAL_NUMBERS = [0, -0.0, -1, 1, 1e-300, 5e-324, 1e-12, 1e12, 1e154, 1e200, 1e300, -1e300,
                   1.7e308, 2**63, 2**64 + 1, -(2**64), 10**400, math.nan, math.inf, -math.inf]

numbers = st.one_of(st.sampled_from(SPECIAL_NUMBERS), st.floats(), st.integers(),
                    st.floats(min_value=-10, max_value=10))
scalars = st.one_of(
    st.none(), st.booleans(), numbers, st.text(max_size=12), st.binary(max_size=6),
    st.dates(min_value=datetime.date(1, 1, 1)),
    st.sampled_from(["", "nan", "inf", "1e-3", "0.01", "yes", "left", "laminar", "[0, 1]"]))
values = st.recursive(scalars, lambda inner: st.one_of(
    st.lists(inner, max_size=3), st.dictionaries(st.text(max_size=6), inner, max_size=3),
    st.lists(numbers, min_size=2, max_size=2)), max_leaves=6)
new_keys = st.one_of(st.sampled_from(SCHEMA_KEYS), st.text(max_size=10), st.integers(),
                     st.booleans(), st.none(), st.floats(allow_nan=False))


def _paths(node, prefix=()):
    """Every key path below the root, containers and leaves."""
    if isinstance(node, dict):
        items = node.items()
    elif isinstance(node, list):
        items = enumerate(node)
    else:
        return
    for k, v in items:
        yield prefix + (k,)
        yield from _paths(v, prefix + (k,))


def _get(node, path):
    for p in path:
        node = node[p]
    return node


def _numbers(node):
    if isinstance(node, dict):
        node = list(node.values())
    if isinstance(node, (list, tuple)):
        for v in node:
            yield from _numbers(v)
    elif isinstance(node, (int, float)) and not isinstance(node, bool):
        yield node


def _particles(case: Case) -> float:
    """Particles build_scene would make (fluid, walls, boxes before their outline is cut)."""
    dx, L, H = case.solver.dx, case.domain.length, case.domain.height
    area = sum((b.x[1] - b.x[0]) * (b.y[1] - b.y[0]) for b in case.fluid)
    area += sum((b.x[1] - b.x[0]) * (b.y[1] - b.y[0]) for b in case.boundaries)
    area += 3 * dx * (2 * (H + 3 * dx) + L)
    return area / dx**2


def check_outcome(load, text=None):
    """Either a valid (and, when small, buildable) Case, or one CaseError of one line."""
    try:
        case = load()
    except CaseError as e:
        msg = str(e)
        assert msg.strip(), "empty error message"
        assert len(msg.splitlines()) == 1, f"message of several lines: {msg!r}"
        assert e.message, "CaseError without a message"
        assert "Traceback" not in msg
        if e.line is not None and isinstance(text, str):
            n_lines = len(re.findall("\r\n|[\r\n\x85\u2028\u2029]", text)) + 1  # as yaml counts
            assert 1 <= e.line <= n_lines, f"line {e.line} is not in the file"
        return None
    assert isinstance(case, Case)
    for x in _numbers(case.model_dump()):
        assert math.isfinite(x), f"non-finite number {x} in a valid case"
    # the resolved case, written out, is a valid case again and the same one
    assert case_from_text(case_to_yaml(case), source="resolved.yaml") == case
    if _particles(case) < MAX_BUILD:
        p = build_scene(case).particles
        for a in (p.x, p.y, p.rho, p.m):
            assert np.all(np.isfinite(a))
        est = estimate(case)  # what `sphsim check` prints
        assert est.format().startswith("# estimate")
        assert math.isfinite(est.dt_rest) and est.dt_rest > 0 and est.steps >= 1
    return case


@st.composite
def mutated_cases(draw):
    data = copy.deepcopy(draw(st.sampled_from(BASES)))
    for _ in range(draw(st.integers(1, 4))):
        paths = list(_paths(data))
        op = draw(st.sampled_from(["delete", "add", "replace", "number", "move", "resize"]))
        if op == "delete":
            path = draw(st.sampled_from(paths))
            parent = _get(data, path[:-1])
            del parent[path[-1]]
        elif op == "add":
            containers = [()] + [p for p in paths if isinstance(_get(data, p), dict)]
            parent = _get(data, draw(st.sampled_from(containers)))
            parent[draw(new_keys)] = draw(values)
        elif op == "replace":
            path = draw(st.sampled_from(paths))
            _get(data, path[:-1])[path[-1]] = draw(values)
        elif op == "number":
            nums = [p for p in paths if isinstance(_get(data, p), (int, float))
                    and not isinstance(_get(data, p), bool)]
            if nums:
                path = draw(st.sampled_from(nums))
                old = _get(data, path)
                try:
                    old = float(old)
                except OverflowError:  # an int like 10**400 put in by an earlier mutation
                    old = 1e300
                new = draw(st.one_of(numbers, st.sampled_from([-old, old * 1e6, old * 1e-6,
                                                               old * 1e300])))
                _get(data, path[:-1])[path[-1]] = new
        elif op == "move":  # a section where another belongs: a plausible-looking mistake
            src, dst = draw(st.sampled_from(paths)), draw(st.sampled_from(paths))
            value = copy.deepcopy(_get(data, src))
            _get(data, dst[:-1])[dst[-1]] = value
        elif op == "resize":
            lists = [p for p in paths if isinstance(_get(data, p), list)]
            if lists:
                lst = _get(data, draw(st.sampled_from(lists)))
                if lst and draw(st.booleans()):
                    lst.pop(draw(st.integers(0, len(lst) - 1)))
                else:
                    lst.append(copy.deepcopy(lst[0]) if lst else draw(values))
        if not isinstance(data, dict) or not paths:
            break
    return data


@FUZZ
@given(mutated_cases())
def test_mutated_case_dicts(data):
    text = yaml.safe_dump(data, allow_unicode=True, sort_keys=False)
    check_outcome(lambda: case_from_text(text, source="fuzz.yaml"), text)


@FUZZ
@given(st.binary(max_size=300))
def test_random_bytes(tmp_path_factory, raw):
    path = tmp_path_factory.getbasetemp() / "fuzz_bytes.yaml"
    path.write_bytes(raw)
    check_outcome(lambda: load_case(path))
    check_outcome(lambda: case_from_text(raw, source="fuzz.yaml"))


@FUZZ
@given(st.text(max_size=300))
def test_random_text(text):
    check_outcome(lambda: case_from_text(text, source="fuzz.yaml"), text)


@FUZZ
@given(st.data())
def test_truncated_and_spliced_yaml(data):
    n = data.draw(st.integers(0, len(COARSE_TEXT)), label="cut")
    text = COARSE_TEXT[:n]
    if data.draw(st.booleans(), label="splice"):
        at = data.draw(st.integers(0, len(text)), label="at")
        junk = data.draw(st.one_of(
            st.text(max_size=20),
            st.sampled_from(["\t", ":", "- ", "[", "]", "{", "&a ", "*a", "*b", "!!binary ",
                             "!!python/object:os.system ", "? ", "---\n", "...\n", "\x00",
                             "\ufeff", "%YAML 1.1\n", "'", '"', "\n  ", "<<: *a\n"])),
            label="junk")
        text = text[:at] + junk + text[at:]
    overrides = data.draw(st.lists(st.sampled_from(
        ["solver.dx=0.05", "solver.dx=abc", "solver.dx=-1", "fluid[0].x=[0, 0.5]",
         "fluid[9].x=1", "physics.gravity=[0, .inf]", "solver.end_time=2024-13-45", "a.b.c=1",
         "[0]=1", "output=5", "solver=null"]), max_size=2), label="overrides")
    check_outcome(lambda: case_from_text(text, source="fuzz.yaml", overrides=overrides), text)


@FUZZ
@given(st.data())
def test_yaml_line_edits(data):
    """Replace the value on one line of the case file by random YAML-ish text."""
    lines = COARSE_TEXT.splitlines()
    i = data.draw(st.integers(0, len(lines) - 1), label="line")
    key = lines[i].split(":", 1)[0] if ":" in lines[i] else lines[i]
    value = data.draw(st.one_of(
        st.text(max_size=15),
        st.sampled_from(["", "~", ".nan", "-.inf", "1e999", "-0.0", "0x1F", "0o17", "1_000",
                         "2024-01-01", "2024-13-45", "2001-12-14t21:59:43.10-99:99", "yes",
                         "[]", "{}", "[1, 2, 3]", "!!set {a, b}", "!!binary aGk=", "&x 1",
                         "*x", "|\n  text", ">-"])), label="value")
    lines[i] = f"{key}: {value}"
    text = "\n".join(lines) + "\n"
    check_outcome(lambda: case_from_text(text, source="fuzz.yaml"), text)
