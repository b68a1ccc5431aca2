"""`make validate`: the fine versions of the bundled cases, tables and plots in docs/validation/.

Runs cases/hydrostatic.yaml (dx = 0.0125, 2 s), cases/dam_break.yaml (dx = 0.01, 1 s, the
DualSPHysics CaseDambreakVal2D resolution) and cases/wave_tank.yaml (dx = 0.02 and 0.01),
postprocesses them and writes docs/validation/core.md and wave_tank.md with the figures and
the commands that made them. About 5 minutes without the wave tank (`--no-waves`), about an
hour with it, on two cores. `--post-only` redoes the tables from the result files.
`--isph-waves` runs the wave tank with ISPH at dx = 0.01 and 0.005 (H/dx = 5 and 10) instead
and writes wave_tank_isph.md (about an hour).
`--sway` runs the sway curves instead (ISPH: the rectangle over omega' = 0.5-1.5 at dx = 0.02
and over 0.7-1.5 at dx = 0.01, the circle over 0.5-1.5 at dx = 0.02; about 70 minutes) and the
submerged-circle check, and writes sway_sweep_rectangle.md, sway_sweep_circle.md (beside the
sweeps at a fixed amplitude B / 20 of session 7, sway_sweep_*_b20.csv) and submerged.md.
`--sway-convergence` runs the further resolutions of the resolution study (the rectangle at
dx = 0.04 over omega' = 0.5-1.5 and at dx = 0.005 over 0.8-1.5, the circle at dx = 0.04 and 0.01
over 0.7-1.5; about 70 minutes), copies their tables to docs/validation/sway_sweep_*_dx*.csv
and writes sway_convergence.md and sway_convergence_circle.md (scripts/sway_convergence.py)
with the dx = 0.02 and 0.01 sweeps of `--sway` (its tables in out/validate if there, else the
ones in docs/validation).
Both run with the artificial viscosity on the walls (physics.viscosity.wall_factor = 1, the
sway cases' setting until session 24, which now have 0), and all the sway studies here with
the default amplitude capped at B / 20 as it was until session 24 (sway.keulegan_carpenter =
pi / 10; the default is now 0.08).
`--sway-wall-factor-0` runs both again without the artificial viscosity on the walls
(physics.viscosity.wall_factor = 0: the rectangle at dx = 0.04, 0.02, 0.01 and 0.005 over
omega' = 0.5 / 0.5 / 0.5 / 0.8 to 1.5, the circle at dx = 0.02; about 105 minutes) into
sway_convergence_wf0.md and sway_sweep_circle_wf0.md, and the rectangle's finest runs against
the reference at their tank's depth into sway_depth.md (scripts/sway_depth.py).
`--sway-curve` runs the rectangle's curve as the case now is (ISPH, wall factor 0, the default
amplitude at Keulegan-Carpenter 0.08, water's viscosity at dx <= T / 20), each omega' at the dx
of its resolution study, as one `sphsim sweep --zip` (scripts/sway_curve.sh; at least 131
minutes, sway_curve_laminar.md), into sway_curve.md.
"""

from __future__ import annotations

import json
import math
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / "out" / "validate"
DOCS = ROOT / "docs" / "validation"
SPHSIM = [sys.executable, "-m", "sphsim.cli"]


POST_ONLY = "--post-only" in sys.argv  # reuse the result files of an earlier run


