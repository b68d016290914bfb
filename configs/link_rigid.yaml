# The same link with its length locked: the paper's rigid comparison (Eqs. 19-21).
system: link
variant: rigid
seed: 0
initial:
  hinge_angle_deg: 60.0
controller:
  name: zero
sim:
  duration_s: 5.0
  timestep_s: 1.0e-3
  ctrl_dt_s: 1.0e-3
  integrator: RK4
output:
  video: true
