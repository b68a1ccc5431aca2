# Numerical wave tank in intermediate-to-shallow water: kh = 0.6 (T = 2.5 s, L = 5.24 m) in
# h = 0.5 m, H = 0.05 m (H/L = 0.0095). Gauges every half wave length over 4 wave lengths
# from two depths off the paddle (1.2-22.144 m, the damping layer from 22.3 m), two extra
# gauges off that grid for the reflection analysis (docs/validation/waves.md, session 22; the
# tank was 27 m with gauges over 3.78 L before).
# Run:  sphsim run cases/wave_tank_shallow.yaml && sphsim postprocess wave_tank_shallow.nc
# Cost: dx = 0.01 (H/dx = 5): about 135,000 particles; `sphsim check` gives steps and time
#       (hours with WCSPH on two cores). Reference: linear theory, Biesel.
name: wave_tank_shallow
description: piston wave tank, h = 0.5 m, kh = 0.6, H = 0.05 m
domain:
  length: 27.6
  height: 0.7
  walls: [right, bottom]
fluid:
  - name: water
    x: [0.0, 27.6]
    y: [0.0, 0.5]
wavemaker:
  type: piston
  wave_height: 0.05
  kh: 0.6
  ramp_periods: 2
damping:
  length: 5.3
  r_max: 5.0
physics:
  sound_speed_factor: 10.0
  # wall_factor 0: no artificial viscosity between the water and the walls, where it acts as
  # a no-slip viscosity alpha h c0 / 8 (~1e-3 m^2/s at dx = 0.02) whose bottom boundary layer
  # damps the waves (Hunt 1952; theory.bottom_layer_attenuation). ISPH at dx = 0.02: decay
  # 2.5% per wave length (5.0% with the factor 1), K_r 0.040 (0.046), first gauge +0.4%
  # (-0.4%) (docs/validation/waves.md, session 22).
  viscosity: {model: artificial, alpha: 0.01, wall_factor: 0.0}
  density_diffusion: {enabled: true, delta: 0.1}
solver:
  dx: 0.01
  kernel: wendland  # see cases/wave_tank.yaml
  h_factor: 1.7
  end_time: 30.0
  isph:
    # The density-invariant source at weight 0.1 beside the divergence-free one holds the
    # fluid's volume (a relaxation in the sense of Asai et al. 2012): in this tank at dx = 0.02
    # the mean level stays within 1.5 mm (without it, it rose 34 mm in 30 s); first gauge
    # -4.8% (-4.3% without), decay 4.9% per wave length (6.9%), K_r 0.047 (0.074)
    # (docs/validation/waves.md, session 12; cases/wave_tank.yaml). WCSPH ignores it.
    density_invariant: 0.1
    # CG to 1e-7 of |b|: at the default 1e-6 the first gauge read +0.16% at dx = 0.02 against
    # -0.35% at 1e-7 and 1e-8 (12 s runs; docs/validation/waves.md, session 37)
    rtol: 1.0e-7
    # Collision control between the water and the walls only, as in cases/wave_tank.yaml:
    # first gauge -1.9% against -1.8% with all pairs at dx = 0.04, -0.4% against -0.4% at 0.02
    # (12 s runs; without any, +0.1% and +0.4%; docs/validation/waves.md, session 38)
    collision: {pairs: walls}
probes:
  # first gauge 1.2 m: two depths from the paddle's mean position at every dx the case takes
  # (0.12 m at dx = 0.02; at 1.1 m postprocess skipped it as 1.96 depths off)
  gauges: [1.2, 3.818, 6.436, 9.054, 11.672, 14.29, 16.908, 19.526, 22.144, 21.0, 20.5]
  points: [[6.436, 0.35], [6.436, 0.15]]
output:
  path: wave_tank_shallow.nc
  snapshot_interval: 1.0
  series_interval: 0.04
