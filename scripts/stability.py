"""Stability on hard cases, both solvers: runs sphsim.stability_suite.HARD_CASES, checks the
criteria of sphsim.post.stability automatically and writes docs/validation/stability.md (with
the JSON rows beside it) and the dam-break wall-pressure plot.

    python scripts/stability.py [--size full|small] [--only NAME ...] [--out-dir out/stability]

Rows already in the JSON file for the same size are kept and not re-run (a session that ends
mid-study loses only the case in progress); --again re-runs them.
"""

from __future__ import annotations

import argparse
import json
import re
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from sphsim.stability_suite import HARD_CASES, by_name, judge, run_hard_case  # noqa: E402

DOC = ROOT / "docs" / "validation"


def wall_plot(outdir: Path, size: str, path: Path) -> bool:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    from sphsim.post.result import open_result
    fig, ax = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    drawn = False
    for scheme in ("wcsph", "isph"):
        f = outdir / f"dam_break_impact_{scheme}_{size}.nc"
        if not f.exists():
            continue
        r = open_result(f)
        se, sn = r.series, r.snapshots
        ax[0].plot(se["time"], se["force_pressure_x_right"], label=scheme)
        tags = sn.attrs["tags"].split(",")
        sel = sn["tag"].values == tags.index("right")
        y = sn["y"].values[0][sel]
        low = y < 0.5
        pmax = [float(np.nanmax(sn["p"].values[k][sel][low])) for k in range(sn.sizes["time"])]
        ax[1].plot(sn["time"], np.array(pmax) / 1000.0, "o-", ms=3, label=scheme)
        r.close()
        drawn = True
    if not drawn:
        plt.close(fig)
        return False
    ax[0].set_ylabel("pressure force on right wall [N/m]")
    ax[1].set_ylabel("max wall-particle p, y < 0.5 m [kPa]")
    ax[1].set_xlabel("t [s]")
    for a in ax:
        a.legend()
        a.grid(alpha=0.3)
    fig.suptitle(f"dam break impact on the far wall ({size})")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return True


NOTES = [  # what the rows alone do not say; kept here so a re-run keeps it
    "Session 37 (2026-12-22): the ISPH rows re-run at 03:55-04:03 UTC with the session's "
    "pressure solve (the AMG hierarchy on a sparsified copy of the system, "
    "`solver.isph.sparsify` 0.02, and the wave cases' `solver.isph.rtol: 1.0e-7`; amg.md and "
    "waves.md, session 37). steep_waves and steep_waves_df then failed on penetration: one "
    "fluid particle about a spacing behind the piston's face at y = 0.54 m (the crest's height "
    "there) from t = 9 s to the end (steep_waves; steep_waves_df from 13 s). A crest running "
    "up the face carries p = 0 at its surface, so the advancing face meets no pressure, and a "
    "particle that falls behind it stays trapped among the piston's particles. The same "
    "steep_waves run passed with either change alone (`sphsim run cases/wave_tank.yaml --set "
    "wavemaker.wave_height=0.0937 --set solver.dx=0.02 --set solver.end_time=30 --set "
    "output.snapshot_interval=1 --set solver.scheme=isph` with `--set "
    "solver.isph.sparsify=0`, or with `--set solver.isph.rtol=1e-6`): a marginal event, which "
    "the sparsified hierarchy at rtol 1e-7 happened to trigger. ISPH's last-resort wall "
    "safeguard (terms/reflection.py), which put particles back out of the fixed walls only, now "
    "puts one behind the piston's face back in front of it at the piston's speed, counted in "
    "the time series' particles_reflected. With it the steep_waves run (the command above) "
    "passes, with 2 particles put back (t = 8.09 and 8.15 s). The ISPH wave rows were re-run "
    "with it at 04:07-04:11 UTC: all pass, with particles_reflected 2 (steep_waves), 1 "
    "(steep_waves_di), 4 (steep_waves_df), 0 (short_waves, coarsest_waves) at the end of the "
    "run, particles put back in 30 periods of steep waves, not a run leaning on it.",
    "Session 38 (2026-12-24): the ISPH wave rows re-run at 11:23-11:40 UTC (one numba thread, "
    "beside the two one-thread workers of a sway sweep, so their wall times are 4 times "
    "session 37's; written to a scratch copy of this file with `--doc` and merged here) with "
    "the wave cases' collision control of fluid-wall pairs only (`solver.isph.collision.pairs: "
    "walls`; waves.md, session 38), which lifted the coarse waves' height (first gauge -6.0% "
    "against -26.8% at dx 0.04). All pass; the wall safeguard put back 0 (steep_waves), 0 "
    "(steep_waves_di), 1 (steep_waves_df), 1 (short_waves) and 0 (coarsest_waves) particles. "
    "Without any collision control (`collision: {enabled: false}`, the first trial) they "
    "passed too, but only because the safeguard put back 412, 332, 528, 141 and 6: the "
    "fluid-wall part of collision control is what keeps the water off the walls.",
]


