"""ISPH against WCSPH at equal dx: wall time per simulated second, steps, error, ISPH phases.

Runs the dam break (front against Martin & Moyce) and the still tank (bottom pressure against
rho g H) with both schemes and writes docs/validation/isph.md.

    python scripts/isph_vs_wcsph.py --dx 0.02 [--dx 0.01] [--out docs/validation/isph.md]
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from sphsim.config import load_case  # noqa: E402
from sphsim.post.dam_break import front_comparison  # noqa: E402
from sphsim.post.hydrostatic import hydrostatic_comparison  # noqa: E402
from sphsim.post.result import open_result  # noqa: E402
from sphsim.post.waves import wave_analysis  # noqa: E402
from sphsim.simulation import Simulation  # noqa: E402


# the coarse tank of tests/test_wave_tank.py: 3 m, dx = 0.025 m (H/dx = 2), 5 s
WAVE_SET = ["solver.dx=0.025", "solver.end_time=5.0", "domain.length=3.0", "fluid[0].x=[0,3.0]",
            "damping.length=1.2", "wavemaker.ramp_periods=1", "probes.gauges=[1.05,1.3]",
            "probes.points=[[1.05,0.3]]", "output.snapshot_interval=1.0"]


def run(case_file, scheme, overrides, tmp):
    out = Path(tmp) / f"{Path(case_file).stem}_{scheme}.nc"
    case = load_case(ROOT / "cases" / case_file, [f"solver.scheme={scheme}",
                                                  f"output.path={out}"] + overrides)
    sim = Simulation(case, overwrite=True)
    t0 = time.perf_counter()
    res = sim.run()
    wall = time.perf_counter() - t0
    r = open_result(out)
    row = {"case": case.name, "scheme": scheme, "dx": case.solver.dx, "status": res.status,
           "particles": res.n_particles, "steps": res.steps, "t": res.t,
           "wall_s": wall, "loop_s": res.wall, "startup_s": res.startup,
           "wall_per_sim_s": res.wall / max(res.t, 1e-12), "timers": res.timers}
    ser = r.series
    if "ppe_iterations" in ser:
        its = ser["ppe_iterations"].values[1:]
        row["cg_iterations_mean"] = float(its.mean())
        row["cg_iterations_max"] = float(its.max())
        row["amg_rebuilds"] = int(ser["ppe_rebuilds"].values[-1])
    return r, row


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--dx", type=float, action="append")
    ap.add_argument("--out", default=str(ROOT / "docs" / "validation" / "isph.md"))
    a = ap.parse_args(argv)
    dxs = a.dx or [0.02]
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for scheme in ("wcsph", "isph"):
            for dx in dxs:
                r, row = run("dam_break.yaml", scheme, [f"solver.dx={dx}"], tmp)
                fc = front_comparison(r)
                row["front_max_err"] = fc["max_abs_relative_error"]
                row["front_max_err_shifted"] = fc["max_abs_relative_error_gate_shifted"]
                r.close()
                rows.append(row)
                print(json.dumps({k: v for k, v in row.items() if k != "timers"}), flush=True)
                r, row = run("hydrostatic.yaml", scheme, [f"solver.dx={dx / 2}",
                                                          "solver.end_time=2.0"], tmp)
                hc = hydrostatic_comparison(r)
                row.update({k: hc[k] for k in hc if k.endswith("ratio")})
                row["max_velocity_over_sqrt_gH"] = hc["max_velocity_over_sqrt_gH"]
                r.close()
                rows.append(row)
                print(json.dumps({k: v for k, v in row.items() if k != "timers"}), flush=True)
            r, row = run("wave_tank.yaml", scheme, WAVE_SET, tmp)
            wa = wave_analysis(r, window=(3.0, 5.0))
            row["H_error_gauge0"] = wa["gauges"][0]["H_error"]
            row["H_error_gauge1"] = wa["gauges"][1]["H_error"]
            row["p_error"] = wa["probes"][0]["p_error"]
            row["u_error"] = wa["probes"][0]["u_error"]
            r.close()
            rows.append(row)
            print(json.dumps({k: v for k, v in row.items() if k != "timers"}), flush=True)
    write_table(rows, a.out, " ".join(sys.argv[1:]))


def write_table(rows, path, args):
    lines = ["# ISPH against WCSPH at equal dx", "",
             f"Made by `python scripts/isph_vs_wcsph.py {args}` on the project's 2-core machine, "
             f"{time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}, one run at a time.",
             "Wall time per simulated second is the run loop's time (JIT and set-up apart); "
             "the machine's speed drifts by up to 2x from one session to the next "
             "(speed_vs_error.md), so compare the rows of one table. The dam break runs ISPH "
             "at the case's solver.isph.cfl = 0.4 (cfl_study.md).", "",
             "## Dam break (cases/dam_break.yaml), front against Martin & Moyce (1952)", "",
             "| scheme | dx [m] | particles | steps | wall / simulated s | front max err | "
             "with T + 0.175 | CG its mean / max | AMG builds | status |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        if r["case"] != "dam_break":
            continue
        its = (f"{r['cg_iterations_mean']:.1f} / {r['cg_iterations_max']:.0f}"
               if "cg_iterations_mean" in r else "-")
        lines.append(f"| {r['scheme']} | {r['dx']:g} | {r['particles']} | {r['steps']} | "
                     f"{r['wall_per_sim_s']:.1f} s | {100 * r['front_max_err']:.1f}% | "
                     f"{100 * r['front_max_err_shifted']:.1f}% | {its} | "
                     f"{r.get('amg_rebuilds', '-')} | {r['status']} |")
    lines += ["", "## Still water (cases/hydrostatic.yaml, dx halved, 2 s)", "",
              "| scheme | dx [m] | steps | wall / simulated s | particle bottom p / rho g (H - y) | "
              "wall bottom p | side-wall force | max speed / sqrt(gH) |", "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        if r["case"] != "hydrostatic":
            continue
        lines.append(f"| {r['scheme']} | {r['dx']:g} | {r['steps']} | {r['wall_per_sim_s']:.2f} s | "
                     f"{r['particle_bottom_pressure_ratio']:.4f} | "
                     f"{r.get('wall_bottom_pressure_ratio', float('nan')):.4f} | "
                     f"{r.get('wall_left_force_ratio', float('nan')):.4f} | "
                     f"{r['max_velocity_over_sqrt_gH']:.2e} |")
    lines += ["", "## Coarse wave tank (tests/test_wave_tank.py set-up: 3 m, dx = 0.025 m, "
              "H/dx = 2, window 3-5 s), against linear theory", "",
              "| scheme | steps | wall / simulated s | H at 1.05 m | H at 1.3 m | probe u | "
              "probe p |", "|---|---|---|---|---|---|---|"]
    for r in rows:
        if r["case"] != "wave_tank":
            continue
        lines.append(f"| {r['scheme']} | {r['steps']} | {r['wall_per_sim_s']:.2f} s | "
                     f"{100 * r['H_error_gauge0']:+.1f}% | {100 * r['H_error_gauge1']:+.1f}% | "
                     f"{100 * r['u_error']:+.1f}% | {100 * r['p_error']:+.1f}% |")
    lines += ["", "## ISPH phases (share of the loop time, first step with its JIT included)",
              ""]
    for r in rows:
        if r["scheme"] == "isph":
            tot = sum(r["timers"].values()) or 1.0
            ph = ", ".join(f"{k} {100 * v / tot:.0f}%" for k, v in r["timers"].items())
            lines.append(f"- {r['case']} dx = {r['dx']:g}: {ph}")
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    Path(path).write_text("\n".join(lines) + "\n")
    print("wrote", path)


if __name__ == "__main__":
    np.seterr(all="ignore")
    main()
