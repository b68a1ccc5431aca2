# 2D dam break: a 1 m wide, 2 m high water column released in a 4 m wide tank, dx = 0.01 m
# (20,000 fluid particles), the set-up of DualSPHysics' CaseDambreakVal2D. The surge front is
# compared with Martin & Moyce (1952) by `sphsim postprocess`.
# Run:  sphsim run cases/dam_break.yaml && sphsim postprocess dam_break.nc
# Cost: about 23,000 particles and 20,000 steps to t = 1 s; `sphsim check` prints the estimate.
# Coarse demo: make demo (dx = 0.04, under a minute).
name: dam_break
description: Martin & Moyce dam break, column 1 m x 2 m, tank 4 m x 3 m
domain:
  length: 4.0
  height: 3.0
  walls: [left, right, bottom]
fluid:
  - name: column
    x: [0.0, 1.0]
    y: [0.0, 2.0]
physics:
  gravity: [0.0, -9.81]
  rho0: 1000.0
  sound_speed_factor: 10.0
  viscosity: {model: artificial, alpha: 0.02}
  density_diffusion: {enabled: true, delta: 0.1}
solver:
  scheme: wcsph
  dx: 0.01
  kernel: quartic
  end_time: 1.0
  # ISPH's step follows the front speed, not the sound speed: at cfl 0.4 instead of 0.2 the
  # dx = 0.01 run takes 1456 steps instead of 3064 and 306 s instead of 547, front error 18.8%
  # against 18.2% (WCSPH 18.9%), no particle through a wall (docs/validation/cfl_study.md)
  isph: {cfl: 0.4}
probes:
  surge_front: true
  boundary_forces: true
output:
  path: dam_break.nc
  snapshot_interval: 0.05
  series_interval: 0.002
reference:
  kind: martin_moyce
  column_width: 1.0
  column_height: 2.0
