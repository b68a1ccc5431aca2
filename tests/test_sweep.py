"""Sweeps (parallel runs over key values, one table) and the sway sizing that lets each
frequency pay only for the tank it needs."""

import math
import re

import numpy as np

import pytest
import xarray as xr
from typer.testing import CliRunner

from sphsim.cli import app
from sphsim.config import case_from_text, case_to_yaml, load_case
from sphsim.damping import apply_layers
from sphsim.errors import CaseError
from sphsim.particles import FLUID
from sphsim.scene import build_scene
from sphsim.sway import sizing
from sphsim.sweep import grid, longest_first, parse_vary, point_name, run_sweep
from tests.conftest import CASES

runner = CliRunner()
SWAY = "sway:\n  beam: 0.4\n  draft: 0.2\n  omega_prime: 1.0\nsolver:\n  scheme: isph\n"


def test_vary_parsing_and_grid():
    v = parse_vary(["sway.omega_prime=0.5:1.5:0.25", "solver.scheme=wcsph,isph"])
    assert v[0][1] == [0.5, 0.75, 1.0, 1.25, 1.5]
    assert v[1][1] == ["wcsph", "isph"]
    pts = grid(v)
    assert len(pts) == 10 and pts[0] == {"sway.omega_prime": 0.5, "solver.scheme": "wcsph"}
    assert point_name(pts[-1]) == "sway.omega_prime=1.5,solver.scheme=isph"
    for bad in (["x"], ["a=1:0:1"], ["a=1:2:0"], ["a="], []):
        with pytest.raises(CaseError):
            parse_vary(bad)


def test_swept_values_keep_every_digit_and_never_share_a_result(tmp_path):
    """Values that differ past the sixth digit stay apart: each point's case gets its own
    value exactly and its own result file (they once both ran as 0.00509296 into one file);
    short values keep their short names; two points that would write one file are refused."""
    from sphsim.sweep import plan
    amps = [0.005092958178940651, 0.005092958688236469]
    case = CASES / "sway_rectangle.yaml"
    pts = plan(case, [("sway.amplitude", amps)], ["solver.dx=0.04"], tmp_path)
    assert [p["case"].sway.amplitude for p in pts] == amps
    assert len({p["path"] for p in pts}) == 2
    assert point_name({"sway.omega_prime": 1.0, "solver.dx": 0.0025}) == (
        "sway.omega_prime=1,solver.dx=0.0025")
    with pytest.raises(CaseError, match="same result"):
        plan(case, [("sway.omega_prime", [1.0, 1.0])], ["solver.dx=0.04"], tmp_path)
    from sphsim.sweep import _fmt
    assert _fmt(np.float64(0.14363208845849418)) == "0.14363208845849418"  # the tables' values
    assert _fmt(np.float64(0.5)) == "0.5" and _fmt(3) == "3"


def test_zipped_vary_pairs_the_lists_point_by_point(tmp_path):
    v = parse_vary(["sway.omega_prime=0.5,1.0,1.5", "solver.dx=0.01,0.005,0.0025"])
    pts = grid(v, zipped=True)
    assert pts == [{"sway.omega_prime": 0.5, "solver.dx": 0.01},
                   {"sway.omega_prime": 1.0, "solver.dx": 0.005},
                   {"sway.omega_prime": 1.5, "solver.dx": 0.0025}]
    with pytest.raises(CaseError, match="--zip.*sway.omega_prime 2, solver.dx 3"):
        grid(parse_vary(["sway.omega_prime=0.5,1.0", "solver.dx=0.01,0.005,0.0025"]), True)
    r = runner.invoke(app, ["sweep", str(CASES / "sway_rectangle.yaml"), "--zip", "--vary",
                            "sway.omega_prime=0.5,1.0", "--vary", "solver.dx=0.04",
                            "--out", str(tmp_path / "sw")])
    assert r.exit_code == 2 and "--zip" in r.output and "Traceback" not in r.output
    assert not (tmp_path / "sw").exists()  # nothing made for a sweep that cannot run


