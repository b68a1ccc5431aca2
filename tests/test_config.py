"""Case-file validation: every bad input is one CaseError naming the key path and the line.

Each test writes a small case file and checks the exact key path, the line of the offending
key in that file, and that the message says what was expected.
"""

import math

import pytest
import yaml
from typer.testing import CliRunner

from sphsim.cli import app
from sphsim.config import Case, case_from_dict, case_from_text, case_to_yaml, load_case
from sphsim.errors import CaseError
from tests.conftest import CASES

# line numbers of the keys of BASE, used by the tests below
BASE = """\
name: t
domain:
  length: 1.0
  height: 0.7
fluid:
  - name: water
    x: [0.0, 1.0]
    y: [0.0, 0.5]
solver:
  dx: 0.05
  end_time: 0.1
"""
L_NAME, L_DOMAIN, L_LENGTH, L_FLUID, L_BLOCK, L_X, L_SOLVER, L_DX = 1, 2, 3, 5, 6, 7, 9, 10


def write(tmp_path, text, name="case.yaml"):
    p = tmp_path / name
    p.write_bytes(text.encode() if isinstance(text, str) else text)
    return p


def error(tmp_path, text, overrides=None) -> CaseError:
    """The CaseError that loading `text` from a file raises (fails if it loads)."""
    p = write(tmp_path, text)
    with pytest.raises(CaseError) as info:
        load_case(p, overrides)
    e = info.value
    msg = str(e)
    assert msg and len(msg.splitlines()) == 1, msg
    return e


def replace_line(text, lineno, new):
    lines = text.splitlines()
    lines[lineno - 1] = new
    return "\n".join(lines) + "\n"


def insert_after(text, lineno, new):
    lines = text.splitlines()
    lines.insert(lineno, new)
    return "\n".join(lines) + "\n"


# ---------------------------------------------------------------- valid cases and defaults

@pytest.mark.parametrize("name", ["hydrostatic", "dam_break"])
def test_bundled_cases_load(name):
    case = load_case(CASES / f"{name}.yaml")
    assert isinstance(case, Case)
    assert case.name == name


def test_defaults_resolve(tmp_path):
    case = load_case(write(tmp_path, BASE))
    so = case.solver
    assert so.h_factor == 1.3
    assert case.h == pytest.approx(1.3 * 0.05)
    assert so.scheme == "wcsph" and so.kernel == "quartic" and so.dt is None
    assert case.domain.walls == ["left", "right", "bottom"]
    assert case.physics.rho0 == 1000.0 and case.physics.gravity == (0.0, -9.81)
    assert case.checkpoint_interval == case.output.snapshot_interval
    # the resolved case written out loads again to the same case
    assert case_from_text(case_to_yaml(case)) == case


def test_aliases_and_merge_keys_work(tmp_path):
    text = BASE.replace("fluid:\n  - name: water",
                        "fluid:\n  - &blk\n    name: water") + \
        "boundaries:\n  - <<: *blk\n    name: box\n    x: [0.4, 0.6]\n"
    case = load_case(write(tmp_path, text))
    assert case.boundaries[0].name == "box" and case.boundaries[0].y == (0.0, 0.5)


# ---------------------------------------------------------------- wrong or unknown keys

def test_unknown_top_level_key(tmp_path):
    e = error(tmp_path, BASE + "bogus: 1\n")
    assert (e.path, e.line) == ("bogus", 12)
    assert "unknown key" in e.message and "solver" in e.message  # lists the keys expected
    assert str(e).startswith(f"{tmp_path / 'case.yaml'}:12, key 'bogus': ")


def test_unknown_nested_key_suggests_the_right_one(tmp_path):
    e = error(tmp_path, insert_after(BASE, L_DX, "  dxx: 0.05"))
    assert (e.path, e.line) == ("solver.dxx", L_DX + 1)
    assert "unknown key" in e.message and "did you mean 'dx'" in e.message