def run(case, name, *overrides):
    path = OUT / f"{name}.nc"
    if POST_ONLY:
        post = OUT / f"{name}_post"
        subprocess.run(SPHSIM + ["postprocess", str(path), "--out", str(post)], check=True,
                       capture_output=True)
        info = (OUT / f"{name}.log").read_text().strip().splitlines()[0]
        return path, post, json.loads((post / "summary.json").read_text()), 0.0, info
    args = SPHSIM + ["run", str(ROOT / "cases" / f"{case}.yaml"), "--set", f"output.path={path}",
                     "--overwrite", "--quiet", *sum((["--set", o] for o in overrides), [])]
    t0 = time.time()
    p = subprocess.run(args, capture_output=True, text=True)
    wall = time.time() - t0
    print(p.stdout.strip())
    (OUT / f"{name}.log").write_text(p.stdout)
    if p.returncode != 0:
        print(p.stderr, file=sys.stderr)
        raise SystemExit(f"{name} failed")
    post = OUT / f"{name}_post"
    subprocess.run(SPHSIM + ["postprocess", str(path), "--out", str(post)], check=True,
                   capture_output=True)
    summary = json.loads((post / "summary.json").read_text())
    return path, post, summary, wall, p.stdout.strip().splitlines()[0]


def main():
    OUT.mkdir(parents=True, exist_ok=True)
    DOCS.mkdir(parents=True, exist_ok=True)
    lines = ["# Core engine validation (WCSPH)", "",
             "Made by `make validate` (scripts/validate.py) on the project's two-core machine. "
             "Wall times are as measured and slow down when another job shares the cores; "
             "`bench.txt` has the step speed measured alone.", ""]
    _, post, s, wall, info = run("hydrostatic", "hydrostatic")
    h = s["hydrostatic"]
    lines += ["## Still water, cases/hydrostatic.yaml (dx = 0.0125 m, H/dx = 40, t = 2 s)", "",
              f"Run: `sphsim run cases/hydrostatic.yaml` - {info}", "",
              "| quantity (mean over the second half) | sphsim / theory |", "|---|---|",
              f"| bottom pressure from the wall load, |F_y| / L / (rho g H) | "
              f"{h['wall_bottom_pressure_ratio']:.4f} (std {h['wall_bottom_pressure_ratio_std']:.4f}) |",
              f"| left wall force / (rho g H^2 / 2) | {h['wall_left_force_ratio']:.4f} |",
              f"| right wall force / (rho g H^2 / 2) | {h['wall_right_force_ratio']:.4f} |",
              f"| particle pressure of the bottom row / rho g (H - y) | "
              f"{h['particle_bottom_pressure_ratio']:.4f} (std {h['particle_bottom_pressure_ratio_std']:.4f}) |",
              f"| max spurious speed / sqrt(g H) | {h['max_velocity_over_sqrt_gH']:.4f} |", "",
              "The particle pressure is a few per cent high: on the initial lattice the quartic "
              "kernel at h = 1.3 dx has the moment sum_j V_j x_ji dW/dx = 0.9775, so the SPH "
              "pressure gradient is 2.3% weak and the fluid holds itself up with a higher "
              "pressure; the free-surface kernel truncation adds to it. The wall loads, which "
              "are what a structure feels, match theory.", ""]
    _, post, s, wall, info = run("dam_break", "dam_break")
    cmp = json.loads((post / "front.json").read_text())
    shutil.copy(post / "front_vs_martin_moyce.png", DOCS / "dam_break_front.png")
    shutil.copy(post / "front.csv", DOCS / "dam_break_front.csv")
    lines += ["## Dam break, cases/dam_break.yaml (dx = 0.01 m, 23,000 particles, t = 1 s)", "",
              f"Run: `sphsim run cases/dam_break.yaml && sphsim postprocess dam_break.nc` - {info}",
              "", "| T | Z Martin & Moyce | Z sphsim | error | Z sphsim (T + 0.175) | error |",
              "|---|---|---|---|---|---|"]
    for row in zip(cmp["T"], cmp["Z_reference"], cmp["Z_sim"], cmp["relative_error"],
                   cmp["Z_sim_gate_shifted"], cmp["relative_error_gate_shifted"]):
        lines.append("| {:.2f} | {:.2f} | {:.3f} | {:+.1%} | {:.3f} | {:+.1%} |".format(*row))
    lines += ["", f"Max |error| {cmp['max_abs_relative_error']:.1%} as is, "
              f"{cmp['max_abs_relative_error_gate_shifted']:.1%} with the gate-opening shift "
              "T + 0.175 noted with the reference data. Reference points past Z = 4 (the far wall of the "
              "4 m tank) are left out.", "",
              "![front](dam_break_front.png)", ""]
    (DOCS / "core.md").write_text("\n".join(lines))
    print(f"wrote {DOCS / 'core.md'}")
    if "--no-waves" not in sys.argv:
        waves()