def test_sweep_runs_the_longest_points_first():
    """Longest-processing-time order by the estimate: omega' = 0.5 needs a tank about nine
    times as long and deep as 1.5 (L = 2 pi g / omega^2) and more steps, so it goes first
    whatever the order of the grid."""
    jobs = [{"name": f"w{w}", "case": load_case(CASES / "sway_rectangle.yaml",
                                                [f"sway.omega_prime={w}", "solver.dx=0.04"])}
            for w in (1.5, 0.5, 1.0)]
    assert [j["name"] for j in longest_first(jobs)] == ["w0.5", "w1.0", "w1.5"]


def test_sway_sizing_follows_the_wave_length():
    case = case_from_text(SWAY)
    s = sizing(case.sway, case.g)
    omega = math.sqrt(2 * 9.81 / 0.4)
    assert s["omega"] == pytest.approx(omega)
    L = 2 * math.pi * 9.81 / omega**2
    assert s["wavelength"] == pytest.approx(L)
    dx = 0.02  # T / 10
    depth = case.fluid[0].y[1]
    assert abs(depth - L / 2) <= dx / 2 and abs(depth / dx - round(depth / dx)) < 1e-9
    assert s["kd"] == pytest.approx(math.pi, abs=2 * math.pi * dx / L)  # tanh(kd) = 0.996
    assert abs(case.domain.length - (4 * L + 0.4)) <= 2 * dx
    body = case.boundaries[0]
    for edge in (*body.x, *body.y):  # the body's faces on the lattice lines
        assert abs(edge / dx - round(edge / dx)) < 1e-9
    assert body.x[1] - body.x[0] == pytest.approx(0.4)
    assert case.fluid[0].y[1] - body.y[0] == pytest.approx(0.2)
    assert body.motion.omega == pytest.approx(omega)
    assert case.solver.dx == pytest.approx(0.02)
    assert case.damping.ends == ["left", "right"]
    assert abs(case.damping.length - L) <= dx / 2
    # a lower frequency needs a longer and deeper tank: L grows as 1 / omega^2
    low = case_from_text(SWAY.replace("omega_prime: 1.0", "omega_prime: 0.5"))
    assert abs(low.domain.length - (4 * 4 * L + 0.4)) <= 2 * dx
    assert abs(low.fluid[0].y[1] - 4 * L / 2) <= dx / 2
    # what the case gives itself wins
    given = case_from_text(SWAY + "  dx: 0.01\n  end_time: 3.0\n")
    assert given.solver.dx == 0.01 and given.solver.end_time == 3.0
    # ... key by key: a stronger sponge keeps the sized layers at both ends
    strong = case_from_text(SWAY + "damping:\n  r_max: 20.0\n")
    assert strong.damping.r_max == 20.0 and strong.damping.ends == ["left", "right"]
    assert strong.damping.length == case.damping.length
    # a depth given outright wins over depth_factor and the 3 T floor, snapped to dx
    shallow = case_from_text(SWAY.replace("omega_prime: 1.0", "omega_prime: 1.0\n  depth: 0.305"))
    assert shallow.fluid[0].y[1] == pytest.approx(0.30)
    assert shallow.fluid[0].y[1] - shallow.boundaries[0].y[0] == pytest.approx(0.2)
    with pytest.raises(CaseError, match="depth"):
        case_from_text(SWAY.replace("omega_prime: 1.0", "omega_prime: 1.0\n  depth: 0.15"))
    # ISPH at dx <= T / 20 takes water's viscosity unless the case names a model; coarser
    # runs and WCSPH keep the artificial term
    assert case.physics.viscosity.model == "artificial"  # the sized dx, T / 10
    fine = SWAY + "  dx: 0.01\n"
    assert case_from_text(fine).physics.viscosity.model == "laminar"
    named = case_from_text(fine + "physics:\n  viscosity: {model: artificial}\n")
    assert named.physics.viscosity.model == "artificial"
    wcsph = case_from_text(fine.replace("scheme: isph", "scheme: wcsph"))
    assert wcsph.physics.viscosity.model == "artificial"


