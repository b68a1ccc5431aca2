"""Wave-tank sweep over kh (issue 3): for each kh the tank, gauges and damping layer are sized
from the wave length L of that kh (depth h = 0.5 m as cases/wave_tank.yaml), so every wave
gets the same test: gauges every L/2 from x = 1.1 m (two depths off the paddle) over four
wave lengths and one more L/4 past the last (the pair for the reflection analysis of Goda &
Suzuki 1976, which needs a spacing other than a multiple of L/2), two wave lengths of clear
water beyond the last of the grid, a damping layer one wave length long; the run lasts three periods past the time the wave reflected from the start of
the layer could reach the last gauge of the grid (the reflection pair is fitted over those). H = min(0.05 m, 0.04 L) (H/L at most 0.04, below the steep-wave range).
One table of first-gauge height error, decay per wave length, reflection and cost against kh:
docs/validation/wave_sweep.{md,csv,json}. Runs one after another (resumable: done points are
kept in the JSON unless --again, and a run cut short that left a checkpoint, its result file
in --work, is continued with `sphsim run --resume`, so a point longer than a session runs in
pieces).

Usage: python scripts/wave_sweep.py [--kh 3.0 1.6 1.2] [--dx 0.01] [--scheme isph] [--again]
       [--second-order]   (Madsen's 1971 second-order stroke, wavemaker.second_order; its own rows)
Cost (ISPH, dx = 0.01, 2 threads): about 7 min at kh = 3, 14 min at 1.6, 18 min at 1.2;
kh = 0.8 needs a 31 m tank (155,000 particles, about an hour) and kh = 0.5 one of 50 m. At
H/dx = 10 (dx = 0.005, 306,000 particles at kh = 1.6) 77 min at kh = 1.6 (session 18);
`sphsim check` with the overrides of `overrides()` gives the steps within 1%.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
DOC = ROOT / "docs" / "validation"
DEPTH = 0.5
X_FIRST = 1.1


def overrides(kh: float, dx: float, scheme: str, out: str, second_order: bool = False) -> list[str]:
    from sphsim.theory import group_speed, omega_from_k
    k = kh / DEPTH
    L = 2 * math.pi / k
    omega = float(omega_from_k(k, DEPTH))
    cg = float(group_speed(omega, DEPTH))
    H = min(0.05, 0.04 * L)
    gauges = [round(X_FIRST + 0.5 * L * i, 4) for i in range(9)]
    layer_start = gauges[-1] + 2 * L
    gauges.append(round(gauges[-1] + 0.25 * L, 4))  # a pair 0.25 L apart for Goda & Suzuki
    length = round(layer_start + L, 3)
    T = 2 * math.pi / omega
    end = (2 * layer_start - gauges[-2]) / cg + 3 * T  # three periods of the reflected wave
    return [f"wavemaker.kh={kh}", "wavemaker.period=null", f"wavemaker.wave_height={H:.4f}",
            f"domain.length={length}", f"fluid[0].x=[0,{length}]", f"damping.length={L:.3f}",
            f"probes.gauges=[{','.join(f'{g:g}' for g in gauges)}]",
            f"probes.points=[[{gauges[2]:g},0.35]]", f"solver.dx={dx}",
            f"solver.scheme={scheme}", f"solver.end_time={end:.2f}",
            "output.snapshot_interval=2.0", f"output.path={out}"] + (
                ["wavemaker.second_order=true"] if second_order else [])


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--kh", nargs="*", type=float, default=[3.0, 1.6, 1.2])
    ap.add_argument("--dx", type=float, default=0.01)
    ap.add_argument("--scheme", default="isph", choices=["wcsph", "isph"])
    ap.add_argument("--again", action="store_true")
    ap.add_argument("--second-order", action="store_true",
                    help="Madsen's second-order stroke correction (wavemaker.second_order)")
    ap.add_argument("--reanalyse", action="store_true",
                    help="recompute the stored rows from their result files, run nothing")
    ap.add_argument("--work", default=str(ROOT / "out" / "wave_sweep"))
    a = ap.parse_args(argv)
    work = Path(a.work)
    work.mkdir(parents=True, exist_ok=True)
    store = DOC / "wave_sweep.json"
    rows = json.loads(store.read_text()) if store.exists() else []
    if a.reanalyse:
        rows = [analyse(r["file"], r) if Path(r.get("file", "")).exists() else r for r in rows]
        store.write_text(json.dumps(rows, indent=1))
        write(rows)
        return 0
    for kh in a.kh:
        key = (kh, a.dx, a.scheme, a.second_order)
        if not a.again and any(_key(r) == key for r in rows):
            continue
        tag = "_madsen" if a.second_order else ""
        out = str(work / f"kh{kh:g}_{a.scheme}_{a.dx:g}{tag}.nc")
        sets = overrides(kh, a.dx, a.scheme, out, a.second_order)
        resume = not a.again and resumable(out)
        cmd = [sys.executable, "-m", "sphsim.cli", "run", str(ROOT / "cases" / "wave_tank.yaml"),
               "--resume" if resume else "--overwrite", "--quiet"] + [
                   x for s in sets for x in ("--set", s)]
        print(f"{'resuming' if resume else 'running'} kh = {kh:g} ({a.scheme}, dx = {a.dx:g})",
              flush=True)
        t0 = time.perf_counter()
        p = subprocess.run(cmd, capture_output=True, text=True)
        wall = time.perf_counter() - t0
        if p.returncode != 0:
            print(f"  failed: {p.stderr[-1500:]}", flush=True)
            continue
        extra = {}
        if resume:  # the loop's time summed over the pieces, from the result's series
            extra = {"note": f"resumed from a checkpoint; {wall:.0f} s in the last piece, "
                             "wall = the run's loop time over all its pieces (series wall_time)"}
            wall = loop_wall(out)
        row = analyse(out, {"kh": kh, "dx": a.dx, "scheme": a.scheme,
                            "second_order": a.second_order, "wall_s": wall,
                            "measured": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
                            "command": "python scripts/wave_sweep.py " + " ".join(argv),
                            "file": out, **extra})
        for ln in p.stdout.splitlines() + p.stderr.splitlines():
            if "particle-steps/s" in ln and "steps in" in ln:
                row["run_line"] = ln.strip()
        rows = [q for q in rows if _key(q) != key] + [row]
        rows.sort(key=lambda q: (q["scheme"], q["dx"], q["kh"], q.get("second_order", False)))
        store.write_text(json.dumps(rows, indent=1))
        write(rows)
        print(f"  first gauge {100 * row['first_gauge_error']:+.1f}%, decay "
              f"{100 * row['decay_per_wavelength']:.1f}%/L, K_r {row['K_r']:.3f}, "
              f"{wall:.0f} s", flush=True)
    return 0


def resumable(out: str) -> bool:
    """Whether `out` is a run cut short (a session's end, a crash) that left a checkpoint: the
    sweep then continues it with `sphsim run --resume` (the same steps as one piece) instead
    of starting again, so a point longer than a session is run in pieces."""
    from sphsim.output import checkpoint_path
    from sphsim.post.result import open_result
    if not (Path(out).exists() and checkpoint_path(out).exists()):
        return False
    try:
        r = open_result(out)
    except Exception:
        return False
    status = r.status
    r.close()
    return status != "finished" and not status.startswith("failed")


def loop_wall(out: str) -> float:
    """The run's wall time summed over its pieces (the series' wall_time, carried across a
    resume by the checkpoint)."""
    from sphsim.post.result import open_result
    r = open_result(out)
    w = float(r.series["wall_time"].values[-1])
    r.close()
    return w


def _key(r: dict) -> tuple:
    return (r["kh"], r["dx"], r["scheme"], bool(r.get("second_order", False)))


def analyse(out: str, row: dict) -> dict:
    """The table row of one finished run (the analysis of `sphsim postprocess`)."""
    from sphsim.post.result import open_result
    from sphsim.post.waves import wave_analysis
    r = open_result(out)
    w = wave_analysis(r)
    steps = int(r.series["step"].values[-1])
    r.close()
    fg = w.get("first_gauge") or {}
    clean = [g for g in w["gauges"] if g.get("window_ok") and math.isfinite(g.get("H1", math.nan))]
    refl = w.get("reflection") or {}
    return {**row, "period": w["period"], "wavelength": w["wavelength"], "H": w["H_target"],
            "H_over_dx": w["H_over_dx"], "first_gauge_error": fg.get("H_error", math.nan),
            "decay_per_wavelength": w.get("decay_per_wavelength", math.nan),
            "decay_span_wavelengths": w.get("decay_span_wavelengths", math.nan),
            "K_r": refl.get("K_r", math.nan), "K_r_window": refl.get("window"),
            "clean_gauges": len(clean), "gauges": len(w["gauges"]),
            "errors": [g.get("H_error", math.nan) for g in w["gauges"]], "steps": steps}


def _win(r) -> str:
    w = r.get("K_r_window")
    return f" ({w[0]:.1f}-{w[1]:.1f} s)" if w else ""


def write(rows):
    keys = ["scheme", "dx", "kh", "second_order", "period", "wavelength", "H", "H_over_dx", "first_gauge_error",
            "decay_per_wavelength", "decay_span_wavelengths", "K_r", "clean_gauges", "steps",
            "wall_s", "measured"]
    with open(DOC / "wave_sweep.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    lines = ["# Wave tank against kh", "",
             "Made by `python scripts/wave_sweep.py` (each row's own command in "
             "wave_sweep.json; tank, gauges and layer sized from each kh's wave length, see the "
             "script's docstring). Targets (issue 3): first-gauge height within 3% of Biesel "
             "at H/dx >= 10, decay below 3% per wave length over four wave lengths, K_r below "
             "5%. Wall times: one run at a time on the 2-core machine, 2 threads. K_r by "
             "Goda & Suzuki (1976) from the pair of gauges within two wave lengths of the "
             "layer, fitted over one common window, the last three periods (in brackets); "
             "the kh = 1.6 run ended 1.2 s after the reflected wave could first reach the "
             "pair, so its K_r covers only part of the reflected train. Decay: exponential "
             "fit over every gauge two depths or more from the paddle (their own windows)."
             " ISPH rows measured before 2026-12-13 18:15 UTC ran before the wave cases set "
             "the density-invariant weight 0.1 (solver.isph.density_invariant; waves.md, "
             "session 12): divergence-free source alone, reproduced with `--set "
             "solver.isph.density_invariant=0`.",
             "",
             "| scheme | dx [m] | kh | stroke | T [s] | L [m] | H [m] | H/dx | first gauge | decay / L "
             "(over) | K_r | gauges with a clean window | steps | wall [s] | per-gauge error |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        errs = " ".join(f"{100 * e:+.1f}" for e in r["errors"])
        lines.append(
            f"| {r['scheme']} | {r['dx']:g} | {r['kh']:g} | "
            f"{'Madsen' if r.get('second_order') else 'linear'} | {r['period']:.3f} | "
            f"{r['wavelength']:.2f} | {r['H']:.3f} | {r['H_over_dx']:.1f} | "
            f"{100 * r['first_gauge_error']:+.1f}% | {100 * r['decay_per_wavelength']:.1f}% "
            f"({r['decay_span_wavelengths']:.1f} L) | {r['K_r']:.3f}{_win(r)} | {r['clean_gauges']} of "
            f"{r['gauges']} | {r['steps']} | {r['wall_s']:.0f}{' (' + r['note'] + ')' if r.get('note') else ''} | {errs} |")
    (DOC / "wave_sweep.md").write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    sys.exit(main())
