"""The hard cases of the stability study, each in a full size (`make validate`,
scripts/stability.py) and a small one (the fast suite, tests/test_stability.py).

A case either runs and is judged by `post.stability.assess`, or is expected to be refused at
load time (a CaseError naming the key) or caught by the health check during the run (a
diagnosis, status failed, output kept): never a NaN field.
"""

from __future__ import annotations

import math
import resource
import time
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
CASES = ROOT / "cases"

# the steep wave (H/L = 0.06 at T = 1 s, L = 1.56 m in 0.5 m of water) and the short wave of
# the high end of the sweep (kh = 3: T = 0.82 s, L = 1.05 m, H/L = 0.04)
STEEP = ["wavemaker.wave_height=0.0937"]
SHORT = ["wavemaker.period=0.82", "wavemaker.wave_height=0.042"]
COARSE_TANK = ["domain.length=3.0", "fluid[0].x=[0,3.0]", "damping.length=1.2",
               "probes.gauges=[1.05,1.3]", "probes.points=[[1.05,0.3]]"]
SWAY_OUT = ["output.snapshot_interval=0.25"]
TALL = ["domain.height=14.0"]
# still water for 100 gravity-wave crossings of the tank
STILL_FULL = ["solver.dx=0.025", "solver.end_time=45", "output.snapshot_interval=1",
              "output.series_interval=0.02"]
STILL_SMALL = ["solver.dx=0.05", "solver.end_time=45", "output.snapshot_interval=1",
               "output.series_interval=0.05"]


@dataclass
class HardCase:
    name: str
    what: str
    case: str
    full: list
    small: list
    expect: str = "stable"  # stable | refused | caught | stable_or_caught
    still: bool | None = None
    schemes: tuple = ("wcsph", "isph")
    note: str = ""
    extra: dict = field(default_factory=dict)


def _steep_weight(name, weight, what, note):
    """The steep waves with ISPH at a given density-invariant weight."""
    w = f"solver.isph.density_invariant={weight}"
    return HardCase(name, what, "wave_tank.yaml",
                    STEEP + ["solver.dx=0.02", "solver.end_time=30",
                             "output.snapshot_interval=1", w],
                    STEEP + COARSE_TANK + ["solver.dx=0.04", "solver.end_time=6",
                                           "output.snapshot_interval=1", w],
                    schemes=("isph",), note=note)


