"""Scaling and memory: time per particle-step and peak memory per particle from about 1e4 to
1e6 particles, both solvers, on the dam break (column and walls; dx chosen for the count).

Each size runs in its own process so its peak memory (ru_maxrss) is its own; the memory per
particle is (peak - the process's footprint before the scene is built) / particles. The first
step (JIT, first AMG hierarchy) is left out of the timing; the next --steps steps are timed
with the solver's per-phase timers. The column is at rest during the timed steps (the start
of the dam break), so ISPH's CG iterations are those of a fluid starting to move.

    python scripts/scaling.py [--sizes 1e4,3e4,1e5,3e5,1e6] [--steps 40]

Writes docs/validation/scaling.{md,json} and scaling.png.
"""

from __future__ import annotations

import argparse
import json
import math
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
DOC = ROOT / "docs" / "validation"


def dx_for(n: float) -> float:
    """dx giving about n particles in the dam break: 2 m^2 of fluid and three wall layers
    along 4 m of bottom and two 3 m sides: 2 / dx^2 + 30 / dx = n."""
    return (30 + math.sqrt(900 + 8 * n)) / (2 * n)


def one(scheme: str, n: float, steps: int) -> dict:
    from sphsim.config import load_case
    from sphsim.simulation import Simulation

    base = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    dx = dx_for(n)
    with tempfile.TemporaryDirectory() as tmp:
        case = load_case(ROOT / "cases" / "dam_break.yaml", [
            f"solver.dx={dx:.6g}", f"solver.scheme={scheme}", f"output.path={tmp}/s.nc",
            "output.snapshot_interval=1e9", "output.series_interval=1e9", "solver.end_time=1e9",
            "probes.boundary_forces=false", "probes.surge_front=false"])
        t0 = time.perf_counter()
        sim = Simulation(case, overwrite=True)
        build = time.perf_counter() - t0
        st = sim.state
        sv = sim.solver
        sv.prepare(st)
        st.dt = sv.stable_dt(st.particles, case.solver)
        t0 = time.perf_counter()
        sv.step(st, st.dt)
        first = time.perf_counter() - t0
        for k in sv.timers:
            sv.timers[k] = 0.0
        its = []
        t0 = time.perf_counter()
        for _ in range(steps):
            dt = st.dt
            sv.step(st, dt)
            st.dt = min(sv.stable_dt(st.particles, case.solver), 1.1 * dt)
            if scheme == "isph":
                its.append(sv.pressure.stats["iterations"])
        wall = time.perf_counter() - t0
    npart = st.particles.n
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    row = {"scheme": scheme, "target": n, "dx": dx, "particles": npart, "steps": steps,
           "wall_s": wall, "us_per_particle_step": 1e6 * wall / (npart * steps),
           "first_step_s": first, "build_s": build, "peak_rss_mb": peak, "base_rss_mb": base,
           "bytes_per_particle": (peak - base) * 1024 * 1024 / npart,
           "phases": {k: v / wall for k, v in sv.timers.items()}}
    if its:
        row["cg_iterations_mean"] = sum(its) / len(its)
    return row