def test_check_gives_the_reference_at_the_tank_depth_and_warns_of_early_reflections():
    """`sphsim check` on a sway case: the deep-water and the tank-depth reference side by
    side, and a warning when the end walls' reflections, at the group speed of a shallow
    tank's depth, are back before the run ends (at depth 0.3 m, k d = 1.6, c_g is 16% above
    its deep value)."""
    from sphsim.finite_depth import rectangle_sway
    from sphsim.sway import reference_note
    deep = case_from_text(SWAY)
    shallow = case_from_text(SWAY.replace("omega_prime: 1.0", "omega_prime: 1.0\n  depth: 0.3"))
    for case, warned in ((deep, False), (shallow, True)):
        note = reference_note(case.sway, case.g)
        fd = rectangle_sway(0.4, 0.2, case.fluid[0].y[1], case.boundaries[0].motion.omega)
        assert f"a' {fd['a22_prime']:.4g}" in note and f"b' {fd['b22_prime']:.4g}" in note
        assert ("may hold them" in note) == warned
    from sphsim import potential as pt
    deep_ref = pt.solve(pt.section("rectangle", 0.4, 0.2, 120), shallow.boundaries[0].motion.omega)
    fd = rectangle_sway(0.4, 0.2, 0.3, shallow.boundaries[0].motion.omega)
    assert fd["a22_prime"] / deep_ref["a22_prime"] < 0.85  # the bed's effect is large here
    assert f"({fd['a22_prime'] / deep_ref['a22_prime'] - 1:+.1%})" in reference_note(
        shallow.sway, shallow.g)
    longer = case_from_text(SWAY.replace("omega_prime: 1.0",
                                         "omega_prime: 1.0\n  depth: 0.3\n  side_factor: 1.35"))
    assert "may hold them" not in reference_note(longer.sway, longer.g)
    # the side factor the warning names keeps the reflections out, and one a little shorter
    # does not
    from sphsim.sway import side_factor_for
    need = float(re.search(r"sway\.side_factor ([0-9.]+)", reference_note(shallow.sway,
                                                                         shallow.g)).group(1))
    assert 1.1 < need < 1.35 and need == pytest.approx(side_factor_for(shallow.sway, shallow.g),
                                                       abs=0.01)
    for f, warned in ((need, False), (need - 0.05, True)):
        c = case_from_text(SWAY.replace("omega_prime: 1.0",
                                        f"omega_prime: 1.0\n  depth: 0.3\n  side_factor: {f}"))
        note = reference_note(c.sway, c.g)
        back = float(re.search(r"back at the body at t = ([0-9.]+) s", note).group(1))
        assert (back < c.solver.end_time) == warned
    r = runner.invoke(app, ["check", str(CASES / "sway_rectangle.yaml")])
    assert r.exit_code == 0 and "at the tank's depth" in r.output


def test_check_gives_the_return_of_the_ramps_transient():
    """The n-period ramp spreads the start over omega (1 - 1/n) and up; `sphsim check` gives
    when that band's low edge, at its own group speed, is back from the end walls: earlier than
    the reflections at omega, and later for a longer ramp (docs/validation/sway.md, session 29)."""
    from sphsim.sway import reference_note, sizing, transient_low_omega
    from sphsim.theory import group_speed
    times = []
    for n in (2, 4):
        case = case_from_text(SWAY.replace("omega_prime: 1.0", f"omega_prime: 1.0\n  ramp_periods: {n}"))
        s = sizing(case.sway, case.g, case.solver.dx)
        low = transient_low_omega(s["omega"], n)
        assert math.isclose(low, s["omega"] * (1 - 1 / n))
        back = 2 * (s["side"] + s["layer"]) / float(group_speed(low, s["depth"], case.g))
        at_omega = 2 * (s["side"] + s["layer"]) / float(group_speed(s["omega"], s["depth"], case.g))
        assert back < at_omega
        note = reference_note(case.sway, case.g, case.solver.dx)
        assert f"{n}-period ramp reaches down to about {1 - 1 / n:.2g} omega" in note
        assert f"back from the end walls at t = {back:.4g} s" in note
        times.append(back)
    assert times[1] > 1.3 * times[0]
    assert transient_low_omega(7.0, 1.0) == transient_low_omega(7.0, 0.0) == 1.75