HARD_CASES = [
    HardCase("still_water", "still water for 100 gravity-wave crossings (45 s)",
             "hydrostatic.yaml",
             STILL_FULL,
             STILL_SMALL),
    HardCase("still_water_clip0", "the still water above with the wall pressure clipped at zero "
             "as Adami et al. do (physics.wall_pressure_floor=zero; the default is the mirror "
             "floor, terms/wall_adami2012.py)",
             "hydrostatic.yaml",
             STILL_FULL + ["physics.wall_pressure_floor=zero"],
             STILL_SMALL + ["physics.wall_pressure_floor=zero"],
             schemes=("wcsph",),
             note="kept to show why the floor is the mirror: clipped at zero, the dry wall rows "
                  "push the top corner particles off the walls"),
    HardCase("still_water_settled", "the still water above, started after a 0.5 s settling "
             "pre-run (solver.settle_time, sphsim/settle.py)", "hydrostatic.yaml",
             STILL_FULL + ["solver.settle_time=0.5"],
             STILL_SMALL + ["solver.settle_time=0.5"],
             note="from the lattice WCSPH's top corner particles reach 0.75% of sqrt(g d) at "
                  "t = 0.12 s (dx = 0.025; 1.6% before the mirror floor and the |W| weights of "
                  "terms/wall_adami2012.py, session 13); settled, 0.02%"),
    HardCase("dam_break_impact", "dam break to t = 2 s: impact on the far wall and the "
             "overturning jet", "dam_break.yaml",
             TALL + ["solver.dx=0.02", "solver.end_time=2.0", "output.snapshot_interval=0.05"],
             TALL + ["solver.dx=0.04", "solver.end_time=1.5", "output.snapshot_interval=0.05"],
             note="small size at dx = 0.04: at dx = 0.05 WCSPH was stable on one machine and on "
                  "another (AMD EPYC, 2026-12-13) caught at t = 1.40 s, two particles by the far "
                  "wall pulled to 0.64 rho0 as the jet fell back (the run is chaotic, and the "
                  "compiled loops differ by CPU); "
                  "tank walls raised from 3 m to 14 m: the jet that runs up the far (free-slip) "
                  "wall leaves it at 11.6 m/s (WCSPH, dx = 0.02, t = 0.8 s) and 14.7 m/s (ISPH, "
                  "t = 0.9 s), above the front's 2 sqrt(g H) = 8.9 m/s, and its tip climbs to "
                  "8.4 m (WCSPH) and 11.4 m (ISPH) by t = 2 s (runs in a 30 m tank, "
                  "out/spray); with the 8 m walls of the last table 4 and 2 particles left "
                  "over the top"),
    HardCase("steep_waves", "steep waves H/L = 0.06 (T = 1 s) for 30 periods (small: 6)", "wave_tank.yaml",
             STEEP + ["solver.dx=0.02", "solver.end_time=30", "output.snapshot_interval=1"],
             STEEP + COARSE_TANK + ["solver.dx=0.04", "solver.end_time=6",
                                    "output.snapshot_interval=1"]),
    _steep_weight("steep_waves_di", 1.0, "the steep waves with ISPH's density-invariant "
                  "source at weight 1 beside the divergence-free one",
                  "weight 1 as the sway block sets it; the wave cases set 0.1"),
    _steep_weight("steep_waves_df", 0, "the steep waves with ISPH's divergence-free source "
                  "alone (the wave cases' density-invariant weight 0.1 set to 0)",
                  "the fluid's volume drifts (mean particle height up 0.4 dx in 12 s), the "
                  "reason the wave cases set weight 0.1 (waves.md, session 12)"),
    HardCase("short_waves", "waves at the high end of the sweep, kh = 3 (T = 0.82 s, H/L = "
             "0.04), 20 periods", "wave_tank.yaml",
             SHORT + ["solver.dx=0.02", "solver.end_time=16.4", "output.snapshot_interval=1"],
             SHORT + COARSE_TANK + ["solver.dx=0.03", "solver.end_time=8.2",
                                    "output.snapshot_interval=1"]),
    HardCase("sway_large", "sway of the B/T = 2 rectangle at A/B = 0.2, omega' = 1",
             "sway_rectangle.yaml", ["sway.amplitude=0.08"] + SWAY_OUT,
             ["sway.amplitude=0.08", "solver.dx=0.04", "sway.cycles=2"] + SWAY_OUT),
    HardCase("sway_fast", "sway of the rectangle at the highest omega' of the sweep, 1.5",
             "sway_rectangle.yaml", ["sway.omega_prime=1.5"] + SWAY_OUT,
             ["sway.omega_prime=1.5", "solver.dx=0.04", "sway.cycles=2"] + SWAY_OUT),
    HardCase("coarsest_dam_break", "dam break at the coarsest dx the case accepts (column "
             "width / 4)", "dam_break.yaml",
             ["solver.dx=0.25", "solver.end_time=2.0"], ["solver.dx=0.25", "solver.end_time=2.0"],
             expect="stable_or_caught"),
    HardCase("too_coarse_dam_break", "dam break at dx = column width / 3.9: refused",
             "dam_break.yaml", ["solver.dx=0.2564"], ["solver.dx=0.2564"], expect="refused"),
    HardCase("coarsest_waves", "wave tank at the coarsest dx its wave height accepts (dx = H)",
             "wave_tank.yaml", COARSE_TANK + ["solver.dx=0.05", "solver.end_time=5"],
             COARSE_TANK + ["solver.dx=0.05", "solver.end_time=5"], expect="stable_or_caught"),
    HardCase("coarsest_still_water", "still water at the coarsest dx the case accepts (depth "
             "/ 4), 45 s", "hydrostatic.yaml", ["solver.dx=0.125", "solver.end_time=45"],
             ["solver.dx=0.125", "solver.end_time=45"], expect="stable_or_caught"),
    HardCase("coarsest_still_water_settled", "the coarsest still water, started after a 1 s "
             "settling pre-run (solver.settle_time)", "hydrostatic.yaml",
             ["solver.dx=0.125", "solver.end_time=45", "solver.settle_time=1.0"],
             ["solver.dx=0.125", "solver.end_time=45", "solver.settle_time=1.0"],
             expect="stable_or_caught"),
    HardCase("coarsest_sway", "sway of the rectangle at the coarsest dx the sway block accepts "
             "(T / 2)", "sway_rectangle.yaml", ["sway.draft_cells=2"] + SWAY_OUT,
             ["sway.draft_cells=2", "sway.cycles=2"] + SWAY_OUT, expect="stable_or_caught"),
    HardCase("dt_refused", "WCSPH with solver.dt fixed at 5x the acoustic limit: refused",
             "dam_break.yaml", ["solver.dx=0.04", "solver.dt=0.0015"],
             ["solver.dx=0.04", "solver.dt=0.0015"], expect="refused", schemes=("wcsph",)),
    HardCase("dt_too_large", "solver.dt fixed at 1.9x the acoustic limit (WCSPH; accepted "
             "at load) and at 0.02 s (ISPH): caught by the health check", "dam_break.yaml",
             ["solver.dx=0.04", "solver.end_time=1.0"], ["solver.dx=0.04", "solver.end_time=1.0"],
             expect="caught", extra={"wcsph": ["solver.dt=0.00044"], "isph": ["solver.dt=0.02"]}),
]


