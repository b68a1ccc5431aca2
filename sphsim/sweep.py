"""`sphsim sweep`: independent runs of one case over a grid of key values, in parallel, into one
table (CSV and NetCDF) and, for sway, the a22' and b22' curves beside the potential-flow
reference.

Each point is the case with `--set` overrides; its result is `<out>/<key>=<value>[,...].nc`.
Points run on a local process pool (default) or on a dask.distributed cluster (`--scheduler
ADDRESS`). A point whose run fails is retried (`--retries`) and, if it still fails, reported as
failed in the table; the others are kept. A point whose result file holds a finished run of the
same resolved case is not run again, so re-running a sweep finishes what is missing; a point
cut off part-way (a killed sweep, a lost worker) continues from its last checkpoint when that
was written for the same case (only solver.end_time, output.* and the pressure solver's
settings may differ, as with `sphsim run --resume`), and starts from t = 0 otherwise.
"""

from __future__ import annotations

import csv
import itertools
import math
import os
from pathlib import Path

import numpy as np

from .errors import CaseError

CORE_COLUMNS = ("status", "attempts", "skipped", "particles", "steps", "t_end", "wall_s",
                "wall_per_sim_s", "message")


def parse_values(text: str, key: str, flag: str = "--vary") -> list:
    """'a:b:step' (b included), 'a,b,c' (numbers or words) -> values."""
    try:
        if ":" in text:
            a, b, st = (float(v) for v in text.split(":"))
            if st <= 0 or b < a:
                raise ValueError
            return [float(v) for v in np.round(np.arange(a, b + 0.5 * st, st), 12)]
        vals = [v.strip() for v in text.split(",") if v.strip()]
        if not vals:
            raise ValueError
        try:
            return [float(v) for v in vals]
        except ValueError:
            return vals
    except ValueError:
        raise CaseError(f"{flag} {key}".rstrip() + ": expected 'start:stop:step' (stop > start, "
                        f"step > 0) or 'a,b,c', got '{text}'") from None


def parse_vary(specs: list[str]) -> list[tuple[str, list]]:
    if not specs:
        raise CaseError("--vary: give at least one KEY=VALUES, e.g. "
                        "--vary sway.omega_prime=0.5:1.5:0.1")
    out = []
    for s in specs:
        key, sep, vals = s.partition("=")
        if not sep or not key.strip():
            raise CaseError(f"--vary '{s}': expected KEY=VALUES")
        out.append((key.strip(), parse_values(vals.strip(), key.strip())))
    keys = [k for k, _ in out]
    if len(set(keys)) != len(keys):
        raise CaseError("--vary: a key is given twice")
    return out


def _fmt(v) -> str:
    """A value as it goes into an override, a result's name and the table: the short form
    (`:g`) where it reads back as the same number, else every digit, so that two values of
    a sweep never become one case (`:g` alone kept six digits: 0.0050929582 and 0.0050929587
    both ran as 0.00509296, into one file)."""
    if not isinstance(v, float):
        return str(v)
    short = f"{v:g}"
    return short if float(short) == v else repr(float(v))  # numpy's float64 repr names its type


def grid(varies, zipped: bool = False) -> list[dict]:
    """Cartesian product of the values, as {key: value} per point; with `zipped` the lists
    paired point by point instead (all of one length), e.g. each frequency of a sway curve
    with the dx it needs."""
    keys = [k for k, _ in varies]
    if zipped:
        lengths = {k: len(v) for k, v in varies}
        if len(set(lengths.values())) != 1:
            raise CaseError("--zip: every --vary needs as many values as the others, got "
                            + ", ".join(f"{k} {n}" for k, n in lengths.items()))
        return [dict(zip(keys, combo)) for combo in zip(*(v for _, v in varies))]
    return [dict(zip(keys, combo)) for combo in itertools.product(*(v for _, v in varies))]


def point_name(point: dict) -> str:
    name = ",".join(f"{k}={_fmt(v)}" for k, v in point.items())
    return "".join(c if c.isalnum() or c in "=,._-" else "_" for c in name)


