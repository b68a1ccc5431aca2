"""Wave tank: gauge elevations and probe kinematics against linear theory.

Per gauge, over a steady window (after the ramped wave front has passed and before waves
reflected at the damping layer could return, both carried at the group speed):
    eta(t) = a0 + sum_n (a_n cos n omega t + b_n sin n omega t),  n = 1..3 (least squares),
so H1 = 2 |a1 + i b1| is the first-harmonic height, the phase is arg(a1 + i b1) (linear theory's
k (x - x_paddle) for eta = H/2 cos(k (x - x_paddle) - omega t); phase_error is the difference,
in (-pi, pi]: positive when the simulated wave lags theory's), a0 the mean
level and H2, H3 the higher harmonics; the zero-up-crossing mean height and period are given too.
Reflection: incident and reflected first-harmonic amplitudes from the gauges of the last two
wave lengths before the damping layer by least squares on Z_j = I e^{i k x_j} + R e^{-i k x_j}
(Goda & Suzuki 1976 for two gauges; Mansard & Funke 1980 for more). Decay: an exponential fit
H1(x) = H0 exp(-alpha x) over the gauges before the layer, reported per wave length.
"""

from __future__ import annotations

import math

import numpy as np

from ..scene import resolve_damping, resolve_wavemaker


def harmonic_fit(t, eta, omega, n=3):
    """(a0, [a_n], [b_n], rms residual) of the least-squares harmonic fit."""
    cols = [np.ones_like(t)]
    for k in range(1, n + 1):
        cols += [np.cos(k * omega * t), np.sin(k * omega * t)]
    A = np.stack(cols, axis=1)
    coef, *_ = np.linalg.lstsq(A, eta, rcond=None)
    res = eta - A @ coef
    return coef[0], coef[1::2], coef[2::2], float(np.sqrt(np.mean(res**2)))


def zero_crossing(t, eta):
    """Mean zero-up-crossing height and period of eta - mean(eta)."""
    e = eta - eta.mean()
    up = np.flatnonzero((e[:-1] < 0) & (e[1:] >= 0))
    if up.size < 2:
        return float("nan"), float("nan")
    tc = t[up] - e[up] * (t[up + 1] - t[up]) / (e[up + 1] - e[up])
    heights = [e[up[i]:up[i + 1] + 1].max() - e[up[i]:up[i + 1] + 1].min()
               for i in range(up.size - 1)]
    return float(np.mean(heights)), float(np.mean(np.diff(tc)))


def height_decay(xs, Hs, wavelength):
    """(fractional height loss per wave length, span of the gauges in wave lengths) from an
    exponential H = H0 exp(-alpha x) fitted to gauge heights in any order."""
    xs = np.asarray(xs, float)
    alpha = -np.polyfit(xs, np.log(np.asarray(Hs, float)), 1)[0]
    return float(1 - math.exp(-alpha * wavelength)), float(np.ptp(xs) / wavelength)


def reflection(xs, Z, k):
    """(K_r, |I|, |R|) from complex first-harmonic amplitudes Z at gauges xs."""
    xs = np.asarray(xs, float)
    M = np.stack([np.exp(1j * k * xs), np.exp(-1j * k * xs)], axis=1)
    if np.linalg.cond(M) > 1e3:
        return float("nan"), float("nan"), float("nan")
    (I, R), *_ = np.linalg.lstsq(M, np.asarray(Z), rcond=None)
    return float(abs(R) / abs(I)), float(abs(I)), float(abs(R))


