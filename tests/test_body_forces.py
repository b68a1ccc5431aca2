"""Force on a body at rest in still water (issue 5, item 2): no horizontal part, the vertical
part the buoyancy rho g B T within 1%, with the sign convention of the time series (force of
the fluid on the body, global axes, y up)."""

import numpy as np
import pytest

from sphsim.config import case_from_text
from sphsim.post.result import open_result
from sphsim.simulation import Simulation

BOX = """
name: box_at_rest
domain: {length: 2.0, height: 0.9, walls: [left, right, bottom]}
fluid: [{name: water, x: [0.0, 2.0], y: [0.0, 0.6]}]
boundaries: [{name: body, x: [0.8, 1.2], y: [0.4, 0.8]}]
solver: {scheme: isph, dx: 0.02, end_time: 0.8}
probes: {boundary_forces: true}
output: {path: OUT, snapshot_interval: 0.4, series_interval: 0.01}
"""


def test_body_at_rest_feels_its_buoyancy(tmp_path):
    """ISPH: its still water is steady (WCSPH gives 0.9991 of the buoyancy over 1.5 s at this
    dx, with a 4% acoustic oscillation that a steady-state test would have to average)."""
    out = tmp_path / "box.nc"
    case = case_from_text(BOX.replace("OUT", str(out)))
    res = Simulation(case).run()
    assert res.status == "finished"
    r = open_result(out)
    s = r.series
    half = s.sizes["row"] // 2
    fy = (s["force_pressure_y_body"].values + s["force_viscous_y_body"].values)[half:]
    fx = (s["force_pressure_x_body"].values + s["force_viscous_x_body"].values)[half:]
    mz = (s["moment_pressure_body"].values + s["moment_viscous_body"].values)[half:]
    r.close()
    buoyancy = 1000.0 * 9.81 * 0.4 * 0.2  # B = 0.4 m, T = 0.2 m below y = 0.6 m
    assert fy.mean() == pytest.approx(buoyancy, rel=0.01)  # upward: positive
    assert abs(fx.mean()) < 1e-3 * buoyancy
    assert np.std(fy) < 0.01 * buoyancy
    # about the body's centre (1.0, 0.6), on its symmetry line: the buoyancy and the side
    # pressures have no moment
    assert abs(mz.mean()) < 1e-3 * buoyancy * 0.4


@pytest.mark.parametrize("scheme, amplitude, b_tol", [("wcsph", 0.02, 0.20), ("isph", None, 0.10)])
def test_coarse_sway_run_gives_coefficients_beside_the_reference(tmp_path, scheme, amplitude,
                                                                  b_tol):
    """cases/sway_rectangle.yaml at dx = 0.04 m (T = 5 dx) cut to 2 cycles in the window: the
    pipeline from the forced motion to a', b' and the potential-flow values, and a force in
    phase with theory (potential a' = 0.145, b' = 0.859). With the dynamic force
    (terms/boundary_force.py) and the case's physics.viscosity.wall_factor = 0, measured in
    session 24 (out/s24/tw.py, a copy of this run): ISPH with the case's sized amplitude
    (0.0051 m, KC 0.08) a' = 0.157, b' = 0.811 (-5.7%; 0.157, 0.792 at the earlier default
    0.0076 m; 2-6 s); WCSPH a' = 0.138, b' = 0.724 (-15.7%; 0.716 over 3 cycles), at A = B /
    20 = 0.02 m, because at the sized amplitude (0.19 dx at 0.0076 m) WCSPH's force is lost in
    its particle noise (a' = 0.016). The bounds are these coarse runs' errors
    with a margin: WCSPH at this resolution damps the radiated wave to 0.49 A of potential
    flow's 0.80 A (docs/validation/sway.md, session 11) and the steeper waves of B / 20 (k a =
    0.13) lower b' further; the accuracy itself is the resolution studies' business
    (docs/validation/sway_convergence_wf0.md). With the wall term (factor 1) ISPH read b' 0.679
    (-21%), WCSPH 0.740."""
    from sphsim.config import load_case
    from sphsim.post.run import postprocess
    from tests.conftest import CASES
    out = tmp_path / "sw.nc"
    case = load_case(CASES / "sway_rectangle.yaml",
                     [f"output.path={out}", "solver.dx=0.04", "solver.end_time=4.6",
                      f"solver.scheme={scheme}"]
                     + ([f"sway.amplitude={amplitude}"] if amplitude else []))
    assert case.physics.viscosity.wall_factor == 0.0
    assert Simulation(case).run().status == "finished"
    s = postprocess(out, tmp_path / "post")["sway"][0]
    assert s["omega_prime"] == pytest.approx(1.0, rel=1e-4)
    assert s["cycles"] == 2 and s["window"][1] < 4.65  # the run ends at the first step past 4.6 s
    assert s["a_prime_potential"] == pytest.approx(0.1448, abs=2e-3)
    assert s["b_prime_potential"] == pytest.approx(0.8593, abs=2e-3)
    # the tank's own depth, L / 2 = 0.629 m snapped to dx, and the reference there: the sea
    # bed 3.2 T under the surface raises a' by about 6% and leaves b' (sphsim/finite_depth.py)
    assert s["depth"] == pytest.approx(0.64, abs=1e-9)
    assert s["a_prime_finite_depth"] == pytest.approx(1.06 * s["a_prime_potential"], rel=0.01)
    assert s["b_prime_finite_depth"] == pytest.approx(s["b_prime_potential"], rel=0.005)
    assert s["b_prime"] == pytest.approx(s["b_prime_potential"], rel=b_tol)
    assert s["a_prime"] == pytest.approx(s["a_prime_potential"], abs=0.05)


