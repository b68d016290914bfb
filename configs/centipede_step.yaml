# Fig. 11 of [centipede]: a tension step on lev.tr.a alone; the passive network
# answers without overshoot (over-damped, Definition 2). 15 s: the slow root is ~0.33 /s.
system: centipede
variant: limb
seed: 0
controller:
  name: input_step
  step_time_s: 0.1
  tension_a: 30.0
  tension_b: 0.0
sim:
  duration_s: 15.0
  timestep_s: 1.0e-2
  ctrl_dt_s: 1.0e-2
  integrator: implicitfast
output:
  video: true
