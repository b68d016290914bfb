# Variable-length link swinging on a fixed pole ([exo12] Sec. II.B).
# Support-thigh parameters (choices; see biosim/systems/link/README.md), released from 60 deg with M = 0.
system: link
variant: deformable
seed: 0
initial:
  hinge_angle_deg: 60.0
controller:
  name: zero
sim:
  duration_s: 5.0
  timestep_s: 5.0e-4
  ctrl_dt_s: 1.0e-3
  integrator: RK4
output:
  video: true
