"""Resolution study of a sway curve: a22' and b22' at three or more resolutions halving dx
each time, per omega' the order the three finest converge at, the values Richardson-extrapolated
to dx -> 0 with the grid convergence index of the finest (sphsim/post/convergence.py, Celik et
al. 2008), against the potential flow. It tells the numerical error of the finest run from what
is left at dx -> 0 (the physics the potential flow lacks, such as separation at the corners, or
an error that does not shrink with dx).

    python scripts/sway_convergence.py OUT.md LABEL=COARSE.csv LABEL=MEDIUM.csv LABEL=FINE.csv
        [LABEL=FINER.csv ...] [--circle] [--note TEXT] [--made COMMAND]

Tables from coarse to fine (dx halving from one to the next); each a `sphsim sweep` table or,
as PATH#RUN, the rows of one run of a table that scripts/sway_sweep_report.py wrote. At each
omega' the three finest tables that hold it, if consecutive, make the estimate. Writes OUT.md,
OUT.csv and OUT.png.
"""

from __future__ import annotations

import math
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(Path(__file__).resolve().parent))

from sphsim import potential as pt  # noqa: E402
from sphsim.post.convergence import Richardson, richardson  # noqa: E402
from sway_sweep_report import parse, read, write  # noqa: E402


def _rel(path):
    """A table's path as given, relative to the repository when inside it."""
    base, _, run = path.partition("#")
    try:
        base = str(Path(base).resolve().relative_to(ROOT))
    except ValueError:
        pass
    return base + (f"#{run}" if run else "")


def _fmt(v, spec=".3f"):
    return "-" if v is None or not math.isfinite(v) else format(v, spec)


def main(argv):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out, circle, notes, made, sets = parse(argv)
    if len(sets) < 3:
        raise SystemExit("give at least three sweep tables, LABEL=PATH, from coarse to fine")
    labels = [lab for lab, _ in sets]
    runs = [{round(float(r["omega_prime"]), 6): r for r in read(p)} for _, p in sets]
    omegas = sorted(set().union(*runs))
    section = pt.circle(0.2, 128) if circle else pt.rectangle(0.4, 0.2, 120)

    head = ("| omega' | coef. | " + " | ".join(labels) + " | order p | dx -> 0 | GCI (finest) | "
            "potential | finest - pot. | dx->0 - pot. | status |")
    lines = [f"# Resolution study of the sway coefficients: "
             f"{'half-immersed circle' if circle else 'rectangle B/T = 2'}", "",
             "Made by `" + (made[0] if made else "python scripts/sway_convergence.py "
                            + " ".join(argv)) + "`.", "",
             "Resolutions " + ", ".join(f"{lab} (`{_rel(p)}`)" for lab, p in sets) + ", dx halving "
             "from one to the next. At each omega' the three finest that hold it give the "
             "estimate: order p = ln(e32 / e21) / ln 2 with e21 = f(medium) - f(fine), e32 = "
             "f(coarse) - f(medium); the dx -> 0 value is (2^p f(fine) - f(medium)) / (2^p - "
             "1); GCI = 1.25 |e21| / (2^p - 1) is the band about the finest value that its "
             "remaining numerical error is estimated to lie in (Celik et al. 2008, absolute "
             "here because a' passes through zero). 'oscillatory' or 'diverging': the three "
             "values do not converge monotonically, and no limit is given; nor where the "
             "medium and fine values differ by less than their cycle-to-cycle scatter "
             "(combined in quadrature). Potential flow: Frank close-fit, deep water "
             "(sphsim/potential.py).", ""]
    lines += [f"- {n}" for n in notes]
    lines += ["", head, "|" + "---|" * (head.count("|") - 1)]
    table = []
    ext = {"a_prime": [], "b_prime": []}
    for w in omegas:
        have = [k for k in range(len(runs)) if w in runs[k]]
        ref = pt.curve(section, np.array([w]))[0]
        for key, rkey in (("a_prime", "a22_prime"), ("b_prime", "b22_prime")):
            vals = [float(runs[k][w][key]) if w in runs[k] else math.nan for k in range(len(runs))]
            pot = float(ref[rkey])
            three = have[-3:]
            if len(three) == 3 and three[2] - three[0] == 2:
                f = [vals[k] for k in three]
                res = richardson(*f)
                noise = math.hypot(*(float(runs[k][w][f"{key}_scatter"] or 0.0)
                                     for k in three[1:]))
                if res.usable and abs(f[1] - f[2]) < noise:
                    res = replace(res, extrapolated=math.nan, gci=math.nan,
                                  status="medium - fine within the cycle scatter")
            else:
                res = Richardson(vals[have[-1]], math.nan, math.nan, math.nan,
                                 "fewer than three consecutive resolutions")
            fine = vals[have[-1]]
            lim, gci = (res.extrapolated, res.gci) if res.usable else (math.nan, math.nan)
            ext[key].append((w, lim, res.gci))
            lines.append(
                f"| {w:.2f} | {key[0]}' | " + " | ".join(_fmt(v) for v in vals) + " | "
                f"{_fmt(res.order, '.2f')} | {_fmt(lim)} | {_fmt(gci)} | {pot:.3f}"
                f"{' (irregular)' if ref['irregular'] else ''} | {fine - pot:+.3f} "
                f"({(fine - pot) / pot:+.1%}) | {_fmt(lim - pot, '+.3f')} | {res.status} |")
            table.append({"omega_prime": w, "coefficient": key,
                          **{lab: v for lab, v in zip(labels, vals)}, "finest": labels[have[-1]],
                          "order": res.order, "extrapolated": res.extrapolated, "gci": res.gci,
                          "status": res.status, "potential": pot})

    fig, ax = plt.subplots(1, 2, figsize=(12, 4.6))
    wp = np.linspace(min(omegas) - 0.1, max(omegas) + 0.1, 121)
    refc = pt.curve(section, wp)
    for key, rkey, a in (("a_prime", "a22_prime", ax[0]), ("b_prime", "b22_prime", ax[1])):
        for k, lab in enumerate(labels):
            ws = sorted(runs[k])
            a.plot(ws, [float(runs[k][w][key]) for w in ws], "vsoD^"[k % 5], mfc="none",
                   label=f"sphsim {lab}")
        e = np.array(ext[key])
        a.errorbar(e[:, 0], e[:, 1], yerr=e[:, 2], fmt="k*", capsize=3,
                   label="dx -> 0 (Richardson, GCI band)")
        a.plot(wp, [r[rkey] if not r["irregular"] else np.nan for r in refc], "k-", lw=1,
               label="potential flow")
        a.set_xlabel("omega' = omega sqrt(B / 2g)")
        a.set_ylabel(key.replace("_prime", "22'"))
        a.grid(alpha=0.3)
    ax[0].legend(fontsize=8)
    write(out, fig, table, lines)


if __name__ == "__main__":
    main(sys.argv[1:])
