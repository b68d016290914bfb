# Prescribed-motion run mode: the deformable link is driven along an imposed swing and
# length oscillation; mj_inverse gives the pole moment M, the axial force on the COM slide and
# the hinge reaction wrench at every sample, checked against the link's equations of motion
# ([exo12] Eqs. 17-19, corrected as in biosim/systems/link/README.md).
system: link
variant: deformable
seed: 0
controller:
  name: prescribed_swing
  amplitude_deg: 40.0
  frequency_hz: 0.5
  length_amplitude_m: 0.01
  length_frequency_hz: 2.0
sim:
  duration_s: 4.0
  timestep_s: 1.0e-4
  ctrl_dt_s: 1.0e-3
  integrator: RK4
output:
  video: true
