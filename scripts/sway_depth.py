"""How much the sway tank's finite depth changes the rectangle's a22' and b22', and the sphsim
curve against the reference at the tank's own depth (issue 5: "the tank must be deep enough for
the deep-water reference to hold, or the reference must handle the finite depth").

For each omega' the depth the sway sizing gives (sphsim/sway.py: max(L / 2, 3 T), snapped to
dx), the deep-water Frank panel method (sphsim/potential.py), the eigenfunction method three wave
lengths deep (its deep-water limit, an independent check of the panel method) and at the tank's
depth (sphsim/finite_depth.py); then the finest sphsim run of each omega' from the sweep tables
against both references.

    python scripts/sway_depth.py OUT.md TABLE.csv [TABLE.csv ...] [--point W:DX:A:B] [--made CMD]
        [--note TEXT] [--title TEXT]

`sphsim sweep` tables of the rectangle; the finest run of each omega' is taken, its dx from
the table's solver.dx column (a sweep that varies it, e.g. `--zip` with sway.omega_prime) or
else from the table's name, ..._dxD.csv; TABLE.csv#COLUMN=v1,v2 keeps only the rows whose
COLUMN holds one of the values; where two runs of one omega' have the same dx, the first
given wins; --point adds a run outside any table (omega', dx, a', b'). Writes OUT.md and OUT.csv.
"""

from __future__ import annotations

import csv
import math
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from sphsim import potential as pt  # noqa: E402
from sphsim.config import Sway  # noqa: E402
from sphsim.finite_depth import rectangle_sway  # noqa: E402
from sphsim.sway import sizing  # noqa: E402

G, B, T = 9.81, 0.4, 0.2


def _pct(v, ref):
    return f"{v / ref - 1:+.1%}"


def _pm(v):
    return f" ± {v:.3f}" if math.isfinite(v) else ""


def _int(v):
    return f"{v:.0f}" if math.isfinite(v) else "-"


def magnitude_lag(a, b, a_ref, b_ref, wp):
    """The run read as the reference's force for a motion of that fraction of A and that
    delay (session 11): the complex ratio of a' - i b' / omega' to the reference's."""
    z = complex(a, -b / wp) / complex(a_ref, -b_ref / wp)
    return abs(z), -math.degrees(math.atan2(z.imag, z.real))