NOTES = [  # what the table alone does not say; kept here so a re-run keeps it
    "Measured 2026-12-14 05:57-06:04 UTC (session 16), alone on the cores, on the machine "
    "running at about half the speed of the rows these replace (commit aba9af3, 2026-12-12, "
    "when `sphsim bench` gave 146-186 steps/s on two threads, bench.txt; 89.8 today): then "
    "WCSPH 0.196-0.305 us a "
    "particle-step, 228-238 bytes a particle at the margin; ISPH 7.69-10.2 us, CG 10.9-16.2 "
    "iterations a step, 1,520-1,641 bytes. Since then ISPH keeps its AMG hierarchy with a "
    "Galerkin refresh (amg.md, session 15) and sums over a pair list built twice a step "
    "(isph_profile.md, session 16), which holds 20 bytes a pair (19 pairs a particle here) "
    "and raised the marginal memory to 2,031-2,800 bytes a particle; ISPH's cost per "
    "particle-step now grows 19% from 3e5 to 1e6 particles, WCSPH's 2%.",
    "Re-measured 2026-12-14 15:05-15:09 UTC (session 19), alone on the cores, with the "
    "session's two-block Gauss-Seidel sweeps and the finest AMG level given each new system "
    "(amg.md, session 19), on a machine faster than in session 16: WCSPH 0.188-0.297 us a "
    "particle-step; ISPH 1.52-1.91 us up to 1e5 particles (about half of session 16's 3.1-3.3), "
    "2.45 at 3e5 and 3.23 at 1e6. **ISPH's cost per particle-step now bends: +96% from 1e5 to "
    "1e6**, and the assembly of the pressure matrix takes most of it (13% of the step at 1e5, "
    "33% at 1e6: 0.21 -> 1.07 us a particle). The code before the session (0ed38f4, a git "
    "worktree, `--sizes 1e6 --schemes isph`, 15:09-15:12 UTC) made 3.49 us at 1e6 with the "
    "assembly 21% of it (0.73 us), against session 16's 9%: the assembly's bend was there "
    "before this session's changes and grows with them (a suspect: the fine-level update keeps "
    "the last step's matrix, about 200 MB at 1e6, alive through the next assembly); not yet "
    "explained or fixed (issue 6).",
    "Session 20 (2026-12-14 16:40-16:43 UTC, `--schemes isph`, alone; the WCSPH rows are "
    "session 19's): **the bend was fresh memory, not arithmetic.** Timing the assembly's "
    "parts at 1e6 particles (out/s20/asm_bench.py, a throw-away script): filling the matrix "
    "into arrays just allocated took 1.6-1.9 s, refilling arrays already touched 0.11-0.15 s; "
    "the process spent 45 s in the kernel for 20 s of user time. Each new page is faulted and "
    "zeroed on first touch, and this machine (a Firecracker VM that hands freed memory back to "
    "its host) pays a host fault on top: touching 1 GB of fresh numpy memory took 14.5 s, "
    "rewriting it 0.14 s. scipy also scanned and copied the 64-bit column indices into 32-bit "
    "ones at every step. The matrix is now assembled in 32-bit indices into arrays of a pool "
    "(sphsim/buffers.py) that are reused once no matrix or hierarchy holds them (three per "
    "array in steady state): at 1e6 the assembly fell from 1.64 s to 0.14-0.18 s a step and "
    "the step from 3.1 s to 1.5-1.7 s (out/s20/asm_steps.py). ISPH now costs 1.43-2.34 us a "
    "particle-step from 1e4 to 1e6: +25% from 1e5 to 1e6 (was +96%). What grows is the "
    "pressure solve, 0.41 -> 0.68 us a particle at 6.8-7.0 CG iterations a step, with the "
    "fine matrix (12 bytes an entry, 37 entries a row, 450 MB at 1e6) streamed about five "
    "times an iteration, past the 480 MB L3 from 3e5 particles on: memory bandwidth, which "
    "a smaller matrix (32-bit values in the preconditioner) would ease; not done. The 1e4 row "
    "(2.34 us) is the noisiest of the table: 0.94 s of timed loop.",
    "Session 36 (2026-12-22 02:06-02:08 UTC, `--schemes wcsph`, alone; the ISPH rows are "
    "session 20's): WCSPH with the pair loop that visits each pair once (wcsph_profile.md). "
    "Two calls minutes apart gave 0.191-0.265 and 0.166-0.211 us a particle-step (the table: "
    "the second), with `sphsim bench --threads 2` at 286 steps/s between them: the machine's "
    "minute moves these rows more than the code does, and against session 19's 0.188-0.297 "
    "they say little; the same-process comparison of wcsph_profile.md (1.57-1.85x on the dam "
    "break) is the measure of the change. The cost per particle-step stays flat from 1e4 to "
    "1e6 particles (no bend), the memory 309 bytes a particle at 1e6 (290 in session 19: the "
    "loop's per-particle arrays, V and p / rho^2 since session 35, the body force's (p - p_h)"
    " / rho^2 now).",
    "Session 37 (2026-12-22 03:52-03:53 UTC, `--schemes isph`, alone; the WCSPH rows are "
    "session 36's): ISPH with the pressure solve of sessions 35-37 (faster sums, "
    "isph_profile.md; CG and the V-cycle in one compiled call and the AMG hierarchy on a "
    "sparsified copy of the system, amg.md, session 37): 0.98-1.23 us a particle-step from 1e4 "
    "to 1e6 particles (session 20: 1.43-2.34), and flat from 1e5 on (1.00, 0.984, 0.986 at "
    "1e5, 3e5, 1e6 against session 20's +25% from 1e5 to 1e6). Which change straightened it "
    "was not measured; a suspect is the sparsified finest level the V-cycle streams, 10 of "
    "the 18.5 entries a row on the dam break (session 20 found the solve's growth there). The "
    "solve is 26-28% of the step at every size, CG 7.3-7.9 iterations a step; the memory 2,797 "
    "bytes a particle at 1e6 (3,123 in session 20). Rows from other sessions' machine speeds: "
    "the ratio to session 20 mixes the code's gain with the machine's.",
]


