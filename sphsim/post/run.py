"""`sphsim postprocess`: pick the comparisons the case asks for, write CSV, JSON and PNG."""

from __future__ import annotations

import csv
import json
from pathlib import Path

from ..errors import CaseError
from .dam_break import front_comparison, plot_front
from .hydrostatic import hydrostatic_comparison
from .result import open_result
from .waves import plot_gauges, wave_analysis


def _write_rows(path, keys, rows) -> None:
    """A CSV of the dicts `rows`, one column per key (blank where a row lacks it)."""
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(keys)
        for r in rows:
            w.writerow([r.get(k, "") for k in keys])


def postprocess(path, outdir=None, window=None) -> dict:
    """The comparisons of result `path` into `outdir`; `window` (t0, t1) [s] replaces the
    automatic steady window of the wave gauges, the reflection pair and the sway fit."""
    if window is not None and not (window[1] > window[0] >= 0.0):
        raise CaseError(f"--window {window[0]:g} {window[1]:g}: needs 0 <= t0 < t1")
    res = open_result(path)
    try:
        out = Path(outdir) if outdir else Path(str(path).removesuffix(".nc") + "_post")
        out.mkdir(parents=True, exist_ok=True)
        kind = res.case.reference.kind
        summary = {"result": str(path), "status": res.status, "reference": kind, "files": []}
        if kind == "martin_moyce" or "front_x" in res.series:
            cmp = front_comparison(res)
            with open(out / "front.csv", "w", newline="") as f:
                w = csv.writer(f)
                w.writerow(["T", "Z_reference", "Z_sim", "relative_error", "Z_sim_gate_shifted",
                            "relative_error_gate_shifted"])
                for row in zip(cmp["T"], cmp["Z_reference"], cmp["Z_sim"], cmp["relative_error"],
                               cmp["Z_sim_gate_shifted"], cmp["relative_error_gate_shifted"]):
                    w.writerow([f"{v:.6g}" for v in row])
            slim = {k: v for k, v in cmp.items() if not k.startswith("sim_")}
            (out / "front.json").write_text(json.dumps(slim, indent=2))
            plot_front(cmp, out / "front_vs_martin_moyce.png")
            summary["front"] = {k: slim[k] for k in ("max_abs_relative_error",
                                                     "mean_abs_relative_error",
                                                     "max_abs_relative_error_gate_shifted", "T_max")}
            summary["files"] += [str(out / n) for n in ("front.csv", "front.json",
                                                        "front_vs_martin_moyce.png")]
        if kind == "hydrostatic":
            h = hydrostatic_comparison(res)
            (out / "hydrostatic.json").write_text(json.dumps(h, indent=2))
            summary["hydrostatic"] = h
            summary["files"].append(str(out / "hydrostatic.json"))
        if res.case.wavemaker is not None:
            wa = wave_analysis(res, window)
            keys = ["gauge", "x", "H1", "H_theory", "H_error", "H2", "H3", "mean_level", "phase",
                    "phase_theory", "phase_error", "H_zero_crossing", "T_zero_crossing", "t0", "t1", "window_ok"]
            _write_rows(out / "gauges.csv", keys, wa["gauges"])
            if wa["probes"]:
                _write_rows(out / "probes.csv", list(wa["probes"][0]), wa["probes"])
                summary["files"].append(str(out / "probes.csv"))
            (out / "waves.json").write_text(json.dumps(wa, indent=2))
            plot_gauges(res, wa, out / "gauges_vs_theory.png")
            summary["waves"] = {k: wa.get(k) for k in ("H_over_dx", "first_gauge",
                                                       "decay_per_wavelength", "reflection")}
            summary["files"] += [str(out / n) for n in ("gauges.csv", "waves.json",
                                                        "gauges_vs_theory.png")]
        if any(b.motion.type == "sinusoidal" for b in res.case.boundaries):
            from .coefficients import sway_analysis
            sw = sway_analysis(res, window)
            if sw:
                (out / "sway.json").write_text(json.dumps(sw, indent=2))
                keys = ("body", "omega_prime", "a_prime", "a_prime_potential", "b_prime",
                        "b_prime_potential", "depth", "a_prime_finite_depth",
                        "b_prime_finite_depth", "cycles", "window", "step",
                        "a_prime_half_step_earlier", "b_prime_half_step_earlier")
                summary["sway"] = [{k: r[k] for k in keys if k in r} for r in sw]
                summary["files"].append(str(out / "sway.json"))
        (out / "summary.json").write_text(json.dumps(summary, indent=2))
        return summary
    finally:
        res.close()