def plan(case_path, varies, sets, outdir, zipped: bool = False) -> list[dict]:
    """Every point with its overrides and result path; each point's case is loaded now, so a
    bad value stops the sweep before anything runs (with the point named)."""
    from .config import load_case

    outdir = Path(outdir)
    pts = []
    seen = {}
    for point in grid(varies, zipped):
        name = point_name(point)
        if name in seen:
            raise CaseError(f"sweep points {seen[name]} and {point} would write the same result "
                            f"{name}.nc: give values that differ in their name", source="--vary")
        seen[name] = point
        out = outdir / f"{name}.nc"
        overrides = list(sets) + [f"{k}={_fmt(v)}" for k, v in point.items()]
        overrides.append(f"output.path={out}")
        try:
            case = load_case(case_path, overrides)
        except CaseError as e:
            raise CaseError(f"sweep point {name}: {e.format()}") from None
        pts.append({"point": point, "name": name, "path": str(out), "overrides": overrides,
                    "case": case})
    return pts


def _finished_same(path: Path, case) -> bool:
    if not path.exists():
        return False
    try:
        from .post.result import open_result
        res = open_result(path)
    except CaseError:
        return False
    try:
        return res.status == "finished" and \
            res.case.model_dump(exclude={"output"}) == case.model_dump(exclude={"output"})
    finally:
        res.close()


def analyse(path) -> dict:
    """What a finished point's result says: cost, and the comparison its case asks for."""
    from .post.result import open_result

    res = open_result(path)
    try:
        ser = res.series
        t_end = float(ser["time"].values[-1]) if ser["time"].size else 0.0
        wall = float(ser["wall_time"].values[-1]) if "wall_time" in ser else math.nan
        row = {"status": res.status.split(":")[0], "particles": int(res.snapshots.sizes["particle"]),
               "steps": int(ser["step"].values[-1]) if "step" in ser else 0, "t_end": t_end,
               "wall_s": wall, "wall_per_sim_s": wall / t_end if t_end > 0 else math.nan}
        case = res.case
        if any(b.motion.type == "sinusoidal" for b in case.boundaries):
            from .post.coefficients import sway_analysis
            sw = sway_analysis(res)
            if sw:
                r = sw[0]
                row.update({k: r[k] for k in ("omega_prime", "a_prime", "b_prime",
                                              "a_prime_potential", "b_prime_potential",
                                              "a_prime_error", "b_prime_error")})
                for k in ("a_prime_scatter", "b_prime_scatter", "cycles", "depth",
                          "a_prime_finite_depth", "b_prime_finite_depth", "step",
                          "a_prime_half_step_earlier", "b_prime_half_step_earlier"):
                    if k in r:
                        row[k] = r[k]
        if case.wavemaker is not None and case.probes.gauges:
            from .post.waves import wave_analysis
            wa = wave_analysis(res)
            row["H_error_first_gauge"] = wa.get("first_gauge", {}).get("H_error", math.nan)
            row["decay_per_wavelength"] = wa.get("decay_per_wavelength", math.nan)
            row["K_r"] = (wa.get("reflection") or {}).get("K_r", math.nan)
        if "front_x" in ser:
            from .post.dam_break import front_comparison
            row["front_max_error"] = front_comparison(res)["max_abs_relative_error"]
        return row
    finally:
        res.close()


def run_point(case_path: str, overrides: list[str], path: str, threads: int) -> dict:
    """Run one point (in a worker); raises RuntimeError when the run fails, so the pool or
    the cluster retries it."""
    import numba

    from .config import load_case

    numba.set_num_threads(max(1, min(threads, numba.config.NUMBA_NUM_THREADS)))
    case = load_case(case_path, overrides)
    res = _start(case).run()
    if res.status != "finished":
        msg = res.diagnosis.format() if res.diagnosis is not None else res.status
        raise RuntimeError(msg.splitlines()[0] if msg else "failed")
    return analyse(path)


def _start(case):
    """The point's simulation: resumed from its checkpoint when an earlier try left one for the
    same case (a sweep that was killed, a worker lost), else from t = 0 over whatever is there."""
    from .output import checkpoint_path
    from .simulation import Simulation

    if checkpoint_path(case.output.path).exists():
        try:
            return Simulation(case, resume=True)
        except (CaseError, OSError):  # another case's, or damaged
            pass
    return Simulation(case, overwrite=True)


def _watch_parent(parent: int, every: float = 2.0) -> None:
    """Pool initializer: a worker whose parent sweep is gone (killed, even with SIGKILL)
    exits instead of running its point on as an orphan."""
    import threading
    import time

    def watch():
        while os.getppid() == parent:
            time.sleep(every)
        os._exit(1)

    threading.Thread(target=watch, daemon=True).start()


