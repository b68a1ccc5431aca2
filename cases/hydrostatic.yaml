# Still water in a closed tank: the hydrostatic pressure p = rho g (H - y) must hold and no
# particle may move through the walls. Shows the wall treatment (Adami et al. 2012) and the
# equation of state at rest.
# Run:  sphsim run cases/hydrostatic.yaml      Reference: p = rho0 g (H - y)
# Cost: about 2,600 particles, 10,000 steps, well under a minute on two cores.
name: hydrostatic
description: still water, 1 m x 0.5 m, in a 1 m x 0.7 m tank
domain:
  length: 1.0
  height: 0.7
  walls: [left, right, bottom]
fluid:
  - name: water
    x: [0.0, 1.0]
    y: [0.0, 0.5]
physics:
  gravity: [0.0, -9.81]
  rho0: 1000.0
  sound_speed_factor: 10.0
  viscosity: {model: artificial, alpha: 0.02}
  density_diffusion: {enabled: true, delta: 0.1}
solver:
  scheme: wcsph
  dx: 0.0125
  kernel: quartic
  end_time: 2.0
probes:
  boundary_forces: true
output:
  path: hydrostatic.nc
  snapshot_interval: 0.1
  series_interval: 0.005
reference:
  kind: hydrostatic