@pytest.mark.parametrize("scheme", ["wcsph", "isph"])
def test_wall_loads_stay_with_their_walls_as_particles_move(tmp_path, scheme):
    # the dam-break front has not reached the right wall by t = 0.3 s (x < 2.2 m): no fluid
    # particle is within the kernel support of that wall, so its load must be exactly zero;
    # a load computed before the particles are re-sorted by cell and summed after it would
    # put other walls' loads there
    from tests.conftest import CASES
    from sphsim.config import load_case
    case = load_case(CASES / "dam_break.yaml", [f"output.path={tmp_path / 'db.nc'}",
                                                "solver.dx=0.04", "solver.end_time=0.3",
                                                f"solver.scheme={scheme}"])
    Simulation(case).run()
    r = open_result(tmp_path / "db.nc")
    ser = r.series
    assert float(ser["front_x"].values.max()) < 3.0
    for k in ("force_pressure_x_right", "force_pressure_y_right", "force_viscous_x_right"):
        assert np.all(ser[k].values == 0.0), k
    assert float(np.mean(ser["force_pressure_x_left"].values)) < 0.0
    r.close()


def test_submerged_circle_has_the_added_mass_of_potential_flow(tmp_path):
    """cases/submerged_circle.yaml: a circle R = 0.2 m, 0.4 m under the surface, oscillating at 10 rad/s (kR = 2, waves
    e^{-2 k d} = 1e-5 weak): its force is the inertia of the added mass rho pi R^2 = 126 kg/m
    (unbounded fluid; the bottom's and the surface's images change it by about +-5%, with
    opposite signs), with no damping. ISPH at R / dx = 5, two cycles after a one-period ramp.
    Measured: a = 116 kg/m, b = 220 kg/(m s) (b / (a omega) = 0.19: a phase error of 11
    degrees, first order in dt: 118 at half the step, dx = 0.02 m). The plain pair sum of the
    pressures, which carries the hydrostatic 6 kPa of the body's depth, reads a = 197 and
    b = 1970 here: the dynamic part (terms/boundary_force.py) is what the test checks; and
    the fit must use the step's start time (force_time): at its end, a = 110, b = 428."""
    fit = _submerged_circle_fit(tmp_path, ["solver.isph.density_invariant=1.0",
                                           "physics.viscosity.model=laminar",
                                           "physics.viscosity.nu=1.0e-6"])
    assert fit["a"] == pytest.approx(1000.0 * np.pi * 0.2**2, rel=0.15)
    assert 0.0 < fit["b"] < 0.3 * fit["a"] * 10.0


def _submerged_circle_fit(tmp_path, overrides):
    """a, b of cases/submerged_circle.yaml at dx = 0.04 m, fitted over two periods after one
    more on the dynamic force at the time its loads belong to (force_time, else the row's)."""
    from sphsim.config import load_case
    from sphsim.post.coefficients import radiation_coefficients
    from tests.conftest import CASES
    out = tmp_path / "sub.nc"
    case = load_case(CASES / "submerged_circle.yaml",
                     [f"output.path={out}", "solver.dx=0.04", *overrides])
    Simulation(case).run()
    r = open_result(out)
    s = r.series
    T = 2 * np.pi / 10.0
    F = s["force_dynamic_x_body"].values + s["force_viscous_x_body"].values
    t = s["force_time"].values if "force_time" in s else s["time"].values
    fit = radiation_coefficients(t, F, 0.01, 10.0, (2 * T, 4 * T))
    r.close()
    return fit


