# Static check: the link hangs along gravity and settles at dl = n m g / k ([exo12] Eq. 18).
system: link
variant: deformable
seed: 0
initial:
  hinge_angle_deg: 0.0
controller:
  name: zero
sim:
  duration_s: 3.0
  timestep_s: 5.0e-4
output:
  video: false