def test_unknown_key_in_a_list_item(tmp_path):
    e = error(tmp_path, insert_after(BASE, L_X, "    z: [0, 1]"))
    assert (e.path, e.line) == ("fluid[0].z", L_X + 1)


def test_missing_required_key(tmp_path):
    lines = BASE.splitlines()
    del lines[L_DX - 1]
    e = error(tmp_path, "\n".join(lines) + "\n")
    assert (e.path, e.line) == ("solver.dx", L_SOLVER)  # the line of the mapping that lacks it
    assert "required key is missing" in e.message and "particle spacing" in e.message


def test_missing_required_section(tmp_path):
    e = error(tmp_path, BASE.replace("domain:\n  length: 1.0\n  height: 0.7\n", ""))
    assert e.path == "domain" and e.line == 1 and "missing" in e.message


def test_non_text_key(tmp_path):
    e = error(tmp_path, BASE + "1: 2\n")
    assert (e.path, e.line) == ("1", 12)
    assert "key must be text" in e.message


def test_unhashable_key(tmp_path):
    e = error(tmp_path, BASE + "? [a]\n: 3\n")
    assert e.line == 12 and "malformed YAML" in e.message


def test_duplicate_key(tmp_path):
    e = error(tmp_path, insert_after(BASE, L_DX, "  dx: 0.02"))
    assert (e.path, e.line) == ("solver.dx", L_DX + 1)
    assert f"first given at line {L_DX}" in e.message


# ---------------------------------------------------------------- wrong values

def test_wrong_type(tmp_path):
    e = error(tmp_path, replace_line(BASE, L_DX, "  dx: abc"))
    assert (e.path, e.line) == ("solver.dx", L_DX)
    assert "valid number" in e.message and "'abc'" in e.message


@pytest.mark.parametrize("value", ["-0.05", "0", "0.0"])
def test_negative_or_zero_spacing(tmp_path, value):
    e = error(tmp_path, replace_line(BASE, L_DX, f"  dx: {value}"))
    assert (e.path, e.line) == ("solver.dx", L_DX)
    assert "greater than 0" in e.message


@pytest.mark.parametrize("value", [".nan", ".inf", "-.inf", "'nan'"])
def test_non_finite_numbers(tmp_path, value):
    e = error(tmp_path, replace_line(BASE, L_LENGTH, f"  length: {value}"))
    assert (e.path, e.line) == ("domain.length", L_LENGTH)
    assert "finite number" in e.message


def test_non_finite_in_a_pair(tmp_path):
    e = error(tmp_path, replace_line(BASE, L_X, "    x: [0.0, .nan]"))
    assert (e.path, e.line) == ("fluid[0].x[1]", L_X)
    assert "finite number" in e.message


def test_boolean_is_not_a_number(tmp_path):
    e = error(tmp_path, replace_line(BASE, L_DX, "  dx: yes"))
    assert (e.path, e.line) == ("solver.dx", L_DX)
    assert "expected a number" in e.message


def test_date_where_text_is_expected(tmp_path):
    e = error(tmp_path, replace_line(BASE, L_NAME, "name: 2024-01-01"))
    assert (e.path, e.line) == ("name", L_NAME)
    assert "valid string" in e.message and "quotes" in e.message


def test_impossible_date(tmp_path):
    e = error(tmp_path, replace_line(BASE, L_NAME, "name: 2024-13-45"))
    assert e.line == L_NAME and "malformed YAML" in e.message


def test_choice_lists_the_options(tmp_path):
    e = error(tmp_path, insert_after(BASE, L_DX, "  kernel: cubic"))
    assert (e.path, e.line) == ("solver.kernel", L_DX + 1)
    assert "'quartic' or 'wendland'" in e.message


def test_section_that_is_not_a_mapping(tmp_path):
    e = error(tmp_path, BASE.replace("solver:\n  dx: 0.05\n  end_time: 0.1\n", "solver: 5\n"))
    assert (e.path, e.line) == ("solver", L_SOLVER)
    assert "expected a mapping" in e.message


