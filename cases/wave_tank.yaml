# Numerical wave tank: regular waves from a piston wavemaker, absorbed by a damping layer.
# Depth h = 0.5 m, T = 1.0 s, H = 0.05 m (kh = 2.1, L = 1.51 m, H/L = 0.033); gauges from two
# depths off the paddle every half wave length over 4 wave lengths (1.1-7.14 m; the damping
# layer from 8.4 m), plus one a quarter wave length beyond (7.518 m) for the reflection
# analysis (Goda & Suzuki 1976); the decay fit spans 4.24 L (docs/validation/waves.md,
# session 22; the tank was 8.5 m with gauges over 3.75 L before).
# Run:  sphsim run cases/wave_tank.yaml && sphsim postprocess wave_tank.nc
# Cost: dx = 0.01 (H/dx = 5): about 53,000 particles, 104,000 steps, about 70 min on two cores
#       with WCSPH (`sphsim check cases/wave_tank.yaml` prints the estimate). Reference: linear
#       theory, Biesel. ISPH (--set solver.scheme=isph): 1,450 steps, about 4.5 min alone.
name: wave_tank
description: piston wave tank, h = 0.5 m, T = 1 s, H = 0.05 m
domain:
  length: 10.0
  height: 0.7
  walls: [right, bottom]
fluid:
  - name: water
    x: [0.0, 10.0]
    y: [0.0, 0.5]
wavemaker:
  type: piston
  wave_height: 0.05
  period: 1.0
  ramp_periods: 2
damping:
  length: 1.6
  r_max: 10.0
physics:
  sound_speed_factor: 10.0
  # wall_factor 0: no artificial viscosity between the water and the walls (paddle, bottom),
  # where it acts as a no-slip viscosity alpha h c0 / 8. ISPH at dx = 0.01 in this tank:
  # first gauge -0.6% (-2.2% with the factor 1), decay 0.74% per wave length (0.86%), K_r
  # 0.014 (0.012); in the shallow case it halved the decay (docs/validation/waves.md, session 22).
  viscosity: {model: artificial, alpha: 0.01, wall_factor: 0.0}
  density_diffusion: {enabled: true, delta: 0.1}
  # WCSPH: reference hydrostatic pressure out of the pair terms, its gradient reached 0.3 m
  # below the still level. At dx = 0.01 decay 2.7% per wave length (3.8% without), first
  # gauge -3.4% (-4.4%), reflection 0.008 (0.052), phase within 3 degrees over 4 L (-31);
  # the default onset 4h put the waves 5% fast (docs/validation/waves.md). ISPH ignores it.
  hydrostatic_split: true
  split_onset: 0.3
solver:
  dx: 0.01
  # Wendland C2 with h = 1.7 dx, not the seed's quartic with h = 1.3 dx: on a short version
  # of this tank at dx = 0.02 the wave height 1 m from the paddle was 40% of the target with
  # the quartic, 86% with Wendland at 1.3 dx, 96% with Wendland at 1.7 dx
  # (scripts/kernel_waves.py, docs/validation/waves.md)
  kernel: wendland
  h_factor: 1.7
  end_time: 15.0
  isph:
    # The density-invariant source at weight 0.1 beside the divergence-free one holds the
    # fluid's volume (a relaxation in the sense of Asai et al. 2012). Without it the mean level
    # rose 34 mm in 30 s in wave_tank_shallow.yaml (dx = 0.02) and the steep waves of the
    # stability suite gained 1.26% of M g d; with it, in this tank at dx = 0.01: first gauge
    # -2.4% (-0.2% without), decay 1.3% per wave length (2.4%), K_r 0.004 (0.017)
    # (docs/validation/waves.md, session 12). WCSPH ignores it.
    density_invariant: 0.1
    # CG to 1e-7 of |b| (the default 1e-6 is enough for the dam break and the sway): at 1e-6
    # the solve's stopping error moved the first gauge's height by 1-1.9 points at dx = 0.04,
    # 0.02 and 0.01, one way with one AMG hierarchy and the other way with another; at 1e-7
    # both are within 0.2 points of the answer at 1e-8 (-26.8, -6.0, -0.5%), for 3-6% more
    # wall time (docs/validation/waves.md, session 37)
    rtol: 1.0e-7
    # Collision control between the water and the walls only (solver.isph.collision.pairs):
    # waves do not collide, and the inelastic loss of the approach velocity of fluid pairs
    # closer than 0.8 dx damped the coarse waves: first gauge -6.0% against
    # -26.8% with all pairs at dx = 0.04, -1.9% against -5.9% at 0.02, -0.6% against -0.5% at
    # 0.01 (8 s runs). Without any, -12.3 / -2.9 / -1.3%, and the wall safeguard put 140-530
    # particles back out of the walls in each ISPH wave case of the stability suite
    # (docs/validation/waves.md, session 38)
    collision: {pairs: walls}
probes:
  gauges: [1.1, 1.855, 2.61, 3.365, 4.12, 4.875, 5.63, 6.385, 7.14, 7.518]
  points: [[2.61, 0.35], [2.61, 0.15]]
output:
  path: wave_tank.nc
  snapshot_interval: 0.5
  series_interval: 0.02
