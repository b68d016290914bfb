# Fig. 10 of [centipede]: both input muscles move by similar amounts.
# Pull-only inputs: one 16 s shortening-lengthening cycle (the passive network returns the
# limb slowly, README "Pull-only"; the paper gives no time scale for these runs).
system: centipede
variant: limb
seed: 0
controller:
  name: input_lengths
  shortening_a_mm: 0.04
  shortening_b_mm: 0.04
  phase_b_rad: 1.5707963267948966
  frequency_hz: 0.0625
sim:
  duration_s: 16.0
  timestep_s: 2.5e-3
  ctrl_dt_s: 1.0e-2
  integrator: implicitfast
output:
  video: true
