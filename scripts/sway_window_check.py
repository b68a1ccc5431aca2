"""Does the sway postprocess window bias a', b'? The linear time-domain force of the ramped
sway motion, built from the deep-water potential flow a(omega), b(omega) (sphsim/potential.py)
over the motion's whole spectrum, fitted over the window postprocess uses and later ones.

    python scripts/sway_window_check.py [OMEGA_PRIME]   (default 0.5)
"""
import math, sys
import numpy as np
from pathlib import Path
sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from sphsim import potential as pt
from sphsim.motion import ramp as ramp_of
from sphsim.post.coefficients import radiation_coefficients

g = 9.81; B = 0.4; T = 0.2
wp = float(sys.argv[1]) if len(sys.argv) > 1 else 0.5
A = 0.02
sec = pt.section("rectangle", B, T)
w = wp * math.sqrt(2 * g / B)
P = 2 * math.pi / w
ramp = 2 * P
dt = 0.002
Tf = 2000.0
t = np.arange(0, Tf, dt)
# the solver's ramp (sphsim/motion.py) at the start, and the same ramp down long after the
# window, so that the FFT's period holds the whole transient
off0 = 100.0
r = np.array([ramp_of(ti, ramp)[0] * (1.0 - ramp_of(ti - off0, ramp)[0]) for ti in t])
x = A * r * np.sin(w * t)
X = np.fft.rfft(x)
Om = 2 * np.pi * np.fft.rfftfreq(t.size, dt)
mag = np.abs(X)
band = mag > 1e-7 * mag.max()
print("band", Om[band].min(), Om[band].max(), band.sum())
# coefficients on a grid, interpolated
og = np.linspace(max(Om[band].min(), 0.05), Om[band].max(), 400)
ag = np.empty(og.size); bg = np.empty(og.size)
for i, o in enumerate(og):
    s = pt.solve(sec, o, g, rho=1000.0)
    ag[i] = s["a22"]; bg[i] = s["b22"]
a_i = np.interp(Om, og, ag); b_i = np.interp(Om, og, bg)
H = np.where(band, a_i * Om**2 - 1j * Om * b_i, 0.0)
F = np.fft.irfft(H * X, n=t.size)
ref = pt.solve(sec, w, g, rho=1000.0)
area = B * T
sc = math.sqrt(B / (2 * g))
cg = g / (2 * w)
for name, win in [("post window", (ramp + P, ramp + 6 * P)), ("late", (40.0, 60.0))]:
    m = (t > win[0] - 1) & (t < win[1] + 1)
    rc = radiation_coefficients(t[m], F[m], A, w, win, 1000.0, area, B, g)
    print(f"{name:24s} {win[0]:7.2f}-{win[1]:7.2f}  a' {rc['a_prime']:.4f} ({rc['a_prime']/ref['a22_prime']-1:+.2%})"
          f"  b' {rc['b_prime']:.4f} ({rc['b_prime']/ref['b22_prime']-1:+.2%})")
print("potential", ref["a22_prime"], ref["b22_prime"])
print("per cycle after the ramp: a', b'")
for k in range(0, 8):
    win = (ramp + k * P, ramp + (k + 1) * P + 1e-9)
    m = (t > win[0] - 1) & (t < win[1] + 1)
    rc = radiation_coefficients(t[m], F[m], A, w, win, 1000.0, area, B, g)
    print(k, f"{rc['a_prime']:.4f} {rc['b_prime']:.4f}")