def test_inverted_range(tmp_path):
    e = error(tmp_path, replace_line(BASE, L_X, "    x: [1.0, 0.0]"))
    assert (e.path, e.line) == ("fluid[0].x", L_X)
    assert "high > low" in e.message


def test_fluid_block_outside_the_tank(tmp_path):
    e = error(tmp_path, replace_line(BASE, L_X, "    x: [0.0, 2.0]"))
    assert (e.path, e.line) == ("fluid[0]", L_BLOCK)
    assert "outside the tank" in e.message and "water" in e.message


def test_spacing_too_coarse(tmp_path):
    e = error(tmp_path, replace_line(BASE, L_DX, "  dx: 0.5"))
    assert (e.path, e.line) == ("solver.dx", L_DX) and "too coarse" in e.message


def test_too_many_wall_particles(tmp_path):
    # a few fluid particles but a 1e6 m long tank: the wall alone would take gigabytes
    text = replace_line(BASE, L_LENGTH, "  length: 1.0e+6")
    e = error(tmp_path, replace_line(text, L_DX, "  dx: 0.001"))
    assert (e.path, e.line) == ("solver.dx", L_DX) and "walls" in e.message


def test_sound_speed_out_of_float_range(tmp_path):
    e = error(tmp_path, BASE + "physics:\n  sound_speed_factor: 1.0e+200\n")
    assert (e.path, e.line) == ("physics", 12) and "floating-point range" in e.message


def test_laminar_viscosity_needs_nu(tmp_path):
    e = error(tmp_path, BASE + "physics:\n  viscosity: {model: laminar, nu: 0}\n")
    assert (e.path, e.line) == ("physics.viscosity.nu", 13)


def test_end_time_needing_too_many_steps(tmp_path):
    e = error(tmp_path, BASE.replace("end_time: 0.1", "end_time: 1.0e+300"))
    assert (e.path, e.line) == ("solver.end_time", 11) and "time steps" in e.message


# ---------------------------------------------------------------- unreadable files

def test_malformed_yaml_reports_the_line(tmp_path):
    e = error(tmp_path, replace_line(BASE, L_DX, "  dx: 0.05: 3"))
    assert e.line == L_DX and e.path is None and "malformed YAML" in e.message


def test_unclosed_bracket_reports_the_line(tmp_path):
    e = error(tmp_path, replace_line(BASE, L_X, "    x: [0.0, 1.0"))
    assert e.line == L_X + 1 and "malformed YAML" in e.message and f"line {L_X}" in e.message


def test_tab_indentation(tmp_path):
    e = error(tmp_path, replace_line(BASE, L_DX, "\tdx: 0.05"))
    assert e.line == L_DX and "'\\t'" in e.message


def test_missing_file(tmp_path):
    with pytest.raises(CaseError, match="case file not found"):
        load_case(tmp_path / "nope.yaml")


def test_directory_instead_of_file(tmp_path):
    with pytest.raises(CaseError, match="is a directory"):
        load_case(tmp_path)


def test_garbage_bytes(tmp_path):
    e = error(tmp_path, BASE.encode() + b"\xff\xfe\x00\x81garbage\n")
    assert e.line == 12 and "not a UTF-8 text file" in e.message


def test_control_characters(tmp_path):
    e = error(tmp_path, BASE + "x: a\x00b\n")
    assert e.line == 12 and "malformed YAML" in e.message and "\x00" not in str(e)


def test_binary_junk_from_the_start(tmp_path):
    e = error(tmp_path, b"\x89PNG\r\n\x1a\n" + bytes(range(256)))
    assert e.line == 1 and "at byte 0" in e.message


@pytest.mark.parametrize("text", ["", "\n\n", "# only a comment\n", "~\n"])
def test_empty_file(tmp_path, text):
    e = error(tmp_path, text)
    assert e.line == 1 and "empty" in e.message


