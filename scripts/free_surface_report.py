"""Precision and recall of the three free-surface criteria on the shapes of
tests/test_free_surface.py (lattice dx = 0.01, quartic kernel, h = 1.3 dx, arc radius dx), on the lattice and with the
fluid particles jittered by up to 0.1 and 0.2 dx.

    python scripts/free_surface_report.py    (a few seconds; prints a Markdown table)
"""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from tests.test_free_surface import SHAPES, scores  # noqa: E402

print("| shape | jitter | surface particles | arc P / R | div r < 1.5 P / R | sum V W < 0.9 P / R |")
print("|---|---|---|---|---|---|")
for name, jitter in [(s, j) for j in (0.0, 0.1, 0.2) for s in SHAPES]:
    sc, n = scores(name, jitter)
    cells = " | ".join(f"{100 * sc[m][0]:.1f}% / {100 * sc[m][1]:.1f}%"
                       for m in ("arc", "divergence", "density"))
    print(f"| {name} | {jitter:g} dx | {n} | {cells} |")