def by_name(name: str) -> HardCase:
    for c in HARD_CASES:
        if c.name == name:
            return c
    raise KeyError(name)


def run_hard_case(hc: HardCase, scheme: str, size: str, outdir) -> dict:
    """Run one hard case with one scheme; returns outcome, criteria and cost."""
    from .config import load_case
    from .errors import CaseError
    from .simulation import Simulation

    out = Path(outdir) / f"{hc.name}_{scheme}_{size}.nc"
    sets = list(hc.full if size == "full" else hc.small) + list(hc.extra.get(scheme, []))
    sets += [f"solver.scheme={scheme}", f"output.path={out}", "probes.boundary_forces=true"]
    row = {"case": hc.name, "scheme": scheme, "size": size, "sets": sets, "expect": hc.expect}
    t0 = time.perf_counter()
    try:
        case = load_case(CASES / hc.case, sets)
        sim = Simulation(case, overwrite=True)
    except CaseError as e:
        row.update(outcome="refused", message=e.format(), passed=hc.expect == "refused",
                   wall_s=time.perf_counter() - t0)
        return row
    res = sim.run()
    row.update(particles=res.n_particles, steps=res.steps, t=res.t,
               wall_s=time.perf_counter() - t0, loop_s=res.wall, dx=case.solver.dx,
               peak_rss_mb=resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024)
    if res.status == "failed":
        row["message"] = res.diagnosis.format()
    judge(hc, row, out, caught=res.status == "failed")
    if math.isfinite(res.t) and res.t > 0:
        row["wall_per_sim_s"] = res.wall / res.t
    return row


def judge(hc: HardCase, row: dict, out, caught: bool) -> dict:
    """Criteria, outcome and verdict of a hard case's row from its result file `out`; also
    re-judges a stored row after the criteria change (scripts/stability.py --reassess)."""
    from .post.result import open_result
    from .post.stability import assess
    r = open_result(out)
    try:
        crit = assess(r, hc.still)
    finally:
        r.close()
    row["criteria"] = [c.__dict__ for c in crit]
    row["failed"] = [c.name for c in crit if not c.passed]
    if caught:
        row["outcome"] = "caught"
        nan_free = next(c for c in crit if c.name == "finite").passed
        row["passed"] = hc.expect in ("caught", "stable_or_caught") and nan_free
    else:
        row["outcome"] = "stable" if not row["failed"] else "unstable"
        row["passed"] = hc.expect in ("stable", "stable_or_caught") and not row["failed"]
    return row