def test_sway_amplitude_keeps_the_radiated_waves_linear():
    """Default A = min(KC B / 2 pi, s / (k R)), KC = 0.08: at omega' = 1.2 the steepness
    binds (the rectangle's waves have k a = s = 0.05, where B / 20 would give 0.22); at
    omega' = 0.5 and 1.0 the waves are small and the Keulegan-Carpenter cap binds (B / 79);
    a given amplitude, steepness or KC wins (KC = pi / 10 is the cap B / 20 of sessions 10-23)."""
    from sphsim import potential as pt
    cap = 0.08 * 0.4 / (2 * math.pi)
    for wp, steep, want_cap in ((1.2, 0.05, False), (0.5, 0.05, True), (1.0, 0.05, True),
                                (1.5, 0.08, False)):
        text = SWAY.replace("omega_prime: 1.0", f"omega_prime: {wp}\n  wave_steepness: {steep}")
        case = case_from_text(text)
        A = case.boundaries[0].motion.amplitude
        omega = case.boundaries[0].motion.omega
        R = pt.solve(pt.rectangle(0.4, 0.2), omega)["wave_ratio"]
        k = omega**2 / 9.81
        if want_cap:
            assert A == pytest.approx(cap, rel=1e-12) and k * R * A < steep
        else:
            assert A < cap and k * R * A == pytest.approx(steep, rel=1e-6)
    old = case_from_text(SWAY.replace("omega_prime: 1.0",
                                      f"omega_prime: 0.5\n  keulegan_carpenter: {math.pi / 10!r}"))
    assert old.boundaries[0].motion.amplitude == 0.02
    given = case_from_text(SWAY.replace("omega_prime: 1.0", "omega_prime: 1.0\n  amplitude: 0.03"))
    assert given.boundaries[0].motion.amplitude == 0.03


def test_bad_sway_block_names_the_key_and_line():
    with pytest.raises(CaseError) as e:
        case_from_text(SWAY.replace("beam: 0.4", "beam: -0.4"), source="s.yaml")
    msg = e.value.format()
    assert "sway.beam" in msg and "s.yaml:2" in msg
    with pytest.raises(CaseError) as e:
        case_from_text(SWAY.replace("omega_prime: 1.0", "omega_prime: 1.0\n  colour: red"),
                       source="s.yaml")
    assert "sway.colour" in e.value.format() and "s.yaml:5" in e.value.format()


def test_damping_layers_at_both_ends_relax_only_inside():
    case = case_from_text(SWAY)
    layers = build_scene(case).damping
    L = case.domain.length
    lay = case.damping.length
    assert len(layers) == 2
    x = np.array([0.01, 0.5 * lay, L / 2, L - 0.5 * lay, L - 0.01])
    u = np.ones(5)
    v = np.ones(5)
    u1, v1 = u.copy(), v.copy()
    apply_layers(layers, x, u, v, u1, v1, np.full(5, FLUID, np.int8), 0.01)
    assert u[2] == 1.0 and v[2] == 1.0
    assert u[0] == pytest.approx(u[4]) and u[1] == pytest.approx(u[3])  # mirror images
    assert u[0] < u[1] < 1.0
    assert u[0] == pytest.approx(1 - 0.01 * case.damping.r_max * ((lay - 0.01) / lay) ** 2)


def _tiny(tmp_path, workers=2, scheduler=None, values="1,10"):
    return run_sweep(CASES / "dam_break.yaml",
                     parse_vary([f"physics.sound_speed_factor={values}"]),
                     ["solver.dx=0.04", "solver.end_time=0.15", "output.snapshot_interval=0.05"],
                     tmp_path / "sw", workers=workers, scheduler=scheduler, retries=1)