def wave_analysis(res, window=None) -> dict:
    case = res.case
    wm = resolve_wavemaker(case)
    if wm is None:
        raise ValueError("the case has no wavemaker")
    damp = resolve_damping(case, wm)
    x_end = damp[0] if damp else case.domain.length
    ser = res.series
    t = ser["time"].values
    gauges = list(case.probes.gauges)
    omega, k, cg, T = wm.omega, wm.k, wm.cg, wm.period
    rows = []
    t_end = float(t[-1])
    for j, xg in enumerate(gauges):
        if window is not None:  # the user's window as given; 'ok' when it spans two periods
            t0, t1 = float(window[0]), min(float(window[1]), t_end)
            contaminated = t1 - t0 < 2 * T
        else:
            t0 = wm.ramp_time + (xg - wm.x) / cg + 2 * T
            t1 = min(t_end, (2 * x_end - xg - wm.x) / cg)
            contaminated = t1 - t0 < 2 * T
            if contaminated:
                t0, t1 = max(t_end - 3 * T, 0.0), t_end
        m = (t >= t0) & (t <= t1) & np.isfinite(ser[f"eta_{j}"].values)
        row = {"gauge": j, "x": xg, "t0": float(t0), "t1": float(t1),
               "window_ok": bool(not contaminated), "samples": int(m.sum())}
        if m.sum() < 10:
            row.update(H1=float("nan"))
            rows.append(row)
            continue
        tt, ee = t[m], ser[f"eta_{j}"].values[m]
        a0, a, b, rms = harmonic_fit(tt, ee, omega)
        H1 = 2 * math.hypot(a[0], b[0])
        Hz, Tz = zero_crossing(tt, ee)
        row.update(
            H1=H1, H2=2 * math.hypot(a[1], b[1]), H3=2 * math.hypot(a[2], b[2]),
            mean_level=float(a0), phase=float(math.atan2(b[0], a[0])),
            Z_re=float(a[0]), Z_im=float(b[0]), H_zero_crossing=Hz, T_zero_crossing=Tz,
            fit_rms=rms, H_theory=wm.H, H_error=(H1 - wm.H) / wm.H,
            phase_theory=float(math.remainder(k * (xg - wm.x), 2 * math.pi)))
        row["phase_error"] = float(math.remainder(row["phase"] - row["phase_theory"], 2 * math.pi))
        rows.append(row)
    ok = [r for r in rows if np.isfinite(r.get("H1", np.nan)) and r["x"] < x_end]
    out = {"case": case.name, "dx": case.solver.dx, "H_over_dx": wm.H / case.solver.dx,
           "H_target": wm.H, "period": T, "kh": wm.kh, "wavelength": wm.wavelength,
           "stroke": wm.S, "gauges": rows}
    far = [r for r in ok if r["x"] - wm.x >= 2 * wm.depth]
    if far:
        first = far[0]
        out["first_gauge"] = {"x": first["x"], "H1": first["H1"], "H_error": first["H_error"]}
    if len(far) >= 3:
        out["decay_per_wavelength"], out["decay_span_wavelengths"] = height_decay(
            [r["x"] for r in far], [r["H1"] for r in far], wm.wavelength)
    near = [r for r in ok if r["x"] >= x_end - 2.01 * wm.wavelength]
    if len(near) >= 2:
        # Goda & Suzuki need simultaneous records with the reflected wave in them: one common
        # window, the last three periods of the run (or the given window), for the pair
        t0, t1 = window if window is not None else (max(t_end - 3 * T, 0.0), t_end)
        Z = []
        for r in near:
            mm = (t >= t0) & (t <= t1) & np.isfinite(ser[f"eta_{r['gauge']}"].values)
            _, a, b, _ = harmonic_fit(t[mm], ser[f"eta_{r['gauge']}"].values[mm], omega)
            Z.append(complex(a[0], b[0]))
        Kr, I, R = reflection([r["x"] for r in near], Z, k)
        out["reflection"] = {"K_r": Kr, "incident_amplitude": I, "reflected_amplitude": R,
                             "gauges": [r["gauge"] for r in near], "window": [t0, t1]}
    probes = []
    for j, (xp, yp) in enumerate(case.probes.points):
        m = (t >= (wm.ramp_time + (xp - wm.x) / cg + 2 * T)) & np.isfinite(
            ser[f"probe_u_{j}"].values)
        if m.sum() < 10:
            continue
        z = yp - wm.depth
        amp = {}
        for q in ("u", "v", "p"):
            _, a, b, _ = harmonic_fit(t[m], ser[f"probe_{q}_{j}"].values[m], omega)
            amp[q] = math.hypot(a[0], b[0])
        u_th = 0.5 * wm.H * omega * math.cosh(k * (z + wm.depth)) / math.sinh(wm.kh)
        w_th = 0.5 * wm.H * omega * math.sinh(k * (z + wm.depth)) / math.sinh(wm.kh)
        p_th = case.physics.rho0 * case.g * 0.5 * wm.H * math.cosh(k * (z + wm.depth)) / math.cosh(wm.kh)
        probes.append({"probe": j, "x": xp, "y": yp, "u_amp": amp["u"], "u_theory": u_th,
                       "v_amp": amp["v"], "v_theory": w_th, "p_amp": amp["p"], "p_theory": p_th,
                       "u_error": amp["u"] / u_th - 1, "v_error": amp["v"] / w_th - 1,
                       "p_error": amp["p"] / p_th - 1})
    out["probes"] = probes
    return out


def plot_gauges(res, analysis, path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ser = res.series
    t = ser["time"].values
    n = len(analysis["gauges"])
    fig, axes = plt.subplots(n, 1, figsize=(8, 1.6 * n + 0.6), sharex=True, squeeze=False)
    for j, ax in enumerate(axes[:, 0]):
        g = analysis["gauges"][j]
        ax.plot(t, ser[f"eta_{j}"].values, lw=1, label="sphsim")
        if f"eta_theory_{j}" in ser:
            ax.plot(t, ser[f"eta_theory_{j}"].values, "--", lw=1, label="linear theory")
        ax.axvspan(g["t0"], g["t1"], color="0.9")
        err = g.get("H_error")
        ax.set_ylabel(f"x={g['x']:.2f}", fontsize=8)
        if err is not None:
            ax.text(0.01, 0.8, f"H1 error {100 * err:+.1f}%", transform=ax.transAxes, fontsize=8)
    axes[0, 0].legend(loc="upper right", fontsize=8)
    axes[0, 0].set_title(f"{analysis['case']}: elevation [m] at each gauge (shaded: analysis window)")
    axes[-1, 0].set_xlabel("t [s]")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