def _local(jobs, workers, threads, retries, report):
    import signal
    from concurrent.futures import ProcessPoolExecutor
    from multiprocessing import get_context

    results = {}
    attempts = {j["name"]: 0 for j in jobs}

    def stop(signum, frame):
        raise KeyboardInterrupt

    old = signal.signal(signal.SIGTERM, stop)
    ex = ProcessPoolExecutor(max_workers=workers, mp_context=get_context("spawn"),
                             initializer=_watch_parent, initargs=(os.getpid(),))
    try:
        return _local_loop(ex, jobs, threads, retries, report, results, attempts)
    except BaseException:
        for proc in list(getattr(ex, "_processes", {}).values()):
            proc.terminate()
        ex.shutdown(wait=False, cancel_futures=True)
        raise
    finally:
        ex.shutdown(wait=True)
        signal.signal(signal.SIGTERM, old)


def _local_loop(ex, jobs, threads, retries, report, results, attempts):
    from concurrent.futures import as_completed

    def submit(j):
        attempts[j["name"]] += 1
        return ex.submit(run_point, j["case_path"], j["overrides"], j["path"], threads)

    pending = {submit(j): j for j in jobs}
    while pending:
        fut = next(as_completed(pending))
        j = pending.pop(fut)
        try:
            results[j["name"]] = dict(fut.result(), attempts=attempts[j["name"]])
            report(j["name"], results[j["name"]])
        except Exception as e:  # a failed run or a dead worker: retry, then report
            if attempts[j["name"]] <= retries:
                report(j["name"], {"status": "retrying", "message": str(e)})
                pending[submit(j)] = j
            else:
                results[j["name"]] = {"status": "failed", "message": str(e),
                                      "attempts": attempts[j["name"]]}
                report(j["name"], results[j["name"]])
    return results


def _dask(jobs, scheduler, threads, retries, report):
    from distributed import Client, as_completed

    results = {}
    with Client(scheduler) as client:
        futs = {client.submit(run_point, j["case_path"], j["overrides"], j["path"], threads,
                              key=f"sphsim-{j['name']}-{os.getpid()}", pure=False,
                              retries=retries): j for j in jobs}
        for fut in as_completed(futs):
            j = futs[fut]
            try:
                results[j["name"]] = dict(fut.result(), attempts=None)
            except Exception as e:
                results[j["name"]] = {"status": "failed", "message": str(e),
                                      "attempts": retries + 1}
            report(j["name"], results[j["name"]])
    return results


def longest_first(jobs: list[dict]) -> list[dict]:
    """The jobs (dicts with their loaded "case") in order of their estimated cost (`sphsim check`'s particle-steps), the
    longest first: the greedy longest-processing-time order, so that a pool of workers is not
    left with one long point running alone at the end (a sway curve's low frequencies cost
    tens of times its high ones)."""
    from .estimate import estimate

    def cost(j):
        try:
            e = estimate(j["case"], with_notes=False)
            return e.steps * sum(e.counts.values())
        except Exception:  # an estimate that fails leaves the point where it was
            return 0.0
    return sorted(jobs, key=cost, reverse=True)