def test_local_sweep_keeps_going_past_a_failed_point_and_skips_done_ones(tmp_path):
    # c0 = sqrt(g H) is far too slow for the column: that point blows up (twice: one retry)
    s = _tiny(tmp_path)
    rows = {r["physics.sound_speed_factor"]: r for r in s["rows"]}
    assert rows[1.0]["status"] == "failed" and rows[1.0]["attempts"] == 2
    assert "density" in rows[1.0]["message"] or "compress" in rows[1.0]["message"]
    ok = rows[10.0]
    assert ok["status"] == "finished" and ok["t_end"] >= 0.15 and ok["steps"] > 10
    assert ok["front_max_error"] >= 0.0 and ok["particles"] > 25 * 50  # fluid and walls
    lines = (tmp_path / "sw" / "sweep.csv").read_text().splitlines()
    assert lines[0].startswith("point,physics.sound_speed_factor,status") and len(lines) == 3
    ds = xr.open_dataset(tmp_path / "sw" / "sweep.nc")
    assert ds.sizes["point"] == 2 and float(ds["steps"].values[1]) == ok["steps"]
    ds.close()
    done = tmp_path / "sw" / "physics.sound_speed_factor=10.nc"
    stamp = done.stat().st_mtime_ns
    again = _tiny(tmp_path, workers=1)
    rows2 = {r["physics.sound_speed_factor"]: r for r in again["rows"]}
    assert rows2[10.0]["skipped"] is True and rows2[10.0]["steps"] == ok["steps"]
    assert done.stat().st_mtime_ns == stamp
    assert rows2[1.0]["status"] == "failed" and rows2[1.0]["attempts"] == 2