def main(argv):
    made, points, tables, out, notes = None, [], [], None, []
    title = "The tank's depth and the sway reference: rectangle B/T = 2"
    it = iter(argv)
    for a in it:
        if a == "--made":
            made = next(it)
        elif a == "--note":
            notes.append(next(it))
        elif a == "--title":
            title = next(it)
        elif a == "--point":
            w, dx, av, bv = (float(x) for x in next(it).split(":"))
            points.append((w, dx, av, bv, "--point", None, {}))
        elif out is None:
            out = Path(a)
        else:
            tables.append(a)
    if out is None or not (tables or points):
        raise SystemExit(__doc__)
    finest = {}
    for spec in tables:
        path, _, keep = spec.partition("#")
        m = re.search(r"_dx([0-9.]+?)\.csv$", path)
        rows_in = list(csv.DictReader(open(path)))
        if keep:  # PATH#COLUMN=v1,v2: only the rows whose COLUMN is one of the values
            col, _, vals = keep.partition("=")
            wanted = [float(v) for v in vals.split(",")]
            rows_in = [r for r in rows_in
                       if any(abs(float(r[col]) - v) <= 1e-9 * max(1.0, abs(v))
                              for v in wanted)]
        if not m and not all(r.get("solver.dx") for r in rows_in):
            raise SystemExit(f"{path}: the table's name must end in _dxD.csv, or its sweep "
                             "vary solver.dx")
        for r in rows_in:
            if r["status"] != "finished":
                continue
            dx = float(r["solver.dx"]) if r.get("solver.dx") else float(m.group(1))
            w = round(float(r["omega_prime"]), 6)
            if w not in finest or finest[w][1] > dx:
                finest[w] = (w, dx, float(r["a_prime"]), float(r["b_prime"]), Path(path).name,
                             float(r["depth"]) if r.get("depth") else None,
                             {k: float(r[k]) for k in ("a_prime_scatter", "b_prime_scatter",
                                                       "cycles", "wall_s", "particles")
                              if r.get(k)})
    for p in points:
        if p[0] not in finest or finest[p[0]][1] > p[1]:
            finest[round(p[0], 6)] = p
    sec = pt.rectangle(B, T, 120)
    rows = []
    for w in sorted(finest):
        _, dx, av, bv, src, depth, extra = finest[w]
        sz = sizing(Sway(beam=B, draft=T, omega_prime=w), G, dx)
        om, L = sz["omega"], sz["wavelength"]
        if depth is None:  # a table from before the depth column: the sizing's depth
            depth = sz["depth"]
        elif abs(depth - sz["depth"]) > 1e-6:
            print(f"omega' {w}: the run's depth {depth} m is not the sizing's {sz['depth']} m")
        fr = pt.solve(sec, om, G)
        deep = rectangle_sway(B, T, 3 * L, om, G)
        fin = rectangle_sway(B, T, depth, om, G)
        rows.append({"omega_prime": w, "dx": dx, "source": src, "depth": depth,
                     "kd": fin["kh"], "a_frank": fr["a22_prime"], "b_frank": fr["b22_prime"],
                     "irregular": fr["irregular"],
                     "a_deep": deep["a22_prime"], "b_deep": deep["b22_prime"],
                     "a_depth": fin["a22_prime"], "b_depth": fin["b22_prime"],
                     "a_sph": av, "b_sph": bv,
                     "a_scatter": extra.get("a_prime_scatter", math.nan),
                     "b_scatter": extra.get("b_prime_scatter", math.nan),
                     "cycles": extra.get("cycles", math.nan),
                     "particles": extra.get("particles", math.nan),
                     "wall_s": extra.get("wall_s", math.nan)})
    lines = [f"# {title}", "",
             "Made by `" + (made or "python scripts/sway_depth.py " + " ".join(argv)) + "`.", "",
             "Depth: the finest run's water depth (the table's depth column; sphsim/sway.py "
             "sizes it max(L / 2, 3 T) snapped to dx). Frank: deep-water close-fit panels (120). Eigenfunctions: "
             "sphsim/finite_depth.py (400 modes), three wave lengths deep ('deep') and at the "
             "tank's depth. 'depth effect': eigenfunctions at the tank's depth against their "
             "deep value. sphsim: the finest run of each omega' (its dx and table beside it), "
             "against the deep-water Frank value the sweep tables use and against the "
             "reference at its own tank's depth. Magnitude and lag: the run read as the "
             "tank-depth reference's force for a motion of that fraction of A, that many "
             "degrees late (the complex ratio of a' - i b' / omega' to the reference's). ± is the "
             "standard deviation of the per-cycle fits (over that many cycles); wall: the "
             "run's own wall time as its sweep measured it (one thread unless said).", "",
             "| omega' | depth [m] | k d | a' Frank | a' eig. deep | a' eig. tank | depth "
             "effect a' | b' Frank | b' eig. deep | b' eig. tank | depth effect b' | finest dx "
             "| a' sphsim | vs deep | vs tank depth | b' sphsim | vs deep | vs tank depth | "
             "magnitude | lag [deg] | cycles | particles | wall [s] |",
             "|" + "---|" * 23]
    for r in rows:
        mag, lag = magnitude_lag(r["a_sph"], r["b_sph"], r["a_depth"], r["b_depth"],
                                 r["omega_prime"])
        r["magnitude"], r["lag_deg"] = mag, lag
        lines.append(
            f"| {r['omega_prime']:.1f} | {r['depth']:.3f} | {r['kd']:.2f} | {r['a_frank']:.4f}"
            f"{' (irr.)' if r['irregular'] else ''} | {r['a_deep']:.4f} | {r['a_depth']:.4f} | "
            f"{_pct(r['a_depth'], r['a_deep'])} | {r['b_frank']:.4f} | {r['b_deep']:.4f} | "
            f"{r['b_depth']:.4f} | {_pct(r['b_depth'], r['b_deep'])} | {r['dx']:g} | "
            f"{r['a_sph']:.3f}{_pm(r['a_scatter'])} | {_pct(r['a_sph'], r['a_frank'])} | "
            f"{_pct(r['a_sph'], r['a_depth'])} | {r['b_sph']:.3f}{_pm(r['b_scatter'])} | "
            f"{_pct(r['b_sph'], r['b_frank'])} | {_pct(r['b_sph'], r['b_depth'])} | "
            f"{mag:.3f} | {lag:.1f} | {_int(r['cycles'])} | {_int(r['particles'])} | "
            f"{_int(r['wall_s'])} |")
    srcs = sorted({r["source"] for r in rows})
    lines += ["", "Sources of the sphsim values: " + ", ".join(f"`{s}`" for s in srcs) + "."]
    walls = [r["wall_s"] for r in rows if math.isfinite(r["wall_s"])]
    if walls:
        lines += ["", f"Wall time of the {len(walls)} runs above, added: {sum(walls):.0f} s "
                  f"({sum(walls) / 60:.1f} min of one thread each; the longest "
                  f"{max(walls):.0f} s)."]
    for key, name in (("a", "a'"), ("b", "b'")):
        ok = [r["omega_prime"] for r in rows
              if abs(r[f"{key}_sph"] / r[f"{key}_depth"] - 1) <= 0.05]
        lines += ["", f"{name} within 5% of the reference at the tank's depth at "
                  f"{len(ok)} of {len(rows)} frequencies"
                  + (": omega' " + ", ".join(f"{w:g}" for w in ok) if ok else "") + "."]
    lines += [x for n in notes for x in ("", n)]
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text("\n".join(lines) + "\n")
    with open(out.with_suffix(".csv"), "w", newline="") as f:
        wr = csv.DictWriter(f, list(rows[0]))
        wr.writeheader()
        wr.writerows(rows)
    print(f"wrote {out} and {out.with_suffix('.csv')}")


if __name__ == "__main__":
    main(sys.argv[1:])