def write(rows, argv):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    (DOC / "scaling.json").write_text(json.dumps(rows, indent=1))
    lines = ["# Scaling and memory", "",
             f"Made by `python scripts/scaling.py {' '.join(argv)}` on the project's 2-core "
             "machine (numba on 2 threads). Dam break at rest for the timed steps; time per "
             "particle-step over the timed steps (first step apart); memory per particle = "
             "(peak RSS - RSS before the scene) / particles.", "",
             *[x for n in NOTES for x in (n, "")],
             "| scheme | particles | dx [m] | steps | wall [s] | us / particle-step | "
             "first step [s] | scene build [s] | peak MB | bytes / particle | phases |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        ph = ", ".join(f"{k} {100 * v:.0f}%" for k, v in r["phases"].items())
        if "cg_iterations_mean" in r:
            ph += f"; CG {r['cg_iterations_mean']:.1f} its/step"
        lines.append(f"| {r['scheme']} | {r['particles']} | {r['dx']:.4g} | {r['steps']} | "
                     f"{r['wall_s']:.2f} | {r['us_per_particle_step']:.3g} | "
                     f"{r['first_step_s']:.2f} | {r['build_s']:.2f} | {r['peak_rss_mb']:.0f} | "
                     f"{r['bytes_per_particle']:.0f} | {ph} |")
    lines += ["", "Marginal memory between consecutive sizes (the fixed footprint of the JIT-"
              "compiled code and libraries apart): "]
    for s in ("wcsph", "isph"):
        sub = sorted([r for r in rows if r["scheme"] == s], key=lambda r: r["particles"])
        marg = [f"{a['particles']:,}-{b['particles']:,}: "
                f"{(b['peak_rss_mb'] - a['peak_rss_mb']) * 2**20 / (b['particles'] - a['particles']):.0f}"
                for a, b in zip(sub, sub[1:])]
        if marg:
            lines.append(f"- {s}: " + "; ".join(marg) + " bytes per particle")
    fig, ax = plt.subplots(1, 2, figsize=(10, 3.8))
    for s, mk in (("wcsph", "o-"), ("isph", "s--")):
        sub = sorted([r for r in rows if r["scheme"] == s], key=lambda r: r["particles"])
        if not sub:
            continue
        n = [r["particles"] for r in sub]
        ax[0].semilogx(n, [r["us_per_particle_step"] for r in sub], mk, label=s)
        ax[1].semilogx(n, [r["bytes_per_particle"] for r in sub], mk, label=s)
    ax[0].set_ylabel("us per particle-step")
    ax[1].set_ylabel("bytes per particle (peak)")
    for a in ax:
        a.set_xlabel("particles")
        a.grid(alpha=0.3, which="both")
        a.legend()
        a.set_ylim(bottom=0)
    fig.tight_layout()
    fig.savefig(DOC / "scaling.png", dpi=110)
    plt.close(fig)
    (DOC / "scaling.md").write_text("\n".join(lines) + "\n\n![scaling](scaling.png)\n")


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    ap = argparse.ArgumentParser()
    ap.add_argument("--sizes", default="1e4,3e4,1e5,3e5,1e6")
    ap.add_argument("--steps", type=int, default=40)
    ap.add_argument("--schemes", default="wcsph,isph")
    ap.add_argument("--one", help=argparse.SUPPRESS)
    ap.add_argument("--report", help="only rewrite the table from the JSON rows, with this as "
                                     "the command line that made them")
    a = ap.parse_args(argv)
    if a.one:
        s, n = a.one.split(":")
        print("ROW " + json.dumps(one(s, float(n), a.steps)), flush=True)
        return 0
    store = DOC / "scaling.json"
    rows = json.loads(store.read_text()) if store.exists() else []
    if a.report:
        write(rows, a.report.split())
        return 0
    for s in a.schemes.split(","):
        for n in (float(v) for v in a.sizes.split(",")):
            print(f"running {s} {n:g}", flush=True)
            p = subprocess.run([sys.executable, __file__, "--one", f"{s}:{n}", "--steps",
                                str(a.steps)], capture_output=True, text=True)
            got = [ln[4:] for ln in p.stdout.splitlines() if ln.startswith("ROW ")]
            if p.returncode != 0 or not got:
                print(f"  failed (exit {p.returncode}): {p.stderr[-2000:]}", flush=True)
                continue
            row = json.loads(got[0])
            rows = [r for r in rows if (r["scheme"], r["target"]) != (s, n)] + [row]
            rows.sort(key=lambda r: (r["scheme"] != "wcsph", r["particles"]))
            write(rows, argv)
            print(f"  {row['particles']} particles: {row['us_per_particle_step']:.3g} us/particle-"
                  f"step, {row['bytes_per_particle']:.0f} B/particle", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
