"""Typer commands: parse, call, print. No physics here.

Exit codes: 0 done, 1 run failed (blow-up, internal error), 2 bad input.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import List, Optional, Tuple

import typer

from .errors import CaseError, RunFailed

app = typer.Typer(add_completion=False, no_args_is_help=True,
                  help="sphsim: SPH for marine free-surface hydrodynamics (2D).\n\n"
                       "Exit codes: 0 done, 1 run failed, 2 bad input.")
_DEBUG = {"on": False}


@app.callback()
def _main(debug: bool = typer.Option(False, "--debug", help="show tracebacks on errors")):
    _DEBUG["on"] = debug


def _guard(fn):
    """Run a command body: CaseError -> exit 2, RunFailed -> exit 1, no traceback unless --debug."""
    try:
        return fn()
    except CaseError as e:
        if _DEBUG["on"]:
            raise
        typer.echo(f"error: {e.format()}", err=True)
        raise typer.Exit(2)
    except RunFailed as e:
        if _DEBUG["on"]:
            raise
        typer.echo(f"error: {e}", err=True)
        raise typer.Exit(1)
    except typer.Exit:
        raise
    except Exception as e:  # anything else is our bug: say so briefly
        if _DEBUG["on"]:
            raise
        typer.echo(f"internal error: {type(e).__name__}: {e} (run with --debug for the traceback)",
                   err=True)
        raise typer.Exit(1)


SET_HELP = "override a case key, e.g. --set solver.dx=0.005 (repeatable)"


@app.command()
def run(case: Path = typer.Argument(..., help="case YAML file"),
        set_: List[str] = typer.Option([], "--set", help=SET_HELP),
        overwrite: bool = typer.Option(False, "--overwrite", help="replace an existing result file"),
        resume: bool = typer.Option(False, "--resume", help="continue from the last checkpoint"),
        quiet: bool = typer.Option(False, "--quiet", "-q", help="print only the final summary")):
    """Run a case and stream results to NetCDF.

    Example: sphsim run cases/dam_break.yaml --set solver.dx=0.02 --set output.path=db.nc
    """
    def body():
        from .config import load_case
        from .progress import make_progress
        from .simulation import Simulation

        c = load_case(case, set_)
        if overwrite and resume:
            raise CaseError("--overwrite and --resume exclude each other")
        sim = Simulation(c, overwrite=overwrite, resume=resume,
                         log=(lambda m: None) if quiet else (lambda m: typer.echo(m, err=True)))
        with make_progress(c.solver.end_time, quiet) as prog:
            sim.progress = prog
            res = sim.run()
        n_steps = max(res.steps, 1)
        typer.echo(f"{res.status}: t = {res.t:.6g} s, {res.steps} steps in {res.wall:.1f} s "
                   f"({res.steps / max(res.wall, 1e-9):.1f} steps/s, "
                   f"{res.n_particles * n_steps / max(res.wall, 1e-9):.3g} particle-steps/s; "
                   f"start-up incl. JIT {res.startup:.1f} s)")
        if res.timers and res.wall > 0:
            typer.echo("phases: " + ", ".join(f"{k} {100 * v / res.wall:.0f}%"
                                              for k, v in res.timers.items()))
        import resource
        peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
        typer.echo(f"result: {res.path} (peak memory {peak:.0f} MB)")
        if res.status == "failed":
            raise RunFailed(res.diagnosis.format() + f"\n  output so far kept in {res.path}")
        if res.status == "interrupted":
            raise RunFailed(f"interrupted at t = {res.t:.6g} s; continue with --resume")
    _guard(body)


@app.command()
def check(case: Path = typer.Argument(..., help="case YAML file"),
          set_: List[str] = typer.Option([], "--set", help=SET_HELP),
          quiet: bool = typer.Option(False, "--quiet", "-q", help="only the estimates")):
    """Validate a case; print the resolved case, particle counts, dt, steps, memory and run time.

    Example: sphsim check cases/dam_break.yaml --set solver.dx=0.02
    """
    def body():
        from .config import case_to_yaml, load_case
        from .estimate import estimate

        c = load_case(case, set_)
        if not quiet:
            typer.echo("# resolved case")
            typer.echo(case_to_yaml(c))
        typer.echo(estimate(c).format())
    _guard(body)


@app.command()
def postprocess(result: Path = typer.Argument(..., help="result .nc file"),
                out: Optional[Path] = typer.Option(None, "--out", help="output folder "
                                                   "(default: <result>_post)"),
                window: Optional[Tuple[float, float]] = typer.Option(
                    None, "--window", help="T0 T1 [s]: the analysis window of the wave gauges, "
                    "the reflection pair and the sway fit, instead of the automatic one")):
    """Compare a result with its reference (Martin & Moyce front, hydrostatic pressure, wave
    gauges against linear theory, sway coefficients against potential flow).

    Example: sphsim postprocess wave_tank.nc --window 6 14
    """
    def body():
        from .post.run import postprocess as pp

        s = pp(result, out, window)
        typer.echo(json.dumps({k: v for k, v in s.items() if k != "files"}, indent=2))
        for f in s["files"]:
            typer.echo(f"wrote {f}")
    _guard(body)


@app.command()
def stability(result: Path = typer.Argument(..., help="result .nc file"),
              still: Optional[bool] = typer.Option(None, "--still/--not-still", help="apply "
                                                   "the still-water criteria (default: detected "
                                                   "from the case)"),
              as_json: bool = typer.Option(False, "--json", help="print JSON instead of text")):
    """Check a finished run for instability: NaN, lost particles, wall penetration, mass,
    energy growth beyond the work of moving boundaries, dt collapse, and for still water the
    spurious speed and the flatness of the surface. Exit code 1 when a criterion fails.

    Example: sphsim stability hydrostatic.nc
    """
    def body():
        from .post.result import open_result
        from .post.stability import assess

        res = open_result(result)
        try:
            crit = assess(res, still)
        finally:
            res.close()
        if as_json:
            typer.echo(json.dumps([c.__dict__ for c in crit], indent=2))
        else:
            for c in crit:
                typer.echo(c.format())
        failed = [c.name for c in crit if not c.passed]
        if failed:
            raise RunFailed(f"{result}: failed {', '.join(failed)}")
    _guard(body)


@app.command()
def bench(case: Path = typer.Option(Path(__file__).parent.parent / "cases" / "dam_break.yaml",
                                    help="case to time"),
          steps: int = typer.Option(2000, help="steps to time per thread count"),
          threads: str = typer.Option("1,2", help="comma-separated thread counts"),
          set_: List[str] = typer.Option([], "--set", help=SET_HELP)):
    """Time the solver step on a case: steps/s, particle-steps/s, JIT apart.

    Example: sphsim bench --steps 500 --threads 1,2
    """
    def body():
        from .bench import run_bench

        for line in run_bench(case, steps, [int(t) for t in threads.split(",")], set_):
            typer.echo(line)
    _guard(body)


@app.command()
def info(result: Path = typer.Argument(..., help="result .nc file"),
         as_json: bool = typer.Option(False, "--json", help="print JSON instead of text")):
    """Summarise a result: case, solver, version, status, frames, particles, gauges, forces,
    checkpoint.

    Example: sphsim info dam_break.nc
    """
    def body():
        from .post.info import format_info, result_info
        i = result_info(result)
        typer.echo(json.dumps(i, indent=1) if as_json else format_info(i))
    _guard(body)


def _is_sweep_table(path: Path) -> bool:
    if not path.exists():
        return False
    try:
        import xarray as xr
        with xr.open_dataset(path) as ds:
            return ds.attrs.get("title") == "sphsim sweep"
    except Exception:  # not NetCDF, or damaged: open_result says so
        return False


@app.command()
def plot(result: Path = typer.Argument(..., help="result .nc file"),
         what: List[str] = typer.Option(["all"], "--what",
                                        help="snapshot, gauges, forces or all (repeatable)"),
         field: str = typer.Option("p", help="snapshot colour: p, speed, u, v, rho or kind"),
         time: Optional[float] = typer.Option(None, help="snapshot time [s] (default: last "
                                                         "frame)"),
         surface: bool = typer.Option(True, help="mark the free surface (arc method)"),
         animate: bool = typer.Option(False, "--animate", help="also write an animation of "
                                                                "the field over all frames"),
         fmt: str = typer.Option("gif", "--format", help="animation format: gif or mp4 "
                                                          "(needs ffmpeg)"),
         fps: int = typer.Option(10, help="animation frames per second"),
         xlim: Optional[Tuple[float, float]] = typer.Option(None, help="snapshot x window "
                                                                        "[m]: XMIN XMAX"),
         ylim: Optional[Tuple[float, float]] = typer.Option(None, help="snapshot y window "
                                                                        "[m]: YMIN YMAX"),
         out: Optional[Path] = typer.Option(None, "--out", help="output folder (default: "
                                                                "<result>_plots)")):
    """Plot a result: particles coloured by a field with the free surface, gauges against
    theory, boundary forces against time; --animate for a GIF or MP4. Given a sweep table
    (sweep.nc), the a' and b' curves against the potential-flow reference. Headless PNG files.

    Example: sphsim plot dam_break.nc --field speed --time 0.5 --animate
    """
    def body():
        from .post.plots import plot_result
        from .post.result import open_result
        bad = set(what) - {"all", "snapshot", "gauges", "forces"}
        if bad:
            raise CaseError(f"--what {sorted(bad)[0]!r}: one of snapshot, gauges, forces, all")
        if fmt not in ("gif", "mp4"):
            raise CaseError(f"--format {fmt!r}: gif or mp4")
        if _is_sweep_table(result):
            from .sweep import plot_sway, read_table
            rows, case = read_table(result)
            folder = out or result.parent
            folder.mkdir(parents=True, exist_ok=True)
            typer.echo(f"wrote {plot_sway(rows, case, folder / (result.stem + '_sway.png'))}")
            return
        res = open_result(result)
        try:
            folder = out or Path(str(result).removesuffix(".nc") + "_plots")
            for f in plot_result(res, folder, what, field, time, surface, animate, fmt, fps,
                                 xlim, ylim):
                typer.echo(f"wrote {f}")
        finally:
            res.close()
    _guard(body)


@app.command()
def export(result: Path = typer.Argument(..., help="result .nc file"),
           vtk: bool = typer.Option(True, "--vtk", help="VTU files per frame plus a PVD "
                                                       "collection (ParaView)"),
           every: int = typer.Option(1, help="export every n-th frame"),
           time: Optional[float] = typer.Option(None, help="export only the frame nearest "
                                                           "this time [s]"),
           out: Optional[Path] = typer.Option(None, "--out", help="output folder (default: "
                                                                "<result>_vtk)")):
    """Export frames for ParaView: one VTU per frame (points with velocity, pressure, density,
    kind, tag, id) and a PVD file with the frame times; open the .pvd in ParaView.

    Example: sphsim export dam_break.nc --vtk --every 2
    """
    def body():
        from .post.export import export_vtk, frames_for
        from .post.result import open_result
        res = open_result(result)
        try:
            folder = out or Path(str(result).removesuffix(".nc") + "_vtk")
            files = export_vtk(res, folder, frames_for(res, every, time))
            typer.echo(f"wrote {len(files) - 1} VTU files to {folder}; open {files[-1]} "
                       "in ParaView")
        finally:
            res.close()
    _guard(body)


@app.command()
def sweep(case: Path = typer.Argument(..., help="case YAML file"),
          vary: List[str] = typer.Option([], "--vary", help="KEY=start:stop:step or KEY=a,b,c "
                                                            "(repeatable: the grid of all)"),
          zip_: bool = typer.Option(False, "--zip", help="pair the --vary lists point by "
                                                         "point (all of one length) instead "
                                                         "of the grid of all"),
          set_: List[str] = typer.Option([], "--set", help=SET_HELP),
          out: Path = typer.Option(Path("sweep"), "--out", help="folder for the results and "
                                                               "the table"),
          workers: Optional[int] = typer.Option(None, help="local processes (default: one per "
                                                           "core)"),
          scheduler: Optional[str] = typer.Option(None, help="dask.distributed scheduler "
                                                             "address, instead of local "
                                                             "processes"),
          retries: int = typer.Option(1, help="times a failed point is tried again")):
    """Run a case over a grid of key values in parallel; one table (sweep.csv, sweep.nc) and,
    for sway, a22' and b22' against omega' beside the potential-flow curve (sweep_sway.png).
    Points already finished in --out are not run again; one cut off part-way continues from
    its checkpoint. The points run the longest first (by sphsim check's estimate).

    Example: sphsim sweep cases/sway_rectangle.yaml --vary sway.omega_prime=0.5:1.5:0.1
    """
    def body():
        from .sweep import parse_vary, run_sweep
        if retries < 0 or (workers is not None and workers < 1):
            raise CaseError("--retries must be >= 0 and --workers >= 1")
        varies = parse_vary(vary)

        def report(name, row):
            extra = f" ({row['message']})" if row.get("message") else ""
            typer.echo(f"{name}: {row.get('status')}{extra}")
        s = run_sweep(case, varies, set_, out, workers, scheduler, retries, report, zip_)
        failed = [r["point"] for r in s["rows"] if r.get("status") != "finished"]
        for f in s["files"]:
            typer.echo(f"wrote {f}")
        if failed:
            typer.echo(f"{len(failed)} of {len(s['rows'])} points failed: {', '.join(failed)}",
                       err=True)
            raise typer.Exit(1)
    _guard(body)


@app.command()
def reference(section: str = typer.Option("rectangle", help="rectangle or circle"),
              beam: float = typer.Option(1.0, help="beam B [m] (circle: 2 R)"),
              draft: float = typer.Option(0.5, help="draft T [m] (rectangle)"),
              omega_prime: str = typer.Option("0.5:1.5:0.1", help="omega sqrt(B/2g) values"),
              panels: int = typer.Option(120, help="panels on the wetted contour"),
              depth: Optional[float] = typer.Option(
                  None, help="water depth [m] (rectangle): matched eigenfunctions in finite "
                  "depth instead of the deep-water panel method"),
              out: Optional[Path] = typer.Option(None, help="write the table as CSV here")):
    """Potential-flow sway added mass and damping (Frank close-fit panel method, deep water;
    with --depth, a rectangle by matched eigenfunction expansions in that depth).

    Example: sphsim reference --section rectangle --beam 0.4 --draft 0.2 --omega-prime 0.5:1.5:0.1
    """
    def body():
        from . import potential as pt
        if section not in ("rectangle", "circle"):
            raise CaseError(f"--section: expected 'rectangle' or 'circle', got '{section}'")
        if beam <= 0 or draft <= 0 or panels < 8:
            raise CaseError("--beam and --draft must be > 0 and --panels at least 8")
        if depth is not None and (section != "rectangle" or depth <= draft):
            raise CaseError("--depth: only for --section rectangle, and it must exceed --draft "
                            f"({draft:g} m); got {depth:g}")
        from .sweep import parse_values
        ws = parse_values(omega_prime, "", flag="--omega-prime")
        if not all(isinstance(w, float) for w in ws):
            raise CaseError(f"--omega-prime: expected numbers, got '{omega_prime}'")
        if depth is not None:
            from .finite_depth import rectangle_sway
            lines = ["omega_prime,omega,kh,a22_prime,b22_prime,b22_prime_from_waves"]
            for w in ws:
                r = rectangle_sway(beam, draft, depth, w * math.sqrt(2 * 9.81 / beam))
                lines.append(f"{r['omega_prime']:.4f},{r['omega']:.5f},{r['kh']:.4f},"
                             f"{r['a22_prime']:.5f},{r['b22_prime']:.5f},"
                             f"{r['b22_prime_energy']:.5f}")
            text = "\n".join(lines)
            typer.echo(text)
            if out is not None:
                out.write_text(text + "\n")
            return
        sec = pt.section(section, beam, draft, panels)
        rows = pt.curve(sec, ws)
        lines = ["omega_prime,omega,a22_prime,b22_prime,b22_prime_from_waves,irregular"]
        for r in rows:
            lines.append(f"{r['omega_prime']:.4f},{r['omega']:.5f},{r['a22_prime']:.5f},"
                         f"{r['b22_prime']:.5f},{r['b22_prime_energy']:.5f},{int(r['irregular'])}")
        text = "\n".join(lines)
        typer.echo(text)
        irr = pt.irregular_frequencies(sec)
        if irr:
            typer.echo("# irregular frequencies at omega' = " + ", ".join(f"{f:.3f}" for f in irr),
                       err=True)
        if out is not None:
            out.write_text(text + "\n")
    _guard(body)


CASES_DIR = Path(__file__).parent.parent / "cases"


@app.command()
def template(name: str = typer.Argument(..., help="dam_break, hydrostatic, wave_tank, "
                                                  "wave_tank_shallow or sway")):
    """Print a commented starter case (one of the bundled cases) to adapt.

    Example: sphsim template wave_tank > my_tank.yaml
    """
    def body():
        names = sorted(p.stem for p in CASES_DIR.glob("*.yaml"))
        name_ = {"sway": "sway_rectangle"}.get(name, name)
        if name_ not in names:
            raise CaseError(f"no template '{name}'; expected one of: {', '.join(names)}")
        typer.echo((CASES_DIR / f"{name_}.yaml").read_text().rstrip("\n"))
    _guard(body)


@app.command()
def schema():
    """Print the JSON schema of case files (for editor completion).

    Example: sphsim schema > case.schema.json
    """
    from .config import Case

    typer.echo(json.dumps(Case.model_json_schema(), indent=2))


def main():  # console script entry point
    app()


if __name__ == "__main__":
    main()
