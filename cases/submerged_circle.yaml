# A circle R = 0.2 m, its centre 0.6 m under the surface of 1.2 m of water in a 3 m tank,
# oscillating x = 0.01 sin(10 t) after a one-period ramp: kR = 2, and its waves carry
# e^(-2 k d) = 1e-5 of a surface body's energy, so its force is the inertia of the added mass
# of potential flow, rho pi R^2 = 125.7 kg/m (unbounded fluid; the bottom's and the surface's
# images move it by about +-5%, opposite ways), with no damping. The check of the body-force
# measure and of each solver's pressure around a moving wall (scripts/submerged_added_mass.py,
# docs/validation/submerged.md; tests/test_body_forces.py runs it at dx = 0.04 m).
# WCSPH: add --set solver.scheme=wcsph --set physics.hydrostatic_split=true
#         --set physics.split_onset=0 (without the split WCSPH reads 13-20% of the added mass
#         here, with the default onset 4h 84%; solvers/wcsph.py make_rates)
# Run:    sphsim run cases/submerged_circle.yaml, then fit force_dynamic_x_body over t = 2T..4T
#         (python scripts/submerged_added_mass.py does it for both solvers)
name: submerged_circle
description: submerged circle oscillating horizontally, against the added mass rho pi R^2
domain: {length: 3.0, height: 1.6, walls: [left, right, bottom]}
fluid: [{name: water, x: [0.0, 3.0], y: [0.0, 1.2]}]
boundaries:
- name: body
  x: [1.3, 1.7]
  y: [0.4, 0.8]
  shape: circle
  motion: {type: sinusoidal, axis: x, amplitude: 0.01, omega: 10.0, ramp: 0.6283185307179586}
solver: {scheme: isph, dx: 0.02, end_time: 2.5132741228718345}
probes: {boundary_forces: true}
output: {path: submerged_circle.nc, snapshot_interval: 1.0}