def waves(scheme="wcsph", dxs=("0.02", "0.01"), doc="wave_tank.md", made="`make validate`",
          extra=()):
    """cases/wave_tank.yaml at H/dx = 2.5 and 5 (or the dxs given): height, decay, reflection
    and their cost, with the solver `scheme`. Each resolution's rows are kept in a JSON file
    beside the table, so resolutions run at different times end in one table."""
    import xarray as xr

    store = DOCS / (Path(doc).stem + ".json")
    blocks = json.loads(store.read_text()) if store.exists() else {}
    for dx in dxs:
        name = f"wave_tank_dx{dx}" + ("" if scheme == "wcsph" else f"_{scheme}")
        path, post, _, _, _ = run("wave_tank", name, f"solver.dx={dx}",
                                  f"solver.scheme={scheme}", *extra)
        wa = json.loads((post / "waves.json").read_text())
        with xr.open_dataset(path, group="series") as ser, xr.open_dataset(path) as snaps:
            steps = int(ser["step"].values[-1])
            wall = float(ser["wall_time"].values[-1])
            t_end = float(ser["time"].values[-1])
            npart = snaps.sizes["particle"]
        fg = wa.get("first_gauge", {})
        refl = wa.get("reflection", {})
        row = (f"| {dx} | {wa['H_over_dx']:.3g} | {npart} | {steps} | {t_end:.1f} | {wall:.0f} | "
               f"{wall / t_end:.1f} | {fg.get('H_error', float('nan')):+.1%} | "
               f"{wa.get('decay_per_wavelength', float('nan')):.1%} | "
               f"{refl.get('K_r', float('nan')):.3f} |")
        shutil.copy(post / "gauges_vs_theory.png", DOCS / f"{name}_gauges.png")
        shutil.copy(post / "gauges.csv", DOCS / f"{name}_gauges.csv")
        details = ["", f"## dx = {dx}: per gauge", "",
                   f"Overrides: `{' '.join(['solver.dx=' + dx, 'solver.scheme=' + scheme, *extra])}`",
                   "", "| x [m] | H1 [m] | error | H2/H1 | window [s] |", "|---|---|---|---|---|"]
        for g in wa["gauges"]:
            if "H_error" in g:
                short = "" if g["window_ok"] else " (short)"
                details.append(f"| {g['x']:.3f} | {g['H1']:.4f} | {g['H_error']:+.1%} | "
                               f"{g['H2'] / g['H1']:.3f} | {g['t0']:.1f} - {g['t1']:.1f}{short} |")
        details += ["", f"![gauges]({name}_gauges.png)"]
        blocks[dx] = {"row": row, "details": details, "made": made,
                      "measured": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())}
        store.write_text(json.dumps(blocks, indent=1))
    lines = [f"# Wave tank, cases/wave_tank.yaml (h = 0.5 m, T = 1 s, H = 0.05 m, kh = 2.08), "
             f"{scheme.upper()}", "",
             "Made by " + ", ".join(sorted({b["made"] for b in blocks.values()})) +
             " (scripts/validate.py). Targets (issue 3): first-gauge height within 3% of Biesel "
             "at H/dx >= 10, decay below 3% per wave length over four wave lengths, "
             "reflection below 5%." + (ISPH_DI_NOTE if scheme == "isph" else WCSPH_FLOOR_NOTE),
             "",
             "| dx [m] | H/dx | particles | steps | simulated [s] | wall [s] | wall / simulated s "
             "| H1 error at first gauge | decay per wave length | K_r | measured |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    order = sorted(blocks, key=float, reverse=True)
    lines += [blocks[d]["row"] + f" {blocks[d].get('measured', '')} |" for d in order]
    for d in order:
        lines += blocks[d]["details"]
    (DOCS / doc).write_text("\n".join(lines) + "\n")
    print(f"wrote {DOCS / doc}")


ISPH_DI_NOTE = (" ISPH rows with no date in the measured column ran before the wave cases set "
                "the density-invariant weight 0.1 (solver.isph.density_invariant; waves.md, "
                "session 12): divergence-free source alone, reproduced with `--set "
                "solver.isph.density_invariant=0`. The dx 0.01 row of 2026-12-24 is the first "
                "with the wave cases' collision control of fluid-wall pairs only "
                "(solver.isph.collision.pairs: walls; waves.md, session 38), run beside a sway "
                "sweep on both cores: its wall time is not a speed figure (the row it replaced, "
                "with all pairs, read -0.6%, 0.8% and 0.017 in 182 s alone). The dx 0.005 row "
                "of the same day ran alone with it: -1.1%, -0.0%, 0.020 against -1.3%, -0.0%, "
                "0.019 with all pairs (746 s then; the machine ran 1.6-2 times slower on "
                "2026-12-24 than on 2026-12-22, speed_vs_error.md, session 38).")

WCSPH_FLOOR_NOTE = (" WCSPH rows with no date in the measured column ran before the mirror "
                    "wall pressure floor and the |W| weights of the wall extrapolation "
                    "(session 13, terms/wall_adami2012.py); `--set "
                    "physics.wall_pressure_floor=zero` restores the old floor, not the weights.")


def sway_sweep(name, case, vary, *sets):
    """`sphsim sweep` of an ISPH sway case over omega' = vary with `--set` keys `sets`, into
    OUT/sweep_NAME; returns the command as a reader would type it."""
    cmd = SPHSIM + ["sweep", str(ROOT / "cases" / f"{case}.yaml"), "--vary",
                    f"sway.omega_prime={vary}", "--set", "solver.scheme=isph",
                    *sum((["--set", k] for k in sets), []), "--out", str(OUT / f"sweep_{name}")]
    subprocess.run(cmd, check=True)
    return " ".join(["sphsim"] + cmd[3:])


# the studies of sessions 7-21 ran with the artificial viscosity on the walls, the sway cases'
# setting until session 24; they keep it, so that their documents stay reproducible
WALL_FACTOR_1 = "physics.viscosity.wall_factor=1"
# and all of sessions 7-23 with the default amplitude capped at B / 20 (KC = pi / 10) instead
# of session 24's KC 0.08
KC_B20 = f"sway.keulegan_carpenter={math.pi / 10!r}"


def sway():
    """The ISPH sway curves and the submerged-circle check (see the module docstring)."""
    py = [sys.executable]
    subprocess.run(py + [str(ROOT / "scripts" / "submerged_added_mass.py")], check=True)
    sweeps = {"rect": ("sway_rectangle", "0.5:1.5:0.1", []),
              "rect_dx0.01": ("sway_rectangle", "0.7:1.5:0.1", ["solver.dx=0.01"]),
              "circ": ("sway_circle", "0.5:1.5:0.1", [])}
    cmds = [sway_sweep(name, case, vary, WALL_FACTOR_1, KC_B20, *sets)
            for name, (case, vary, sets) in sweeps.items()]
    report = py + [str(ROOT / "scripts" / "sway_sweep_report.py")]
    subprocess.run(report + [str(DOCS / "sway_sweep_rectangle.md"),
                             f"ISPH dx 0.02={OUT / 'sweep_rect' / 'sweep.csv'}",
                             f"ISPH dx 0.01={OUT / 'sweep_rect_dx0.01' / 'sweep.csv'}",
                             f"ISPH dx 0.02, A B/20={DOCS / 'sway_sweep_rectangle_b20.csv'}#ISPH dx 0.02",
                             f"ISPH dx 0.01, A B/20={DOCS / 'sway_sweep_rectangle_b20.csv'}#ISPH dx 0.01",
                             "--made", "python scripts/validate.py --sway (" + "; ".join(cmds[:2]) + ")"],
                   check=True)
    subprocess.run(report + [str(DOCS / "sway_sweep_circle.md"),
                             f"ISPH dx 0.02={OUT / 'sweep_circ' / 'sweep.csv'}",
                             f"ISPH dx 0.02, A B/20={DOCS / 'sway_sweep_circle_b20.csv'}#ISPH dx 0.02",
                             "--circle",
                             "--made", f"python scripts/validate.py --sway ({cmds[2]})"],
                   check=True)


CONVERGENCE = {  # name: case, omega' range, dx
    "rectangle_dx0.04": ("sway_rectangle", "0.5:1.5:0.1", "0.04"),
    "rectangle_dx0.005": ("sway_rectangle", "0.8:1.5:0.1", "0.005"),
    "circle_dx0.04": ("sway_circle", "0.7:1.5:0.1", "0.04"),
    "circle_dx0.01": ("sway_circle", "0.7:1.5:0.1", "0.01"),
}


def sway_convergence():
    """The resolution study of the sway curves (see the module docstring)."""
    cmds = []
    for name, (case, vary, dx) in CONVERGENCE.items():
        cmds.append(sway_sweep(name, case, vary, WALL_FACTOR_1, KC_B20, f"solver.dx={dx}"))
        shutil.copy(OUT / f"sweep_{name}" / "sweep.csv", DOCS / f"sway_sweep_{name}.csv")

    def medium(run, done, doc):
        return str(done) if done.exists() else f"{DOCS / doc}#{run}"

    script = [sys.executable, str(ROOT / "scripts" / "sway_convergence.py")]
    rect = ["dx 0.04=" + str(DOCS / "sway_sweep_rectangle_dx0.04.csv"),
            "dx 0.02=" + medium("ISPH dx 0.02", OUT / "sweep_rect" / "sweep.csv",
                                "sway_sweep_rectangle.csv"),
            "dx 0.01=" + medium("ISPH dx 0.01", OUT / "sweep_rect_dx0.01" / "sweep.csv",
                                "sway_sweep_rectangle.csv"),
            "dx 0.005=" + str(DOCS / "sway_sweep_rectangle_dx0.005.csv")]
    subprocess.run(script + [str(DOCS / "sway_convergence.md"), *rect, "--made",
                             "python scripts/validate.py --sway-convergence ("
                             + "; ".join(cmds[:2]) + ")"], check=True)
    circ = ["dx 0.04=" + str(DOCS / "sway_sweep_circle_dx0.04.csv"),
            "dx 0.02=" + medium("ISPH dx 0.02", OUT / "sweep_circ" / "sweep.csv",
                                "sway_sweep_circle.csv"),
            "dx 0.01=" + str(DOCS / "sway_sweep_circle_dx0.01.csv")]
    subprocess.run(script + [str(DOCS / "sway_convergence_circle.md"), *circ, "--circle",
                             "--made", "python scripts/validate.py --sway-convergence ("
                             + "; ".join(cmds[2:]) + ")"], check=True)


WALL_FACTOR_0 = {  # name: case, omega' range, dx (None: the sized dx); all with wall_factor 0
    "rectangle_wf0_dx0.04": ("sway_rectangle", "0.5:1.5:0.1", "0.04"),
    "rectangle_wf0_dx0.02": ("sway_rectangle", "0.5:1.5:0.1", "0.02"),
    "rectangle_wf0_dx0.01": ("sway_rectangle", "0.5:1.5:0.1", "0.01"),
    "rectangle_wf0_dx0.005": ("sway_rectangle", "0.8:1.5:0.1", "0.005"),
    "circle_wf0_dx0.02": ("sway_circle", "0.5:1.5:0.1", None),
}


def sway_wall_factor_0():
    """The resolution study of the rectangle and the circle's curve again without the
    artificial viscosity between the water and the walls (physics.viscosity.wall_factor = 0,
    session 23): sway_convergence_wf0.md and sway_sweep_circle_wf0.md beside the factor-1
    ones."""
    cmds = {}
    for name, (case, vary, dx) in WALL_FACTOR_0.items():
        cmds[name] = sway_sweep(name, case, vary, "physics.viscosity.wall_factor=0", KC_B20,
                                *([f"solver.dx={dx}"] if dx else []))
        shutil.copy(OUT / f"sweep_{name}" / "sweep.csv", DOCS / f"sway_sweep_{name}.csv")
    made = "python scripts/validate.py --sway-wall-factor-0 ("
    rect = [f"dx {n.rsplit('dx', 1)[1]}={DOCS / f'sway_sweep_{n}.csv'}"
            for n in WALL_FACTOR_0 if n.startswith("rectangle")]
    subprocess.run([sys.executable, str(ROOT / "scripts" / "sway_convergence.py"),
                    str(DOCS / "sway_convergence_wf0.md"), *rect, "--made",
                    made + "; ".join(v for k, v in cmds.items() if k.startswith("rect")) + ")"],
                   check=True)
    subprocess.run([sys.executable, str(ROOT / "scripts" / "sway_depth.py"),
                    str(DOCS / "sway_depth.md"), *(r.split("=", 1)[1] for r in rect), "--made",
                    "python scripts/validate.py --sway-wall-factor-0"], check=True)
    subprocess.run([sys.executable, str(ROOT / "scripts" / "sway_sweep_report.py"),
                    str(DOCS / "sway_sweep_circle_wf0.md"),
                    f"ISPH dx 0.02, wall_factor 0={DOCS / 'sway_sweep_circle_wf0_dx0.02.csv'}",
                    f"ISPH dx 0.02, wall_factor 1={DOCS / 'sway_sweep_circle.csv'}#ISPH dx 0.02",
                    "--circle", "--made", made + cmds["circle_wf0_dx0.02"] + ")"], check=True)


if __name__ == "__main__":
    if "--sway-curve" in sys.argv:
        subprocess.run(["bash", str(ROOT / "scripts" / "sway_curve.sh"), str(OUT / "sway_curve"),
                        str(DOCS / "sway_curve.md")], check=True,
                       env={**os.environ, "PY": sys.executable})
    elif "--sway-wall-factor-0" in sys.argv:
        OUT.mkdir(parents=True, exist_ok=True)
        sway_wall_factor_0()
    elif "--sway-convergence" in sys.argv:
        OUT.mkdir(parents=True, exist_ok=True)
        sway_convergence()
    elif "--sway" in sys.argv:
        OUT.mkdir(parents=True, exist_ok=True)
        sway()
    elif "--isph-waves" in sys.argv:
        # the ISPH wave tank: `--isph-waves [--dx 0.005] [--end 12] [--set key=value]` (default dx 0.01 and
        # 0.005, H/dx = 5 and 10, 15 s: about 15 min and an hour)
        OUT.mkdir(parents=True, exist_ok=True)
        argv = sys.argv[1:]
        dxs = [argv[i + 1] for i, a in enumerate(argv) if a == "--dx"] or ["0.01", "0.005"]
        ends = [argv[i + 1] for i, a in enumerate(argv) if a == "--end"]
        extra = [f"solver.end_time={ends[0]}"] if ends else []
        extra += [argv[i + 1] for i, a in enumerate(argv) if a == "--set"]
        waves("isph", dxs, "wave_tank_isph.md",
              "`python scripts/validate.py " + " ".join(argv) + "`", extra)
    else:
        main()