def write_md(rows, size, path, argv, reassessed=None):
    last = f"last call `python scripts/stability.py {' '.join(argv)}`"
    if reassessed:  # keep the last run's call, say when the rows were judged again
        old = path.read_text() if path.exists() else ""
        m = re.search(r"last call `[^`]*`", old)
        last = (m.group(0) if m else "") + (f"; every row re-judged from its result file "
                                            f"with the current criteria at {reassessed} "
                                            f"(`python scripts/stability.py {' '.join(argv)}`)")
    lines = ["# Stability on hard cases", "",
             f"Made by `python scripts/stability.py --size {size}` (rows added or re-run since "
             f"with `--only NAME`; {last}) on "
             "the project's 2-core "
             "machine (cases in `sphsim/stability_suite.py`, criteria in "
             "`sphsim/post/stability.py`; `sphsim stability result.nc` checks one run).", "",
             "Criteria: the run finished; no NaN; no particle lost or beyond the boundary "
             "particles; no fluid particle more than dx/2 inside a wall, body or behind the "
             "piston in any snapshot; mass conserved to 1e-12 with a constant particle count; "
             "E - E0 - W <= 1% of M g d (W the work of the moving boundaries); dt above the "
             "floor; for still water also the largest speed below 1% of sqrt(g d), the "
             "surface flat within dx/4 and no two fluid particles closer than dx/2 (spacing, "
             "added 2026-12-14). Expected outcomes: stable, refused at load (a clear "
             "message naming the key), or caught by the health check (diagnosis, output kept). "
             "Wall times are the cost of each check, not speed figures: rows may have shared "
             "the two cores with other runs (timings: speed_vs_error.md, scaling.md). Rows "
             "re-run since 2026-12-13 10:00 UTC carry their date; the others were measured "
             "before.",
             "", "| case | scheme | particles | steps | wall [s] | expected | outcome | "
             "verdict | criteria (value) | measured |", "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        crit = "; ".join(f"{'' if c['passed'] else '**FAIL** '}{c['name']} {c['value']:.3g}"
                         for c in r.get("criteria", []))
        if r["outcome"] in ("refused", "caught"):
            msg = r["message"].splitlines()[0].replace("|", "/")
            crit = (msg + ("; " + crit if crit else ""))[:400]
        lines.append(f"| {r['case']} | {r['scheme']} | {r.get('particles', '-')} | "
                     f"{r.get('steps', '-')} | {r['wall_s']:.1f} | {r['expect']} | "
                     f"{r['outcome']} | {'pass' if r['passed'] else '**FAIL**'} | {crit} | "
                     f"{r.get('measured', '')} |")
    if size == "full":
        lines += ["", "## Notes", ""] + [x for n in NOTES for x in ("- " + n,)]
    lines += ["", "## Cases", ""]
    for hc in HARD_CASES:
        sets = hc.full if size == "full" else hc.small
        lines.append(f"- **{hc.name}**: {hc.what}. `{hc.case}` with "
                     f"`{' '.join('--set ' + s for s in sets)}`"
                     + (f" (per scheme: {hc.extra})" if hc.extra else "")
                     + (f"; {hc.note}" if hc.note else ""))
    path.write_text("\n".join(lines) + "\n")


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    ap = argparse.ArgumentParser()
    ap.add_argument("--size", choices=["full", "small"], default="full")
    ap.add_argument("--only", nargs="*")
    ap.add_argument("--scheme", nargs="*", default=["wcsph", "isph"])
    ap.add_argument("--out-dir", default=str(ROOT / "out" / "stability"))
    ap.add_argument("--doc", default=str(DOC / "stability.md"))
    ap.add_argument("--again", action="store_true")
    ap.add_argument("--reassess", action="store_true",
                    help="judge the stored rows again from their result files in --out-dir "
                         "with the current criteria (after a criterion changed); run nothing")
    a = ap.parse_args(argv)
    outdir = Path(a.out_dir)
    outdir.mkdir(parents=True, exist_ok=True)
    doc = Path(a.doc)
    store = doc.with_suffix(".json")
    rows = json.loads(store.read_text()) if store.exists() else []
    rows = [r for r in rows if r["size"] == a.size]
    if a.reassess:
        when = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())
        for r in rows:
            out = outdir / f"{r['case']}_{r['scheme']}_{a.size}.nc"
            if r.get("outcome") == "refused" or not out.exists():
                continue
            before = r.get("passed")
            judge(by_name(r["case"]), r, out, caught=r.get("outcome") == "caught")
            r["reassessed"] = when
            print(f"{r['case']}/{r['scheme']}: {'pass' if r['passed'] else 'FAIL'}"
                  + ("" if r["passed"] == before else " (changed)"), flush=True)
        store.write_text(json.dumps(rows, indent=1, default=float))
        write_md(rows, a.size, doc, argv, reassessed=when)
        return 0
    done = {(r["case"], r["scheme"]) for r in rows}
    cases = [by_name(n) for n in a.only] if a.only else HARD_CASES
    for hc in cases:
        for scheme in hc.schemes:
            if scheme not in a.scheme:
                continue
            if (hc.name, scheme) in done and not a.again:
                continue
            print(f"running {hc.name} ({scheme}, {a.size})", flush=True)
            row = run_hard_case(hc, scheme, a.size, outdir)
            row["measured"] = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())
            rows = [r for r in rows if (r["case"], r["scheme"]) != (hc.name, scheme)] + [row]
            order = {(c.name, s): k for k, c in enumerate(HARD_CASES) for s in ("wcsph", "isph")}
            rows.sort(key=lambda r: order.get((r["case"], r["scheme"]), 999))
            store.write_text(json.dumps(rows, indent=1, default=float))
            write_md(rows, a.size, doc, argv)
            print(f"  {row['outcome']}, {'pass' if row['passed'] else 'FAIL'} "
                  f"{row.get('failed', '')} {row['wall_s']:.1f} s", flush=True)
    if wall_plot(outdir, a.size, doc.with_name("stability_dam_break_wall.png")):
        print("wrote", doc.with_name("stability_dam_break_wall.png"))
    bad = [f"{r['case']}/{r['scheme']}" for r in rows if not r["passed"]]
    print("failed:", ", ".join(bad) if bad else "none")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