def run_sweep(case_path, varies, sets=(), outdir="sweep", workers=None, scheduler=None,
              retries=1, report=lambda name, row: None, zipped: bool = False) -> dict:
    """Run (or reuse) every point, the longest first; write sweep.csv, sweep.nc and, for
    sway, sweep_sway.png (rows in the order of the grid). Returns {"rows": [...],
    "files": [...]}."""
    outdir = Path(outdir)
    pts = plan(case_path, varies, sets, outdir, zipped)
    outdir.mkdir(parents=True, exist_ok=True)
    pending, done = [], {}
    for p in pts:
        if _finished_same(Path(p["path"]), p["case"]):
            done[p["name"]] = dict(analyse(p["path"]), skipped=True, attempts=0)
            report(p["name"], dict(done[p["name"]], status="done before"))
        else:
            pending.append(p)
    jobs = [{"name": p["name"], "case_path": str(case_path), "overrides": p["overrides"],
             "path": p["path"]} for p in longest_first(pending)]
    cores = os.cpu_count() or 1
    if jobs:
        if scheduler:
            done.update(_dask(jobs, scheduler, 1, retries, report))
        else:
            workers = max(1, min(workers or cores, len(jobs)))
            done.update(_local(jobs, workers, max(1, cores // workers), retries, report))
    keys = [k for k, _ in varies]
    rows = []
    for p in pts:
        r = {"point": p["name"], **p["point"], "skipped": False, "message": ""}
        r.update(done.get(p["name"], {"status": "failed", "message": "not run"}))
        rows.append(r)
    from .config import case_to_yaml
    files = write_tables(rows, keys, outdir, case_to_yaml(pts[0]["case"]))
    if any("a_prime" in r for r in rows):
        files.append(plot_sway(rows, pts[0]["case"], outdir / "sweep_sway.png"))
    return {"rows": rows, "files": files}


def _columns(rows, keys):
    cols = ["point", *keys, *CORE_COLUMNS]
    for r in rows:
        for k in r:
            if k not in cols:
                cols.append(k)
    return cols


def write_tables(rows, keys, outdir, case_yaml: str = "") -> list[Path]:
    import xarray as xr

    cols = _columns(rows, keys)
    csv_path = Path(outdir) / "sweep.csv"
    with open(csv_path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(cols)
        for r in rows:
            w.writerow([_fmt(r[c]) if isinstance(r.get(c), float) else r.get(c, "")
                        for c in cols])
    data = {}
    for c in cols:
        vals = [r.get(c) for r in rows]
        if all(isinstance(v, (int, float, np.floating, np.integer)) and not isinstance(v, bool)
               for v in vals if v is not None) and any(v is not None for v in vals):
            data[c] = ("point", np.array([math.nan if v is None else float(v) for v in vals]))
        else:
            data[c] = ("point", np.array(["" if v is None else str(v) for v in vals], dtype=object))
    nc_path = Path(outdir) / "sweep.nc"
    xr.Dataset(data, attrs={"title": "sphsim sweep", "varied": ",".join(keys),
                            "case_yaml": case_yaml}).to_netcdf(nc_path)
    return [csv_path, nc_path]


def read_table(path) -> tuple[list[dict], object]:
    """Rows and the (first point's) case of a sweep.nc."""
    import xarray as xr

    from .config import case_from_text
    with xr.open_dataset(path) as ds:
        if ds.attrs.get("title") != "sphsim sweep":
            raise CaseError(f"{path} is not a sphsim sweep table")
        cols = {k: ds[k].values for k in ds.data_vars}
        case = case_from_text(ds.attrs["case_yaml"], source=f"{path}:case_yaml")
    n = len(next(iter(cols.values()))) if cols else 0
    rows = [{k: (float(v[i]) if v.dtype.kind == "f" else str(v[i])) for k, v in cols.items()}
            for i in range(n)]
    return rows, case


def plot_sway(rows, case, path) -> Path:
    """a22' and b22' of the finished points against omega', over the potential-flow curve of the
    section (and, for a circle, Vugts' experimental points)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from . import potential as pt

    from .post.coefficients import section_of
    from .post.reference import vugts_circle

    ok = [r for r in rows if r.get("status") == "finished" and "a_prime" in r
          and np.isfinite(r.get("a_prime", np.nan))]
    b = next(b for b in case.boundaries if b.motion.type == "sinusoidal")
    beam = b.x[1] - b.x[0]
    draft = max(f.y[1] for f in case.fluid) - b.y[0]
    w = np.linspace(0.3, 1.8, 61)
    ref = pt.curve(section_of(b, draft), w, case.g)
    fig, ax = plt.subplots(1, 2, figsize=(10, 4), constrained_layout=True)
    for a, key, label in ((ax[0], "a", "a22' = a22 / (rho A0)"),
                          (ax[1], "b", "b22' = b22 / (rho A0) sqrt(B / 2g)")):
        a.plot(w, [math.nan if r["irregular"] else r[f"{key}22_prime"] for r in ref], "k-",
               lw=1, label="potential flow (Frank close-fit; gaps: irregular frequencies)")
        if b.shape == "circle":
            wv, val, _ = vugts_circle(f"{key}xx")
            a.plot(wv, val, "s", mfc="none", color="0.3", ms=5, label="Vugts (1968) experiment")
        if ok:
            yerr = [r.get(f"{key}_prime_scatter", 0.0) for r in ok]
            a.errorbar([r["omega_prime"] for r in ok], [r[f"{key}_prime"] for r in ok],
                       yerr=yerr, fmt="o", ms=5, capsize=3, label=f"sphsim ({case.solver.scheme})")
        a.set_xlabel("omega' = omega sqrt(B / 2g)")
        a.set_ylabel(label)
        a.grid(alpha=0.3)
    ax[0].legend(fontsize=8)
    what = f"circle, B = {beam:g} m" if b.shape == "circle" else f"B = {beam:g} m, T = {draft:g} m section"
    fig.suptitle(f"Sway of a {what}, dx = {case.solver.dx:g} m")
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return Path(path)
