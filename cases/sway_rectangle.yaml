# Forced sway of a floating rectangle, B = 0.4 m, T = 0.2 m (B/T = 2, the seed paper's section),
# at omega' = omega sqrt(B / 2g) = 1.0 (omega = 7.0 rad/s, T = 0.90 s), amplitude A = 0.0051 m
# (B / 79: the default keeps the flow linear, the Keulegan-Carpenter number 2 pi A / B at 0.08
# and the radiated waves' steepness k a at most 0.05; docs/validation/sway.md, session 24).
# The `sway` block sizes the rest from the radiated wave length L = 2 pi g / omega^2 = 1.26 m
# (sphsim/sway.py; `sphsim check` prints it): depth L / 2 (deep water for the reference),
# L of free water and a damping layer of L at each end, dx = T / 10, a ramp of two periods and
# five steady cycles. Any key written here (domain, fluid, boundaries, damping, solver.dx,
# solver.end_time) wins over the sizing.
# Run:    sphsim run cases/sway_rectangle.yaml && sphsim postprocess sway_rectangle.nc
# Sweep:  sphsim sweep cases/sway_rectangle.yaml --vary sway.omega_prime=0.5:1.5:0.1 --set solver.scheme=isph
#         (ISPH: 11x cheaper than WCSPH here: at dx = 0.02 m WCSPH a' = 0.057, b' = 0.774 in 94 s,
#         ISPH 0.199, 0.848 in 8 s; WCSPH's a' is lost in its particle noise at A = 0.25 dx:
#         --set sway.amplitude=0.0076 gives it 0.124, 0.792; docs/validation/sway.md, session 24)
# physics.viscosity.wall_factor = 0: no artificial viscosity between the water and the body
# or the tank (it would act as a no-slip drag of alpha h c0 / 8, 800-3200 times water's);
# the ISPH curves come closer to the potential flow without it (docs/validation/sway_convergence_wf0.md,
# sessions 23-24); --set physics.viscosity.wall_factor=1 restores the drag.
# With ISPH at dx <= T / 20 the sway block also sets physics.viscosity.model = laminar
# (water's nu) unless the case names a model: the artificial term's alpha h c0 / 8 grows with the tank's depth
# through c0 = 10 sqrt(g H); it lowered the rectangle's a' at omega' 1.0 in the sized 0.63 m
# by about 0.02, 13% (docs/validation/sway.md, session 31).
# WCSPH runs with physics.hydrostatic_split (solvers/wcsph.py): without it the
# hydrostatic background times the uneven spread of the fluid against the body
# costs the rectangle 13% of b' and the circle half its a' (docs/validation/sway.md).
# Reference: Frank close-fit potential flow (sphsim/potential.py, `sphsim reference`),
#            a' = 0.145, b' = 0.859 at omega' = 1 in deep water; 0.155, 0.857 at the tank's
#            depth of 0.62 m (sphsim/finite_depth.py; postprocess gives both).
# ISPH's step: the default acceleration limit (cfl_force 0.25; it binds here, the flow's
# accelerations being under g). Twice that step (--set solver.isph.cfl_force=0.5) costs 28-46%
# less but moves the coefficients at dx 0.0025 m: a' 0.144 -> 0.110 at omega' 1.0
# (docs/validation/sway.md, session 27).
name: sway_rectangle
description: forced sway of a B/T = 2 rectangle at omega' = 1
sway:
  beam: 0.4
  draft: 0.2
  omega_prime: 1.0
physics:
  hydrostatic_split: true
  viscosity: {wall_factor: 0.0}
solver:
  scheme: wcsph
output:
  path: sway_rectangle.nc
