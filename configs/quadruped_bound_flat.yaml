# C-leg quadruped bounding 10 s on level ground ([cleg]; the incline set to 0).
system: quadruped
variant: planar
seed: 0
params:
  incline_rad: 0.0
initial:
  forward_speed_m_per_s: 1.0
  clearance_m: 0.03
controller:
  name: bound
sim:
  duration_s: 10.0
  timestep_s: 1.0e-3
  ctrl_dt_s: 2.0e-3  # README "Control period"
  integrator: implicitfast
output:
  video: true
