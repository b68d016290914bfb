# C-leg quadruped bounding 10 s up the 0.1 rad incline ([cleg] Sec. 3.3).
# Home pose of [cleg] Table 1 (all angles 0), planar sagittal model; initial velocities are a
# choice (the thesis gives none): see biosim/systems/quadruped/README.md.
system: quadruped
variant: planar
seed: 0
params:
  incline_rad: 0.1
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