def test_wcsph_hydrostatic_split_gives_a_submerged_circle_its_added_mass(tmp_path):
    """The same circle with WCSPH at dx = 0.04 m and physics.hydrostatic_split with the
    reference pressure p_h itself (split_onset 0; solvers/wcsph.py make_rates): the
    still-water pressure out of the pair terms, its gradient exact. Measured a = 126.1 kg/m
    (+0.4%), b = 94 kg/(m s); with the default onset 4h, which leaves rho g 2h = 1 kPa of
    background in the pair terms, a = 105. Without the split the 6 kPa background times the
    uneven spread of the fluid against the body's wall particles gives a = 16.5, b = 392 (and
    a steady drag of about 100 N on the circle towed at 0.025-0.05 m/s)."""
    fit = _submerged_circle_fit(tmp_path, ["solver.scheme=wcsph", "physics.hydrostatic_split=true",
                                           "physics.split_onset=0"])
    assert fit["a"] == pytest.approx(1000.0 * np.pi * 0.2**2, rel=0.15)
    assert 0.0 < fit["b"] < 0.3 * fit["a"] * 10.0


def test_split_reference_pressure_meets_the_hydrostatic_smoothly():
    """split_pressure: zero above the level, gradient rising linearly to rho g at the onset
    depth and constant below, value and slope continuous."""
    from sphsim.terms.momentum import split_pressure
    rg, level, d0 = 9810.0, 1.0, 0.1
    assert split_pressure(1.2, level, rg, d0) == (0.0, 0.0)
    p, g = split_pressure(level - 0.05, level, rg, d0)
    assert p == pytest.approx(rg * 0.05**2 / 0.2) and g == pytest.approx(0.5 * rg)
    for d in (d0 - 1e-9, d0 + 1e-9):
        p, g = split_pressure(level - d, level, rg, d0)
        assert p == pytest.approx(rg * d0 / 2, rel=1e-6) and g == pytest.approx(rg, rel=1e-6)
    p, g = split_pressure(level - 0.5, level, rg, 0.0)
    assert (p, g) == (pytest.approx(rg * 0.5), rg)


def test_hydrostatic_split_is_refused_for_a_dam_break():
    """The split needs water at rest under one still level across the tank: a dam-break
    column is refused naming the key; the wave tank and the sway cases accept it."""
    from sphsim.config import load_case
    from sphsim.errors import CaseError
    from tests.conftest import CASES
    with pytest.raises(CaseError) as e:
        load_case(CASES / "dam_break.yaml", ["physics.hydrostatic_split=true"])
    assert "hydrostatic_split" in str(e.value) and "spans x = 0 to 1 m" in str(e.value)
    assert load_case(CASES / "wave_tank.yaml",
                     ["physics.hydrostatic_split=true"]).physics.hydrostatic_split
    case = load_case(CASES / "sway_rectangle.yaml")
    assert case.physics.hydrostatic_split and case.split_onset == pytest.approx(4 * case.h)
    assert load_case(CASES / "sway_rectangle.yaml",
                     ["physics.split_onset=0.05"]).split_onset == 0.05


