# C-leg quadruped, four legs on a free body (front pair and back pair in phase), 10 s up the
# 0.1 rad incline ([cleg] Sec. 3.3); 3-D tracking view.
system: quadruped
variant: spatial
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
  camera:
    mode: track
    body: trunk
    distance: 3.2
    azimuth_deg: 135.0
    elevation_deg: -20.0