@pytest.mark.parametrize("text", ["- a\n- b\n", "just text\n", "42\n"])
def test_top_level_not_a_mapping(tmp_path, text):
    e = error(tmp_path, text)
    assert e.line == 1 and "must be a YAML mapping" in e.message


def test_utf8_byte_order_mark_is_accepted(tmp_path):
    case = load_case(write(tmp_path, b"\xef\xbb\xbf" + BASE.encode()))
    assert case.name == "t"


def test_recursive_alias(tmp_path):
    e = error(tmp_path, BASE + "boundaries: &b [*b]\n")
    assert e.path == "boundaries[0]" and e.line == 12 and "refers to" in e.message


def test_alias_bomb_is_refused_quickly(tmp_path):
    bomb = "a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n" + "".join(
        f"a{i}: &a{i} [{', '.join([f'*a{i - 1}'] * 10)}]\n" for i in range(1, 9))
    e = error(tmp_path, BASE + bomb)  # 10^9 values if expanded
    assert "more than" in e.message


def test_deep_nesting(tmp_path):
    e = error(tmp_path, BASE + "deep: " + "[" * 5000 + "]" * 5000 + "\n")
    assert "YAML" in e.message or "deep" in e.message


def test_messages_are_one_line_even_with_newlines_in_keys(tmp_path):
    e = error(tmp_path, BASE + '"bad\\nkey\\u2028": 1\n')
    assert e.line == 12 and "\n" not in str(e) and "\\n" in str(e)


def test_case_from_dict_without_lines():
    data = yaml.safe_load(BASE)
    data["solver"]["dx"] = math.nan
    with pytest.raises(CaseError) as info:
        case_from_dict(data, source="dict")
    assert info.value.path == "solver.dx" and info.value.line is None


# ---------------------------------------------------------------- --set overrides

def test_override_changes_the_value(tmp_path):
    case = load_case(write(tmp_path, BASE), ["solver.dx=0.02"])
    assert case.solver.dx == 0.02 and case.h == pytest.approx(1.3 * 0.02)
    case = load_case(CASES / "dam_break.yaml", ["solver.dx=0.05", "fluid[0].name=col",
                                                 "physics.viscosity.alpha=0.05"])
    assert (case.solver.dx, case.fluid[0].name, case.physics.viscosity.alpha) == (0.05, "col", 0.05)


@pytest.mark.parametrize("item, path", [
    ("solver.dx=abc", "solver.dx"),
    ("solver.dx=-1", "solver.dx"),
    ("solver.dx=.nan", "solver.dx"),
    ("solvr.dx=0.02", "solvr"),
    ("solver.dx=0.5", "solver.dx"),  # valid number, geometry check fails
])
def test_bad_override_is_reported_as_set(tmp_path, item, path):
    e = error(tmp_path, BASE, [item])
    assert e.source == "--set" and e.path == path and e.line is None
    assert str(e).startswith(f"--set, key '{path}': ")


@pytest.mark.parametrize("item", ["solver.dx", "=1", ".=1", "fluid[3].x=[0, 1]",
                                  "fluid[-5].x=[0, 1]", "fluid[a].x=1", "fluid[0.x=1",
                                  "solver.dx.deeper=1", "name[0]=x"])
def test_malformed_override(tmp_path, item):
    e = error(tmp_path, BASE, [item])
    assert e.source == "--set"


def test_error_in_file_is_not_blamed_on_override(tmp_path):
    e = error(tmp_path, replace_line(BASE, L_LENGTH, "  length: -1"), ["solver.dx=0.02"])
    assert (e.source, e.path, e.line) == (str(tmp_path / "case.yaml"), "domain.length", L_LENGTH)


