"""One table and one plot from several `sphsim sweep` tables of the same section at different
resolutions (or solvers): a22' and b22' against omega' beside the potential-flow curve (and,
for the circle, Vugts' experimental points), with the error of each point.

    python scripts/sway_sweep_report.py OUT.md LABEL=out/sweep_a/sweep.csv LABEL=out/sweep_b/sweep.csv \
        [LABEL=earlier_report.csv#RUN] [--circle] [--note TEXT] [--made COMMAND]

Writes OUT.md, OUT.csv and OUT.png (beside OUT.md).
"""

from __future__ import annotations

import csv
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from sphsim import potential as pt  # noqa: E402


def read(path):
    """Finished points of a `sphsim sweep` table, or with PATH#RUN the rows of one run of a
    table this script wrote (to show an earlier sweep beside a new one)."""
    path, _, run = path.partition("#")
    rows = [r for r in csv.DictReader(open(path))
            if r.get("status", "finished") == "finished" and (not run or r.get("run") == run)]
    return sorted(rows, key=lambda r: float(r["omega_prime"]))


def _vugts_cells(vugts, w, ap, bp):
    """Vugts' experiment interpolated at w (inside its range only) and the error against it."""
    cells = ""
    for key, val in (("axx", ap), ("bxx", bp)):
        vw, vv = vugts[key]
        if vw.min() <= w <= vw.max():
            e = float(np.interp(w, vw, vv))
            cells += f" {e:.3f} | {(val - e) / e:+.1%} |"
        else:
            cells += " - | - |"
    return cells


def parse(argv):
    """(OUT, circle?, notes, made, [(LABEL, PATH), ...]) from the command line of this script
    and of scripts/sway_convergence.py."""
    notes = [argv[i + 1] for i, a in enumerate(argv) if a == "--note"]
    made = [argv[i + 1] for i, a in enumerate(argv) if a == "--made"]
    skip = {i + 1 for i, a in enumerate(argv) if a in ("--note", "--made")}
    sets = [a.split("=", 1) for i, a in enumerate(argv[1:], 1)
            if "=" in a and i not in skip and not a.startswith("--")]
    return Path(argv[0]), "--circle" in argv, notes, made, sets


def write(out, fig, table, lines):
    """OUT.png, OUT.csv (the rows of `table`) and OUT.md (`lines`)."""
    fig.tight_layout()
    fig.savefig(out.with_suffix(".png"), dpi=110)
    with open(out.with_suffix(".csv"), "w", newline="") as f:
        wr = csv.DictWriter(f, fieldnames=list(table[0]))
        wr.writeheader()
        wr.writerows(table)
    out.write_text("\n".join(lines) + "\n")
    print(f"wrote {out}, {out.with_suffix('.csv')}, {out.with_suffix('.png')}")


def main(argv):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out, circle, notes, made, sets = parse(argv)
    section = pt.circle(0.2, 128) if circle else pt.rectangle(0.4, 0.2, 120)
    wp = np.linspace(0.3, 1.7, 141)
    ref = pt.curve(section, wp)
    lines = [f"# Sway coefficients against omega': {'half-immersed circle' if circle else 'rectangle B/T = 2'}",
             "", "Made by `" + (made[0] if made else "python scripts/sway_sweep_report.py "
                                + " ".join(argv)) + "`. Reference: Frank close-fit potential "
             "flow in deep water (sphsim/potential.py); the tank depth is max(L / 2, 3 T) (kd = pi "
             "up to omega' = 1). The waves there feel no bed, but the body's near field does: "
             "for the rectangle the reference at the tank's depth (sphsim/finite_depth.py) has "
             "a' up to 6.8% above the deep-water value (at omega' = 1.0) and b' within 1% "
             "(docs/validation/sway_depth.md).", ""]
    lines += [f"- {n}" for n in notes]
    vugts = None
    if circle:
        from sphsim.post.reference import vugts_circle
        vugts = {k: vugts_circle(k)[:2] for k in ("axx", "bxx")}
    head = ("| run | omega' | particles | steps | wall [s] | a' | a' potential | a' error (abs) "
            "| b' | b' potential | b' error | cycles |")
    if vugts:
        head += " a' Vugts exp. | a' error | b' Vugts exp. | b' error |"
    lines += ["", head, "|" + "---|" * (head.count("|") - 1)]
    table = []
    fig, ax = plt.subplots(1, 2, figsize=(12, 4.6))
    for k, (label, path) in enumerate(sets):
        rows = read(path)
        w = np.array([float(r["omega_prime"]) for r in rows])
        for key, a in (("a_prime", ax[0]), ("b_prime", ax[1])):
            val = np.array([float(r[key]) for r in rows])
            err = np.array([float(r[f"{key}_scatter"] or "nan") for r in rows])
            a.errorbar(w + 0.006 * (k - 0.5 * (len(sets) - 1)), val, yerr=err, fmt="o",
                       capsize=3, label=f"sphsim: {label}")
        for r in rows:
            bp, bpp = float(r["b_prime"]), float(r["b_prime_potential"])
            ap, app = float(r["a_prime"]), float(r["a_prime_potential"])
            lines.append(f"| {label} | {float(r['omega_prime']):.2f} | {r['particles']} | "
                         f"{r['steps']} | {float(r['wall_s']):.0f} | {ap:.3f} ± "
                         f"{float(r['a_prime_scatter']):.3f} | {app:.3f} | {ap - app:+.3f} | "
                         f"{bp:.3f} ± {float(r['b_prime_scatter']):.3f} | {bpp:.3f} | "
                         f"{(bp - bpp) / bpp:+.1%} | {r['cycles']} |"
                         + (_vugts_cells(vugts, float(r["omega_prime"]), ap, bp) if vugts else ""))
            table.append({"run": label, **{k2: r[k2] for k2 in (
                "omega_prime", "particles", "steps", "wall_s", "a_prime", "a_prime_scatter",
                "a_prime_potential", "b_prime", "b_prime_scatter", "b_prime_potential",
                "cycles")}})
    for key, a, name in (("a22_prime", ax[0], "a22' = a22 / (rho A0)"),
                         ("b22_prime", ax[1], "b22' = b22 / (rho A0) sqrt(B / 2g)")):
        y = np.array([r[key] if not r["irregular"] else np.nan for r in ref])
        a.plot(wp, y, "k-", lw=1, label="potential flow (Frank close-fit)")
        a.set_xlabel("omega' = omega sqrt(B / 2g)")
        a.set_ylabel(name)
        a.grid(alpha=0.3)
    if vugts:
        for key, a in (("axx", ax[0]), ("bxx", ax[1])):
            vw, vv = vugts[key]
            a.plot(vw, vv, "ks", mfc="none", label="Vugts (1968) experiments")
    ax[0].legend(fontsize=8)
    write(out, fig, table, lines)


if __name__ == "__main__":
    main(sys.argv[1:])
