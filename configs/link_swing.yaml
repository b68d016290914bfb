# Variable-length link swinging on a fixed pole (001_887539c6ddafb82a.txt, Sec. II.B).
# Support-thigh parameters (SYSTEMS.md 2.6), released from 60 deg with M = 0.
system: link
variant: deformable
seed: 0
initial:
  hinge_angle_deg: 60.0
controller:
  name: zero
sim:
  duration_s: 5.0
  timestep_s: 1.0e-4
  ctrl_dt_s: 1.0e-3
  integrator: RK4
output:
  video: true