def test_sweep_on_a_dask_cluster(tmp_path):
    from distributed import LocalCluster

    with LocalCluster(n_workers=1, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster:
        s = _tiny(tmp_path, scheduler=cluster.scheduler_address, values="10")
    (row,) = s["rows"]
    assert row["status"] == "finished" and row["steps"] > 10


def test_cli_sweep_exit_code_and_bad_point(tmp_path):
    r = runner.invoke(app, ["sweep", str(CASES / "dam_break.yaml"), "--vary",
                            "solver.dx=0.04,-0.01", "--out", str(tmp_path)])
    assert r.exit_code == 2 and "sweep point solver.dx=-0.01" in r.output
    assert "Traceback" not in r.output
    r = runner.invoke(app, ["sweep", str(CASES / "dam_break.yaml"), "--out", str(tmp_path)])
    assert r.exit_code == 2 and "--vary" in r.output


def test_loaded_sway_case_round_trips():
    case = load_case(CASES / "sway_rectangle.yaml")
    assert case.sway is not None and case.probes.boundary_forces
    again = case_from_text(case_to_yaml(case))
    assert again.model_dump() == case.model_dump()


def test_sway_curves_plot_from_a_sweep_table(tmp_path):
    from sphsim.sweep import read_table, write_tables
    case = load_case(CASES / "sway_rectangle.yaml")
    rows = [{"point": f"sway.omega_prime={w}", "sway.omega_prime": w, "status": "finished",
             "omega_prime": w, "a_prime": 0.2, "b_prime": 0.8, "a_prime_scatter": 0.02,
             "b_prime_scatter": 0.03} for w in (0.6, 1.0)]
    rows.append({"point": "sway.omega_prime=1.4", "sway.omega_prime": 1.4, "status": "failed",
                 "message": "blew up"})
    write_tables(rows, ["sway.omega_prime"], tmp_path, case_to_yaml(case))
    back, case2 = read_table(tmp_path / "sweep.nc")
    assert [r["status"] for r in back] == ["finished", "finished", "failed"]
    assert back[1]["b_prime"] == 0.8 and math.isnan(back[2]["a_prime"])
    assert case2.model_dump() == case.model_dump()
    r = runner.invoke(app, ["plot", str(tmp_path / "sweep.nc"), "--out", str(tmp_path / "p")])
    assert r.exit_code == 0, r.output
    assert (tmp_path / "p" / "sweep_sway.png").stat().st_size > 20_000


def test_circle_section_rings_and_fluid_around_it():
    case = case_from_text(SWAY.replace("  draft: 0.2\n", "  section: circle\n"))
    assert case.sway.draft == 0.2 and case.boundaries[0].shape == "circle"
    sc = build_scene(case)
    p = sc.particles
    body = p.tag == p.tags.index("body")
    b = case.boundaries[0]
    xc, yc, R = 0.5 * (b.x[0] + b.x[1]), 0.5 * (b.y[0] + b.y[1]), 0.5 * (b.x[1] - b.x[0])
    assert yc == pytest.approx(case.fluid[0].y[1])  # half-immersed
    dx = case.solver.dx
    r_body = np.hypot(p.x[body] - xc, p.y[body] - yc)
    rings = np.unique(np.round((R - r_body) / dx - 0.5).astype(int))
    assert list(rings) == [0, 1, 2]
    assert body.sum() == pytest.approx(np.pi * (R**2 - (R - 3 * dx) ** 2) / dx**2, rel=0.02)
    fluid = p.kind == FLUID
    r_fluid = np.hypot(p.x[fluid] - xc, p.y[fluid] - yc)
    assert r_fluid.min() >= R
    gap = r_fluid[r_fluid < R + dx] - (R - 0.5 * dx)
    assert gap.min() >= 0.5 * dx and gap.mean() == pytest.approx(dx, rel=0.15)
    with pytest.raises(CaseError, match="half its beam"):
        case_from_text(SWAY.replace("  draft: 0.2\n", "  section: circle\n  draft: 0.1\n"))
    with pytest.raises(CaseError, match="needs its draft"):
        case_from_text(SWAY.replace("  draft: 0.2\n", ""))


def test_workers_do_not_outlive_a_killed_sweep(tmp_path):
    """A sweep killed outright (SIGKILL: no handler runs) must not leave its pool workers
    running their points as orphans on the workstation's cores (it did: two runs went on for
    15 minutes after their sweep was killed)."""
    import os
    import signal
    import subprocess
    import sys
    import time

    script = tmp_path / "pool.py"
    script.write_text(
        "import os, time\n"
        "from concurrent.futures import ProcessPoolExecutor\n"
        "from multiprocessing import get_context\n"
        "from sphsim.sweep import _watch_parent\n"
        "if __name__ == '__main__':\n"
        "    ex = ProcessPoolExecutor(1, mp_context=get_context('spawn'),\n"
        "                             initializer=_watch_parent, initargs=(os.getpid(), 0.2))\n"
        "    ex.submit(time.sleep, 120)\n"
        "    print(list(ex._processes)[0], flush=True)\n"
        "    time.sleep(120)\n")
    parent = subprocess.Popen([sys.executable, str(script)], stdout=subprocess.PIPE, text=True)
    worker = int(parent.stdout.readline())
    time.sleep(1.0)
    assert os.path.exists(f"/proc/{worker}")
    parent.send_signal(signal.SIGKILL)
    parent.wait()
    for _ in range(100):
        if not os.path.exists(f"/proc/{worker}"):
            break
        time.sleep(0.1)
    gone = not os.path.exists(f"/proc/{worker}")
    if not gone:
        os.kill(worker, signal.SIGKILL)
    assert gone


def test_a_point_resumes_from_the_checkpoint_an_earlier_try_left(tmp_path, monkeypatch):
    """run_point continues a point from its checkpoint when it is the same case (a killed sweep
    re-run), follows the uninterrupted run's steps exactly, and starts afresh over another
    case's checkpoint."""
    import sphsim.simulation as simulation
    from sphsim.sweep import run_point

    tries = []

    class Spy(simulation.Simulation):
        def __init__(self, case, **kw):
            tries.append(kw)
            super().__init__(case, **kw)

    monkeypatch.setattr(simulation, "Simulation", Spy)
    base = ["solver.dx=0.04", "output.snapshot_interval=0.05", "output.checkpoint_interval=0.05"]

    def point(name, *extra):
        path = str(tmp_path / f"{name}.nc")
        return run_point(str(CASES / "dam_break.yaml"), base + [*extra, f"output.path={path}"],
                         path, 1)

    point("p", "solver.end_time=0.1")
    assert tries[-1] == {"overwrite": True}
    cont = point("p", "solver.end_time=0.2")
    assert tries[-1] == {"resume": True}
    whole = point("q", "solver.end_time=0.2")
    assert cont["steps"] == whole["steps"] and cont["t_end"] == whole["t_end"]
    assert cont["front_max_error"] == whole["front_max_error"]
    tries.clear()
    other = point("p", "solver.end_time=0.2", "physics.sound_speed_factor=12")
    assert tries == [{"resume": True}, {"overwrite": True}]
    assert other["steps"] != whole["steps"] and other["t_end"] >= 0.2
