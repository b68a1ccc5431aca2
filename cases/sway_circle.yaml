# Forced sway of a half-immersed circular cylinder, diameter B = 0.4 m (R = 0.2 m), at
# omega' = omega sqrt(B / 2g) = 1.0, amplitude 0.0051 m (B / 79: the default keeps the
# Keulegan-Carpenter number 2 pi A / B at 0.08 and the radiated waves' k a at most 0.05;
# sphsim/sway.py), against Vugts' (1968) experiments and
# the potential-flow curve (Frank close-fit; Ursell-Tasai in Vugts). The `sway` block sizes the
# tank as for the rectangle (sphsim/sway.py): depth L / 2, L of water and a damping layer of L
# at each end, dx = R / 10. The body's three layers are rings spaced dx.
# Run:    sphsim run cases/sway_circle.yaml && sphsim postprocess sway_circle.nc
# Sweep:  sphsim sweep cases/sway_circle.yaml --vary sway.omega_prime=0.5:1.5:0.1 --set solver.scheme=isph
#         (ISPH: about 9x cheaper than WCSPH a run; docs/validation/sway.md)
# physics.viscosity.wall_factor = 0: no artificial viscosity between the water and the body
# or the tank (it would act as a no-slip drag of alpha h c0 / 8, 800-3200 times water's);
# the ISPH curves come closer to the potential flow without it (docs/validation/sway_sweep_circle_wf0.md,
# sessions 23-24); --set physics.viscosity.wall_factor=1 restores the drag.
# With ISPH at dx <= T / 20 the sway block also sets physics.viscosity.model = laminar
# (water's nu) unless the case names a model: the artificial term's alpha h c0 / 8 grows with the tank's depth
# through c0 = 10 sqrt(g H); it lowered the rectangle's a' at omega' 1.0 in the sized 0.63 m
# by about 0.02, 13% (docs/validation/sway.md, session 31).
# WCSPH runs with physics.hydrostatic_split (solvers/wcsph.py): without it the
# hydrostatic background times the uneven spread of the fluid against the body
# costs the rectangle 13% of b' and the circle half its a' (docs/validation/sway.md).
name: sway_circle
description: forced sway of a half-immersed circle at omega' = 1
sway:
  section: circle
  beam: 0.4
  omega_prime: 1.0
physics:
  hydrostatic_split: true
  viscosity: {wall_factor: 0.0}
solver:
  scheme: wcsph
output:
  path: sway_circle.nc