def test_near_field_script_reads_the_run_as_potential_flow_does(tmp_path):
    """scripts/sway_near_field.py on a coarse ISPH sway run (dx = 0.04 m, two cycles, ten
    snapshots a period): its wall-pressure a' and the postprocess a' are two measures of one
    force, and its fits carry potential flow's signs (a sign or phase slip would make the
    ratios negative); the reference is the one at the tank's depth, and the pressure map's
    in-phase part has the reference's pattern; the hull loads (probes.load_bands every row,
    output.wall_loads with every snapshot) add up to the recorded force. Measured with the case's wall_factor 0 (session 24): wall a' -0.024
    against the force's 0.059 (potential 0.145); side pressure in phase with the velocity 0.77
    of potential flow's; radiated wave 0.96 A against 1.31 A (with the factor 1: 0.018, 0.083,
    0.69, 0.98 A)."""
    import importlib.util
    from sphsim.config import load_case
    from sphsim.post.run import postprocess
    from tests.conftest import CASES, ROOT
    out = tmp_path / "sw.nc"
    case = load_case(CASES / "sway_rectangle.yaml", [f"output.path={out}", "solver.dx=0.04",
                                                     "solver.end_time=4.6",
                                                     "sway.amplitude=0.02",
                                                     "output.snapshot_interval=0.09",
                                                     "output.wall_loads=true",
                                                     "probes.load_bands=true",
                                                     "solver.scheme=isph"])
    assert Simulation(case).run().status == "finished"
    postprocess(out, tmp_path / "post")
    spec = importlib.util.spec_from_file_location("near", ROOT / "scripts" / "sway_near_field.py")
    near = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(near)
    r, ref, wall, surf, wave, per_period, field, hull = near.analyse(out, cell_map=True)
    # the hull's bands (probes.load_bands) add up to the recorded force row by row, and their
    # fits to the force's a' and b'; each snapshot's particle loads (output.wall_loads) add up
    # to the force of the row with the same force time
    res = open_result(out)
    ser, snap = res.series, res.snapshots
    total = (ser["force_dynamic_x_body"] + ser["force_viscous_x_body"]).values
    bands = [c for c in ser.data_vars if c.startswith("load_x_body_band_")]
    assert len(bands) == round(0.2 / 0.04)  # the draft in bands of dx
    np.testing.assert_allclose(sum(ser[c].values for c in bands), total, atol=1e-9)
    assert hull["source"].startswith("probes.load_bands")
    assert hull["total"][0] == pytest.approx(r["a_prime"], abs=0.005)
    assert hull["total"][1] == pytest.approx(r["b_prime"], abs=0.01)
    ib = snap["tag"].values == snap.attrs["tags"].split(",").index("body")
    ft = ser["force_time"].values
    for k in range(3, snap.sizes["time"]):
        row = np.argmin(np.abs(ft - float(snap["force_time"][k])))
        assert abs(ft[row] - float(snap["force_time"][k])) < 1e-9
        assert float(snap["wall_force_x"][k].values[ib].sum()) == pytest.approx(total[row], abs=1e-3)
    res.close()
    assert per_period >= 8
    assert ref["a"] == pytest.approx(r["a_prime_finite_depth"], rel=1e-9)
    # the map's in-phase pressure follows the reference's pattern (odd in x, largest beside
    # the body): correlation over the cells
    assert np.corrcoef(field["sph"][0], field["pot"][0])[0, 1] > 0.8
    assert wall["a_wall"] == pytest.approx(r["a_prime"], abs=0.1)
    side = np.abs(wall["n_x"]) > 0.5
    ratio = np.median(wall["sph"][1][side] / wall["pot"][1][side])
    assert 0.5 < ratio < 1.3
    assert 0.5 * wave["pot"] < wave["sph"] < 1.3 * wave["pot"]
    near.write(out, str(tmp_path / "nf"), cell_map=True)
    assert (tmp_path / "nf.png").stat().st_size > 0 and "a' from" in (tmp_path / "nf.md").read_text()
    assert (tmp_path / "nf_map.png").stat().st_size > 0
    assert "under the keel" in (tmp_path / "nf.md").read_text()
    # scripts/sway_wall_lag.py on the same run: the body's motion as prescribed, the water on
    # both sides moving with it (a sign slip on one side would turn its ratio negative), and
    # the potential's ratio at the side the unit normal velocity of the body, a little late
    spec = importlib.util.spec_from_file_location("lag", ROOT / "scripts" / "sway_wall_lag.py")
    lag = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(lag)
    w = lag.analyse(out, [0.0, 1.0, 2.0], (1.0, 1.0))
    assert w["amplitude"] == pytest.approx(0.02, rel=0.01)
    assert w["snapshots"] >= 16
    first = w["rows"][0]
    assert 0.9 < first["potential"].real < 1.0 and -0.1 < first["potential"].imag < 0.0
    for side in ("right", "left", "right_x", "left_x"):
        assert first[side].real > 0.3


@pytest.mark.parametrize("scheme", ["wcsph", "isph"])
def test_wall_factor_takes_the_artificial_viscosity_off_the_walls(tmp_path, scheme):
    """physics.viscosity.wall_factor scales alpha in fluid-wall pairs only: the dam-break
    surge drags the bottom downstream (viscous x load > 0) with the default factor 1, and the
    bottom feels no viscous load at all with 0, while the pressure load stays."""
    from tests.conftest import CASES
    from sphsim.config import load_case
    loads = {}
    for f in (1.0, 0.0):
        out = tmp_path / f"db{f}.nc"
        case = load_case(CASES / "dam_break.yaml", [f"output.path={out}", "solver.dx=0.04",
                                                    "solver.end_time=0.3",
                                                    f"physics.viscosity.wall_factor={f}",
                                                    f"solver.scheme={scheme}"])
        assert Simulation(case).run().status == "finished"
        r = open_result(out)
        ser = r.series
        loads[f] = (ser["force_viscous_x_bottom"].values.copy(),
                    ser["force_pressure_y_bottom"].values.copy())
        r.close()
    assert loads[1.0][0][-1] > 0.0
    assert np.all(loads[0.0][0] == 0.0)
    assert loads[0.0][1][-1] == pytest.approx(loads[1.0][1][-1], rel=0.1)