def test_wall_loads_and_load_bands_need_the_recorded_forces(tmp_path):
    e = error(tmp_path, BASE, ["output.wall_loads=true"])
    assert e.path == "output.wall_loads" and "probes.boundary_forces" in e.message
    e = error(tmp_path, BASE, ["probes.load_bands=true"])
    assert e.path == "probes.load_bands" and "probes.boundary_forces" in e.message
    case = load_case(write(tmp_path, BASE), ["output.wall_loads=true",
                                             "probes.boundary_forces=true"])
    assert case.output.wall_loads


# ---------------------------------------------------------------- the command line

runner = CliRunner()


def test_cli_check_bad_case_exits_2_with_one_line(tmp_path):
    bad = write(tmp_path, replace_line(BASE, L_DX, "  dx: abc"), "bad.yaml")
    r = runner.invoke(app, ["check", str(bad)])
    assert r.exit_code == 2
    err = r.stderr.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error: ")
    assert f"bad.yaml:{L_DX}" in err[0] and "key 'solver.dx'" in err[0]
    assert "Traceback" not in r.output and r.stdout == ""


def test_cli_check_missing_file_exits_2(tmp_path):
    r = runner.invoke(app, ["check", str(tmp_path / "none.yaml")])
    assert r.exit_code == 2 and r.stderr.startswith("error: case file not found")
    assert "Traceback" not in r.output


def test_cli_bad_override_exits_2(tmp_path):
    r = runner.invoke(app, ["check", str(write(tmp_path, BASE)), "--set", "solver.dx=zero"])
    assert r.exit_code == 2 and r.stderr.startswith("error: --set, key 'solver.dx'")


def test_cli_debug_shows_the_exception(tmp_path):
    bad = write(tmp_path, replace_line(BASE, L_DX, "  dx: abc"), "bad.yaml")
    r = runner.invoke(app, ["--debug", "check", str(bad)])
    assert r.exit_code != 0
    assert isinstance(r.exception, CaseError) and r.exc_info is not None
    assert r.exception.path == "solver.dx" and r.exception.line == L_DX
    # and without --debug again, no exception escapes
    r = runner.invoke(app, ["check", str(bad)])
    assert r.exit_code == 2 and isinstance(r.exception, SystemExit)


@pytest.mark.parametrize("name", ["hydrostatic", "dam_break"])
def test_cli_check_valid_case(name):
    r = runner.invoke(app, ["check", "--quiet", str(CASES / f"{name}.yaml"),
                            "--set", "solver.dx=0.05"])
    assert r.exit_code == 0, r.output
    assert "particles: fluid" in r.stdout and "steps:" in r.stdout and r.stderr == ""


def test_a_misspelt_section_is_named_first_and_the_missing_one_after(tmp_path):
    """A misspelt key is also reported by pydantic as the key it meant, missing: the message
    leads with the misspelling (the thing to fix) and names the missing key after it."""
    e = error(tmp_path, BASE.replace("solver:", "solverr:"))
    assert (e.path, e.line) == ("solverr", L_SOLVER)
    assert "did you mean 'solver'" in e.message
    assert "also 1 more problem(s): 'solver' required key is missing" in e.message


def test_every_bad_value_is_named_with_its_line(tmp_path):
    text = BASE.replace("length: 1.0", "length: -1.0").replace("dx: 0.05", "dx: -0.05")
    e = error(tmp_path, text)
    assert (e.path, e.line) == ("domain.length", L_LENGTH)
    assert f"'solver.dx' (line {L_DX}) Input should be greater than 0 (got -0.05)" in e.message
    assert "\n" not in str(e)


def test_a_second_problem_from_set_is_named_without_a_file_line(tmp_path):
    path = write(tmp_path, BASE.replace("dx: 0.05", "dx: -0.05"))
    r = CliRunner().invoke(app, ["check", str(path), "--set", "solver.end_time=-1"])
    assert r.exit_code == 2
    assert f"case.yaml:{L_DX}, key 'solver.dx'" in r.output
    assert "also 1 more problem(s): 'solver.end_time' Input should be greater" in r.output
